// A MoveIt motion plan request (moveit_msgs/MotionPlanRequest as YAML, as MotionBenchMaker and
// MoveIt's tools write it) as a start and goals for a scene (issue 36).
#pragma once

#include <string>
#include <vector>

#include "src/app/moveit.h"
#include "src/core/types.h"
#include "src/model/scene.h"

namespace urplan {

struct MoveItRequest {
  std::string group;
  JointValues start;               // start_state.joint_state
  std::vector<JointValues> goals;  // goal_constraints[k].joint_constraints, by name
  std::vector<std::string> notes;
};
// Throws InputError naming the file and key for a YAML that is not a request, a goal set with
// no joint constraints (position and orientation goals are not read yet), a non-finite value.
MoveItRequest ReadMoveItRequest(const std::string& path);

// The arm's six values from values by name (other joints ignored); throws InputError naming
// `what` and each arm joint that is missing.
JointVector ArmValues(const Scene& scene, const JointValues& values, const std::string& what);

}  // namespace urplan
