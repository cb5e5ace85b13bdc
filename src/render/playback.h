// Playing a motion back in MuJoCo: a timeline of movej moves and holds, as the controller runs
// them, sampled at a frame rate; kinematic (set qpos) or dynamic (the model's position actuators
// track the timeline under physics and gravity), rendered into a frame sink.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "src/core/path.h"
#include "src/core/program_motion.h"
#include "src/core/timing.h"
#include "src/model/scene.h"
#include "src/render/frame_sink.h"
#include "src/render/renderer.h"

namespace urplan {

// A timed motion: moves along straight joint-space segments with the movej profile, and holds.
class Timeline {
 public:
  // Every segment with the same movej parameters, no holds.
  static Timeline OfPath(const Path& path, const MoveParameters& move);
  // A program's motion: its own parameters per move, its sleeps as holds.
  static Timeline OfProgram(const ProgramMotion& motion);

  double duration() const { return duration_; }
  JointVector At(double t) const;  // clamped to [0, duration]
  const Path& waypoints() const { return waypoints_; }

 private:
  struct Piece {
    JointVector from, to;
    MoveProfile profile;  // a hold has none (from == to)
    double start = 0.0, length = 0.0;
  };
  // Moves with these parameters (moves[i] for path[i] -> path[i + 1]), holds[i] at path[i].
  static Timeline Build(const Path& path, const std::vector<MoveParameters>& moves,
                        const std::vector<double>& holds);
  void Add(const JointVector& from, const JointVector& to, const MoveProfile& profile,
           double length);
  std::vector<Piece> pieces_;
  Path waypoints_;
  double duration_ = 0.0;
};

// The number of frames for a duration at a frame rate: one at t = 0 and one every 1/fps up to
// the duration (floor(duration * fps) + 1).
int FrameCount(double duration, double fps);

struct PlaybackOptions {
  double fps = 30.0;
  bool dynamic = false;
  double settle_s = 0.5;  // dynamic: simulated time after the end, for the tracking error
  // Dynamic: model-based tracking as a UR controller does it (velocity reference for the servos,
  // the motion's inverse-dynamics torques from mj_inverse added); without it the position
  // servos alone track, sagging under gravity and lagging behind the motion.
  bool feedforward = true;
  bool show_contacts = true;  // robot geoms in contact drawn red
  // Called after each frame with (frames done, frames in all).
  std::function<void(int, int)> progress;
};

struct PlaybackContact {
  std::string geom1, geom2;
  double time = 0.0;   // s, first seen
  double depth = 0.0;  // m, deepest penetration seen
};

struct PlaybackReport {
  int frames = 0;
  double duration = 0.0;                                 // s of motion
  double wall_s = 0.0;                                   // s spent rendering and writing
  JointVector max_tracking_error = JointVector::Zero();  // rad per joint (dynamic)
  JointVector peak_torque = JointVector::Zero();  // N m per joint, servo + feedforward (dynamic)
  std::vector<PlaybackContact> contacts;  // robot contacts (kinematic: at frames; dynamic: steps)
};

// Renders the timeline into the sink (a null renderer and sink run the motion alone, e.g. to
// measure tracking). `overlay` is drawn on every frame. Throws InputError when dynamic playback
// finds no position actuator for an arm joint.
PlaybackReport Play(const std::shared_ptr<const Scene>& scene, const Timeline& timeline,
                    Renderer* renderer, FrameSink* sink, const Overlay& overlay,
                    const PlaybackOptions& options);

// The TCP's path along the timeline (n points), for the trace overlay; empty without a TCP site.
std::vector<Eigen::Vector3d> TcpTrace(const std::shared_ptr<const Scene>& scene,
                                      const Timeline& timeline, int n = 200);

// The overview picture's ghosts (urplan play --image, urplan.render of a trajectory): the arm a
// quarter, half and three quarters of the way along `goal_side` (timed with the report's movej)
// and, more opaque, at its end; the TCP marked at the start (green) and the goal (red). The
// picture shows the arm at goal_side.front().
void AddOverviewGhosts(const Path& goal_side, Overlay* overlay);

}  // namespace urplan
