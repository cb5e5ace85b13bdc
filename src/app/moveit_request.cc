#include <cmath>

#include "src/app/moveit_request.h"
#include "src/app/moveit_yaml.h"

namespace urplan {

using namespace moveit_yaml;

MoveItRequest ReadMoveItRequest(const std::string& path) {
  const YAML::Node doc = Load(path);
  if (!doc["start_state"] && !doc["goal_constraints"]) {
    throw InputError(path +
                     ": not a motion plan request (moveit_msgs/MotionPlanRequest has "
                     "start_state and goal_constraints)");
  }
  MoveItRequest out;
  if (doc["group_name"]) out.group = doc["group_name"].as<std::string>();
  if (doc["start_state"] && doc["start_state"]["joint_state"]) {
    out.start = JointState(doc["start_state"]["joint_state"], {path, "start_state.joint_state"});
  }
  const YAML::Node goals = doc["goal_constraints"];
  if (!goals || !goals.IsSequence() || goals.size() == 0) {
    Where{path, "goal_constraints"}.Fail("expected a list of goal constraint sets");
  }
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const Where w = Where{path, "goal_constraints"}[i];
    const YAML::Node joints = goals[i]["joint_constraints"];
    if (!joints || !joints.IsSequence() || joints.size() == 0) {
      (w / "joint_constraints")
          .Fail("no joint constraints (position and orientation goals are not read yet)");
    }
    JointValues goal;
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const Where jw = (w / "joint_constraints")[k];
      if (!joints[k]["joint_name"]) (jw / "joint_name").Fail("expected a joint name");
      goal[joints[k]["joint_name"].as<std::string>()] =
          Number(joints[k]["position"], jw / "position");
    }
    out.goals.push_back(goal);
  }
  if (out.goals.size() > 1) {
    out.notes.push_back(path + ": " + std::to_string(out.goals.size()) +
                        " goal constraint sets: the first is planned to");
  }
  return out;
}

JointVector ArmValues(const Scene& scene, const JointValues& values, const std::string& what) {
  JointVector q;
  std::string missing;
  for (int i = 0; i < kArmJoints; ++i) {
    const auto it = values.find(scene.joint_names()[i]);
    if (it == values.end()) {
      missing += (missing.empty() ? "" : ", ") + scene.joint_names()[i];
      continue;
    }
    q[i] = it->second;
  }
  if (!missing.empty()) throw InputError(what + ": no value for the arm's joints " + missing);
  return q;
}

}  // namespace urplan
