// Ten lines against the installed package: load a scene, check a configuration, plan.
#include <urplan/collision/collision_checker.h>
#include <urplan/planning/planner.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto scene = urplan::Scene::Load(argv[1]);
  urplan::CollisionChecker checker(scene);
  const urplan::JointVector start = urplan::JointVector::Zero();
  std::printf("valid %d clearance %.4f\n", checker.IsValid(start), checker.Clearance(start));
  return checker.IsValid(start) ? 0 : 1;
}
