// The verifier: whole segments, not samples; sound bounds; limits, speeds, start and goal.
#include "src/certify/verifier.h"

#include <gtest/gtest.h>

#include <random>

#include "planners/planner.h"
#include "src/collision/collision_checker.h"
#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::SourcePath;

class SeedVerify : public ::testing::Test {
 protected:
  Problem problem_ = LoadProblem(SourcePath("mjcf/problems/seed.json"));
  std::shared_ptr<const Scene> scene_ = Scene::Load(problem_.scene_path);
};

TEST_F(SeedVerify, RejectsASegmentWhoseMiddleCollides) {
  CollisionChecker checker(scene_);
  // Both waypoints are valid: checking them alone would accept the path.
  ASSERT_TRUE(checker.IsValid(problem_.start));
  ASSERT_TRUE(checker.IsValid(problem_.goal));
  const VerifyReport r = Verify(scene_, {problem_.start, problem_.goal}, VerifyOptions{});
  EXPECT_FALSE(r.verified);
  ASSERT_FALSE(r.violations.empty());
  EXPECT_EQ(r.violations[0].kind, "collision");
  EXPECT_EQ(r.violations[0].segment, 0);
  EXPECT_NE(r.violations[0].message.find("obs_post"), std::string::npos) << r.violations[0].message;
}

TEST_F(SeedVerify, AcceptsAPlannedPathWithItsClearance) {
  const PlanResult plan = PlanPath("rrt-connect", scene_, problem_.start, problem_.goal, {});
  ASSERT_EQ(plan.status, PlanStatus::kSolved);
  VerifyOptions options;
  options.start = problem_.start;
  options.goal = problem_.goal;
  const VerifyReport r = Verify(scene_, plan.path, options);
  EXPECT_TRUE(r.verified);
  // The planner certified its segments to keep the padding (1 mm); verify's own walk visits
  // other configurations, so the smallest distances seen agree closely, not exactly.
  const double padding = PlannerOptions{}.padding;
  EXPECT_GE(plan.stats.min_clearance, padding);
  EXPECT_GE(r.min_clearance, padding);
  EXPECT_NEAR(r.min_clearance, plan.stats.min_clearance, 1e-4);
  EXPECT_GT(r.duration, 0.0);
  EXPECT_EQ(r.segments, static_cast<int>(plan.path.size()) - 1);
  // Asking for more clearance than the path has fails, naming the segment.
  options.clearance = r.min_clearance + 1e-4;
  const VerifyReport strict = Verify(scene_, plan.path, options);
  EXPECT_FALSE(strict.verified);
  EXPECT_EQ(strict.violations[0].kind, "clearance");
  // A different goal is caught.
  options.clearance = 0;
  options.goal = problem_.start;
  EXPECT_EQ(Verify(scene_, plan.path, options).violations[0].kind, "goal");
}

TEST_F(SeedVerify, SpeedAndAccelerationLimits) {
  const PlanResult plan = PlanPath("rrt-connect", scene_, problem_.start, problem_.goal, {});
  ASSERT_EQ(plan.status, PlanStatus::kSolved);
  VerifyOptions options;
  options.move.v = 4.0;  // above the UR5's pi rad/s, on a path long enough to reach it
  options.move.a = 20.0;
  const VerifyReport r = Verify(scene_, plan.path, options);
  EXPECT_FALSE(r.verified);
  bool speed = false, accel = false;
  for (const auto& v : r.violations) {
    speed = speed || v.kind == "speed";
    accel = accel || v.kind == "acceleration";
  }
  EXPECT_TRUE(speed);
  EXPECT_TRUE(accel);
}

TEST_F(SeedVerify, OutsideTheLimitsIsAViolation) {
  JointVector q = problem_.start;
  q[2] = DegToRad(181);
  const VerifyReport r = Verify(scene_, {problem_.start, q}, VerifyOptions{});
  EXPECT_FALSE(r.verified);
  EXPECT_EQ(r.violations[0].kind, "limits");
}

TEST_F(SeedVerify, BoundIsSoundOnRandomSegments) {
  // Accepted segments have no colliding sample at s-resolution 1e-4, and the reported clearance
  // is at most every sampled clearance.
  CollisionChecker checker(scene_);
  std::mt19937_64 rng(31);
  std::normal_distribution<double> n(0.0, 0.3);
  int accepted = 0;
  for (int t = 0; t < 40 && accepted < 12; ++t) {
    JointVector a = problem_.start, b;
    for (int i = 0; i < kArmJoints; ++i) a[i] += n(rng);
    b = a;
    for (int i = 0; i < kArmJoints; ++i) b[i] += n(rng);
    if (!checker.IsValid(a)) continue;
    const VerifyReport r = Verify(scene_, {a, b}, VerifyOptions{});
    if (!r.verified) continue;
    ++accepted;
    for (int k = 0; k <= 10000; ++k) {
      const JointVector q = a + (b - a) * (k / 10000.0);
      ASSERT_TRUE(checker.IsValid(q)) << "trial " << t << " sample " << k;
      if (k % 100 == 0) {
        EXPECT_LE(r.min_clearance, checker.Clearance(q, 10.0) + 1e-12);
      }
    }
  }
  EXPECT_GE(accepted, 5);
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

TEST(Verify, ASingleWaypointIsStillChecked) {
  const auto scene = Scene::Load(testing::SourcePath("mjcf/scenes/seed_workspace.xml"));
  const JointVector buried = (JointVector() << 0, 45, -90, 0, 0, 0).finished() * (kPi / 180);
  const VerifyReport r = Verify(scene, {buried}, VerifyOptions{});
  EXPECT_FALSE(r.verified);
  ASSERT_FALSE(r.violations.empty());
  EXPECT_EQ(r.violations[0].kind, "collision");
  EXPECT_GT(r.checks, 0);
}

TEST(Verify, LargeRequiredClearanceIsMeasured) {
  // A clearance above the certifier's measuring distance is still judged on real distances.
  const auto scene = Scene::Load(testing::SourcePath("mjcf/ur5.xml"));
  VerifyOptions options;
  options.clearance = 0.25;
  const JointVector q = JointVector::Zero();  // the arm stretched out: far from its own base
  EXPECT_EQ(Verify(scene, {q}, options).verified,
            CollisionChecker(scene).Clearance(q, 10.0) >= 0.25);
}

}  // namespace
}  // namespace urplan
