// MoveIt's world in urplan (issue 36): a planning scene (moveit_msgs/PlanningScene as YAML, the way
// MotionBenchMaker, robowflex and `ros2 topic echo` write it) as a scene's obstacles, and a
// motion plan request (moveit_msgs/MotionPlanRequest as YAML) as a start and goal.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "src/core/types.h"
#include "src/edit/obstacle.h"
#include "src/edit/urdf_import.h"
#include "src/model/scene.h"

namespace urplan {

// Joint values by name.
using JointValues = std::map<std::string, double>;

struct MoveItScene {
  struct Object {
    std::string frame;  // header.frame_id ("" or "world": the world)
    Obstacle obstacle;  // in that frame
  };
  std::vector<Object> objects;
  JointValues robot_state;         // robot_state.joint_state, when given
  std::vector<std::string> notes;  // what was read but not used, one line each
};

// The collision objects of a planning scene YAML: box (dimensions: full sizes), sphere
// ([radius]), cylinder ([height, radius], along its z axis), each at the object's pose composed
// with the primitive's (quaternions x, y, z, w, normalised when within 1e-6 of unit). Throws
// InputError naming the file, the key and what was expected: not a planning scene, an unknown
// primitive, a cone (MuJoCo 2.2 has none), meshes and planes (not read yet), a quaternion that is
// not unit, a wrong count of dimensions.
MoveItScene ReadMoveItScene(const std::string& path);

// `scene new` with the planning scene's objects as obstacles (ids as geom names), the robot a
// URDF (with `urdf`'s SRDF and packages) or an MJCF file. Objects in a frame other than the world
// are placed where the robot's body of that name is, when it is fixed to the world; otherwise
// refused. Returns the scene's text; notes receive what was skipped.
std::string ImportMoveItScene(const std::string& scene_yaml, const std::string& robot,
                              const std::string& out, const UrdfImportOptions& urdf,
                              std::vector<std::string>* notes);

}  // namespace urplan
