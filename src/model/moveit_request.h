// A MoveIt motion plan request (moveit_msgs/MotionPlanRequest as YAML, as MotionBenchMaker and
// MoveIt's tools write it) as a start and goals for a scene (issue 36).
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "src/core/types.h"
#include "src/model/problem.h"
#include "src/model/scene.h"

namespace urplan {

// Joint values by name.
using JointValues = std::map<std::string, double>;

// moveit_msgs/JointConstraint: the goal is reached within [position - below, position + above].
struct MoveItJointGoal {
  std::string joint;
  double position = 0, above = 0, below = 0;
};

// A PositionConstraint and an OrientationConstraint on one link: the link's point `offset` (its
// frame) in the region about `position`, the link's rotation within `rotation_tolerance` (x, y,
// z, radians) of `orientation`; position and orientation in the frame `frame` ("" or "world":
// the world; else a body of the model that is fixed to the world).
struct MoveItPoseGoal {
  std::string link, frame, orientation_frame;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double position_tolerance = 0;  // the region's extent: a sphere's radius, a box's least half size
  Eigen::Vector3d rotation_tolerance = Eigen::Vector3d::Zero();
};

// One of goal_constraints: joint constraints, or a pose of a link.
struct MoveItGoalSet {
  std::string name;
  std::vector<MoveItJointGoal> joints;
  std::optional<MoveItPoseGoal> pose;
};

struct MoveItRequest {
  std::string path;
  std::string group;                 // group_name
  JointValues start;                 // start_state.joint_state
  std::vector<MoveItGoalSet> goals;  // goal_constraints: any of them
  double allowed_planning_time = 0;  // seconds; 0 when not given
  std::vector<std::string> notes;    // what was read but not used
};
// Throws InputError naming the file and key for a YAML that is not a request, a goal set with
// neither joint constraints nor a position and an orientation constraint on one link, a
// visibility constraint, a non-finite value, a negative tolerance, a non-unit quaternion.
MoveItRequest ReadMoveItRequest(const std::string& path);

// The scene options for a request: `options`, with the request's group_name as the arm's joint
// group when no joints are named (and the model has that group: else the arm is auto-detected).
SceneOptions RequestSceneOptions(const MoveItRequest& request, SceneOptions options);

// A request for a scene as a problem (src/model/problem.h): the start from start_state by name
// (joints the arm lacks ignored, missing arm joints refused); each joint goal set the arm's six
// values (a value outside the limits moved onto the limit when the tolerance allows it), the first
// as `goal`, the others as `more_goals`; or, when the first set is a pose, `goal_pose` (the link
// as the frame placed, its offset as BODY:X,Y,Z; the position and orientation in the world).
// InputError naming `request.path` and the key: a joint constraint on a joint the model lacks, pose
// goal frames that are not fixed to the world, a pose goal among several goal sets. Notes receive
// what was adapted.
Problem ProblemFromMoveItRequest(const MoveItRequest& request, const Scene& scene,
                                 const std::string& scene_path, std::vector<std::string>* notes);

// The arm's six values from values by name (other joints ignored); throws InputError naming
// `what` and each arm joint that is missing.
JointVector ArmValues(const Scene& scene, const JointValues& values, const std::string& what);

}  // namespace urplan
