// Offscreen rendering of a scene with MuJoCo's renderer (mjr_render into the offscreen buffer,
// mjr_readPixels), in an EGL context. Overlays: a polyline (the TCP trace), line segments (an RRT
// tree), ghosted robot poses, geoms drawn red (in contact); obstacles in a distinct colour.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"
#include "src/render/egl_context.h"
#include "src/render/png_io.h"

namespace urplan {

// A named MJCF camera, or a free camera; unset free-camera fields take defaults framed on the
// arm's workspace (the sphere its chain reaches about its base, 0.8 of it in the view's height).
// With nothing given: the model's first camera, else the free camera.
struct CameraSpec {
  std::string name;
  std::optional<double> azimuth, elevation, distance;  // degrees, degrees, metres
  std::optional<Eigen::Vector3d> lookat;
  bool free() const { return azimuth || elevation || distance || lookat; }
};

struct RenderOptions {
  int width = 640, height = 480;
  CameraSpec camera;
  // Shadows, reflections and 4x multisampling; off, a CPU renderer is several times faster.
  bool high_quality = true;
};

struct Overlay {
  std::vector<Eigen::Vector3d> trace;  // a polyline, drawn as thin capsules
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> lines;  // drawn as lines
  struct Ghost {
    JointVector q;
    float alpha = 0.3f;
  };
  std::vector<Ghost> ghosts;   // the arm drawn translucent at these configurations
  std::vector<int> red_geoms;  // model geom ids drawn red
  // A sphere at the TCP of the arm at q (the overview marks the start green, the goal red).
  struct TcpMark {
    JointVector q;
    std::array<float, 4> rgba;
    std::string label;  // written beside it ("start", "goal"), in front of whatever hides it
  };
  std::vector<TcpMark> tcp_marks;
  // Boxes drawn where they are (task playback's gripper fingers): centre, rotation, half sizes.
  struct Box {
    Eigen::Vector3d pos;
    Eigen::Matrix3d rot;
    Eigen::Vector3d half;
    std::array<float, 4> rgba;
  };
  std::vector<Box> boxes;
};

class Renderer {
 public:
  // The context must be current on this thread. Throws RenderError (size beyond what the GL
  // allows, unknown camera name listing the model's cameras).
  Renderer(std::shared_ptr<const Scene> scene, const RenderOptions& options, EglContext& context);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The arm at q (other joints at qpos0), with the overlay.
  const Image& Render(const JointVector& q, const Overlay& overlay = {});
  // The state in d (an mjData of scene->model(), e.g. under simulation), with the overlay.
  const Image& Render(mjData* d, const Overlay& overlay = {});

  // From now on a free camera looking at `lookat` from `distance` metres (at the free camera's
  // azimuth and elevation: the options', else 135 and -25 degrees).
  void LookAt(const Eigen::Vector3d& lookat, double distance);

  // Whether the model's offscreen buffer had to be enlarged to the requested size.
  bool enlarged() const { return enlarged_; }

 private:
  void Draw(const Overlay& overlay);
  void AddShape(int type, const Eigen::Vector3d& pos, const Eigen::Matrix3d& rot,
                const Eigen::Vector3d& half, const float rgba[4]);
  void AddGeom(int type, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width,
               const float rgba[4]);

  std::shared_ptr<const Scene> scene_;
  RenderOptions options_;
  void Build(EglContext& context);
  void Release();

  ModelPtr model_;  // a copy, with the offscreen buffer sized for the request
  DataPtr data_;
  DataPtr ghost_;
  mjvScene scn_;
  mjvCamera cam_;
  mjvOption opt_;
  mjvPerturb pert_;
  mjrContext con_;
  Image image_;
  std::vector<std::uint8_t> flipped_;
  bool enlarged_ = false;
};

}  // namespace urplan
