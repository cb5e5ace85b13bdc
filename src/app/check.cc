#include "src/app/check.h"

namespace urplan {

ConfigurationCheck CheckConfiguration(CollisionChecker& checker, const JointVector& q) {
  const Scene& scene = checker.scene();
  ConfigurationCheck out;
  out.within_limits = scene.WithinLimits(q);
  out.violations = scene.LimitViolations(q);
  out.valid = checker.IsValid(q);
  out.clearance = checker.Clearance(q);
  out.contacts = checker.Contacts(q);
  return out;
}

}  // namespace urplan
