// The potential field: mj_jac Jacobians, convergence without obstacles, escape from a designed
// local minimum.
#include "planners/potential_field.h"

#include <gtest/gtest.h>

#include <random>

#include "src/kinematics/jacobian.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::SourcePath;

TEST(Jacobian, MatchesFiniteDifferencesAtControlPoints) {
  const auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  const mjModel* m = scene->query_model();
  const DataPtr data = MakeData(m);
  mjData* d = data.get();
  std::mt19937_64 rng(4);
  auto world = [&](int body, const Eigen::Vector3d& local) {
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(d->xmat + 9 * body);
    return Eigen::Vector3d(Eigen::Vector3d(d->xpos + 3 * body) + rot * local);
  };
  double worst = 0;
  for (int n = 0; n < 100; ++n) {
    const JointVector q = SampleUniform(*scene, rng);
    // Body origins, the TCP and a point on each arm geom's surface region.
    std::vector<std::pair<int, Eigen::Vector3d>> points;
    for (int j : scene->joint_ids()) points.push_back({m->jnt_bodyid[j], Eigen::Vector3d::Zero()});
    points.push_back({scene->tcp().body, scene->tcp().pos});
    for (int g = 0; g < m->ngeom; ++g) {
      if (scene->geom_role(g) == GeomRole::kArm) {
        points.push_back({m->geom_bodyid[g], Eigen::Vector3d(m->geom_pos + 3 * g) +
                                                 Eigen::Vector3d(0.03, -0.02, 0.05)});
      }
    }
    for (const auto& [body, local] : points) {
      PrepareJacobians(*scene, q, d);
      const PointJacobian jac = ArmJacobian(*scene, d, world(body, local), body);
      for (int i = 0; i < kArmJoints; ++i) {
        const double h = 1e-6;
        JointVector plus = q, minus = q;
        plus[i] += h;
        minus[i] -= h;
        PrepareJacobians(*scene, plus, d);
        const Eigen::Vector3d a = world(body, local);
        PrepareJacobians(*scene, minus, d);
        const Eigen::Vector3d b = world(body, local);
        worst = std::max(worst, ((a - b) / (2 * h) - jac.col(i)).cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(PotentialField, ConvergesWithoutObstaclesFromTwentyRandomStarts) {
  const auto scene = Scene::Load(SourcePath("mjcf/ur5.xml"));  // only the arm's own links
  CollisionChecker checker(scene);
  const JointVector goal = (JointVector() << 0.5, -1.2, 1.4, -1.8, -1.5, 0.3).finished();
  ASSERT_TRUE(checker.IsValid(goal));
  std::mt19937_64 rng(8);
  int tried = 0;
  // Twenty starts; five in sanitizer builds (each plan is ~20x slower there).
  const int starts = testing::CaseCount("URPLAN_PF_STARTS", 20, 5);
  while (tried < starts) {
    const JointVector start = SampleUniform(*scene, rng);
    if (!checker.IsValid(start) || checker.Clearance(start) < 0.01) continue;
    ++tried;
    PlannerOptions options;
    options.seed = static_cast<std::uint64_t>(tried);
    options.time_limit = testing::kSafetyNetSeconds;  // the descent's own budget decides
    const PlanResult r = PlanPath("pf", scene, start, goal, options);
    EXPECT_EQ(r.status, PlanStatus::kSolved) << "start " << tried << ": " << r.message;
    if (r.status == PlanStatus::kSolved) {
      EXPECT_EQ(r.path.back(), goal);
    }
  }
}

TEST(PotentialField, EscapesADesignedLocalMinimum) {
  // A square of capsules symmetric about the TCP's way from start to goal (tests/data).
  const Problem problem = LoadProblem(SourcePath("tests/data/local_minimum.json"));
  const auto scene = Scene::Load(problem.scene_path);
  int escaped = 0;
  // Five seeds; two in sanitizer builds.
  const int seeds = testing::CaseCount("URPLAN_PF_SEEDS", 5, 2);
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    PlannerOptions options;
    options.seed = seed;
    options.time_limit = testing::kSafetyNetSeconds;  // the descent's own budget decides
    const PlanResult r = PlanPath("pf", scene, problem.start, problem.goal, options);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << "seed " << seed << ": " << r.message;
    EXPECT_GT(r.stats.min_clearance, 0.0);
    escaped += r.stats.escapes > 0;
  }
  EXPECT_EQ(escaped, seeds);  // descent alone stops at the square every time
}

TEST(PotentialField, FailureSaysWhereItGotStuck) {
  const Problem problem = LoadProblem(SourcePath("tests/data/wall.json"));
  const auto scene = Scene::Load(problem.scene_path);
  PlannerOptions options;
  options.time_limit = 0.3;
  const PlanResult r = PlanPath("pf", scene, problem.start, problem.goal, options);
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_NE(r.message.find("stuck at q = ["), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("TCP at ("), std::string::npos);
  EXPECT_NE(r.message.find("escapes tried"), std::string::npos);
  EXPECT_GT(r.stats.escapes, 0);
}

}  // namespace
}  // namespace urplan
