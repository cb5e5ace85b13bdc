// A configuration as `urplan check` and Python's Scene.check see it: within the limits (and
// which joints are not), valid, its clearance, the contacts.
#pragma once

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

}  // namespace urplan
