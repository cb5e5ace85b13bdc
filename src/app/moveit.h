// MoveIt's world in urplan (issue 36): a planning scene (moveit_msgs/PlanningScene as YAML, the way
// MotionBenchMaker, robowflex and `ros2 topic echo` write it) as a scene's obstacles, and a
// motion plan request (moveit_msgs/MotionPlanRequest as YAML) as a start and goal.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "src/core/types.h"
#include "src/edit/obstacle.h"
#include "src/edit/urdf_import.h"
#include "src/model/moveit_request.h"
#include "src/model/scene.h"

namespace urplan {

struct MoveItScene {
  // shape_msgs/Mesh (inline vertices and triangles), or a mesh file (a `resource`).
  struct Mesh {
    std::vector<Eigen::Vector3d> vertices;
    std::vector<std::array<int, 3>> triangles;
    std::string resource;  // as written: package://, file:// or a path from the scene's folder
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  };
  // One primitive, mesh or plane of a collision object.
  struct Object {
    enum class Kind { kPrimitive, kMesh, kPlane };
    std::string frame;  // header.frame_id ("" or "world": the world)
    Obstacle obstacle;  // kPrimitive: in that frame; every kind: the geom's name
    std::string id;     // the collision object's id
    Kind kind = Kind::kPrimitive;
    // kMesh: the mesh's frame; kPlane: the plane's frame (origin on the plane, z along the
    // coefficients' normal (a, b, c)), in `frame`.
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    Mesh mesh;
    std::string where;  // the key it came from, for messages
  };
  // moveit_msgs/AttachedCollisionObject.
  struct Attached {
    std::string link, id, where;
    std::vector<std::string> touch_links;
    std::vector<Object> parts;  // in their frame ("": the link's)
  };
  // moveit_msgs/AllowedCollisionMatrix: allowed[i][j] for names[i], names[j] (i < j, as MoveIt
  // reads it), and the default entries.
  struct CollisionMatrix {
    std::vector<std::string> names;
    std::vector<std::vector<bool>> allowed;
    std::map<std::string, bool> defaults;
    bool empty() const { return names.empty() && defaults.empty(); }
  };
  std::vector<Object> objects;
  std::vector<Attached> attached;
  CollisionMatrix acm;
  JointValues robot_state;         // robot_state.joint_state, when given
  bool has_robot_state = false;    // a joint_state was given
  std::vector<std::string> notes;  // what was read but not used, one line each
};

// A planning scene: moveit_msgs/PlanningScene as YAML, or MoveIt's .scene text (by the extension
// `.scene`, or content that is not YAML of a mapping). World objects: box (dimensions: full
// sizes), sphere ([radius]), cylinder ([height, radius], along its z axis), meshes (inline
// triangles and vertices, or a `resource` file with `scale`), planes (coef [a, b, c, d]: a x + b y
// + c z + d = 0), each at the object's pose composed with its own (quaternions x, y, z, w,
// normalised when within 1e-6 of unit); the allowed collision matrix; attached objects. Throws
// InputError naming the file, the key (or line) and what was expected: not a planning scene, an
// unknown primitive, a cone (MuJoCo 2.2 has none), a degenerate mesh, a quaternion that is not
// unit, wrong counts.
MoveItScene ReadMoveItScene(const std::string& path);
// MoveIt's .scene text (PlanningScene::saveGeometryToStream), the format with and without the
// object pose and subframes.
MoveItScene ReadMoveItSceneText(const std::string& path);

// `scene new` with the planning scene's objects as obstacles (ids as geom names), the robot a
// URDF (with `urdf`'s SRDF and packages) or an MJCF file. Objects in a frame other than the world
// are placed where the robot's body of that name is, when it is fixed to the world; otherwise
// refused (attach them). Meshes become mesh geoms (MuJoCo collides their convex hull: noted),
// planes MuJoCo's half-space with the robot on its free side (noted), attached objects bodies
// fixed in their link's body, and allowed pairs <exclude>s (src/edit/scene_parts.h). Returns the
// scene's text; notes receive what was skipped or changed.
std::string ImportMoveItScene(const std::string& scene_yaml, const std::string& robot,
                              const std::string& out, const UrdfImportOptions& urdf,
                              std::vector<std::string>* notes);

}  // namespace urplan
