// Inverse kinematics as the application does it (urplan ik, plan --goal-pose, Python's
// Scene.ik): a pose as the pendant writes it, in the base or the world frame, to every solution
// within the limits, each checked for collisions, valid ones first, then by distance from a
// configuration.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/collision/collision_checker.h"
#include "src/core/joint_input.h"
#include "src/kinematics/inverse_kinematics.h"

namespace urplan {

// The frame the target places: the TCP, or the site/body the target names. Throws InputError
// naming the site and listing the candidates when it does not exist.
Tcp TargetFrame(const Scene& scene, const std::string& site);
// The target pose in the arm's base frame.
Pose TargetInBase(const Scene& scene, const PoseTarget& target);
// A world pose in the base frame, and back.
Pose WorldToBase(const Scene& scene, const Pose& world);

struct IkCandidate {
  JointVector q = JointVector::Zero();
  int branch = 0;
  bool valid = false;
  double clearance = 0.0;         // metres, negative in contact (padding 0)
  std::vector<Contact> contacts;  // the touching pairs
  double distance = 0.0;          // joint-space distance from `near`
};

struct IkReport {
  IkOutcome outcome;
  std::vector<IkCandidate> candidates;  // valid first, then by distance from near
  std::string frame_name;
  int valid_count() const;
};

// Solves and checks every solution with `checker` (its padding decides validity).
IkReport SolvePose(const std::shared_ptr<const Scene>& scene, const PoseTarget& target,
                   CollisionChecker& checker, const IkOptions& options);

// {"pose": ..., "frame": ..., "site": ..., "method": ..., "singular": [...],
//  "solutions": [{"q", "branch", "valid", "clearance", "contacts"}]}
nlohmann::ordered_json ToJson(const Scene& scene, const PoseTarget& target, const IkReport& report);

}  // namespace urplan
