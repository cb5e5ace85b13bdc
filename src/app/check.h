// A configuration as `urplan check` and Python's Scene.check see it: within the limits (and
// which joints are not), valid, its clearance, the contacts.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "src/collision/collision_checker.h"

namespace urplan {

struct ConfigurationCheck {
  bool within_limits = false;
  std::vector<LimitViolation> violations;
  bool valid = false;
  double clearance = 0.0;  // metres; negative when in contact
  std::vector<Contact> contacts;
};

ConfigurationCheck CheckConfiguration(CollisionChecker& checker, const JointVector& q);

// {"geom1", "geom2", "body1", "body2", "dist"} with the scene's names.
nlohmann::ordered_json ContactJson(const Scene& scene, const Contact& contact);

}  // namespace urplan
