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

nlohmann::ordered_json ContactJson(const Scene& scene, const Contact& contact) {
  const mjModel* m = scene.model();
  return {{"geom1", scene.GeomName(contact.geom1)},
          {"geom2", scene.GeomName(contact.geom2)},
          {"body1", scene.BodyName(m->geom_bodyid[contact.geom1])},
          {"body2", scene.BodyName(m->geom_bodyid[contact.geom2])},
          {"dist", contact.dist}};
}

}  // namespace urplan
