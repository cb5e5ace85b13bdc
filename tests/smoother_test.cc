// Post-processing and certification on the seed workspace.
#include "planners/smoother.h"

#include <gtest/gtest.h>

#include <random>

#include "planners/planner.h"
#include "src/certify/certifier.h"
#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::SourcePath;

class SeedSmoothing : public ::testing::Test {
 protected:
  Problem problem_ = LoadProblem(SourcePath("mjcf/problems/seed.json"));
  std::shared_ptr<const Scene> scene_ = Scene::Load(problem_.scene_path);
  CollisionChecker checker_{scene_};
  MotionValidator motion_{checker_, DegToRad(1.0)};
  StopCondition never_;

  Path RawPath(std::uint64_t seed) {
    PlannerOptions options;
    options.seed = seed;
    options.smooth = false;
    return PlanPath("rrt-connect", scene_, problem_.start, problem_.goal, options).raw_path;
  }
};

TEST_F(SeedSmoothing, NeverLongerAndEveryNewSegmentValid) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Path raw = RawPath(seed);
    ASSERT_GE(raw.size(), 2u);
    std::mt19937_64 rng(seed);
    const Path pruned = PruneToFarthestVisible(raw, motion_, never_);
    const Path report = RemoveVisibleWaypoints(raw, motion_, never_);
    const Path cut = Shortcut(report, motion_, rng, 100, never_);
    const Path smooth = Smooth(raw, motion_, rng, 100, never_);
    for (const Path* p : {&pruned, &report, &cut, &smooth}) {
      EXPECT_LE(PathLength(*p), PathLength(raw) + 1e-12);
      EXPECT_EQ(p->front(), raw.front());
      EXPECT_EQ(p->back(), raw.back());
      for (std::size_t i = 1; i < p->size(); ++i) EXPECT_TRUE(motion_.Valid((*p)[i - 1], (*p)[i]));
    }
    EXPECT_LE(PathLength(cut), PathLength(report) + 1e-12);
  }
}

TEST_F(SeedSmoothing, ReportRuleReachesAFixedPoint) {
  const Path smooth = RemoveVisibleWaypoints(RawPath(3), motion_, never_);
  for (std::size_t i = 1; i + 1 < smooth.size(); ++i) {
    EXPECT_FALSE(motion_.Valid(smooth[i - 1], smooth[i + 1])) << "waypoint " << i << " could go";
  }
}

TEST(Smoothing, RemoveCollinearKeepsCornersOnly) {
  JointVector a = JointVector::Zero(), b = a, c = a, d = a;
  b[0] = 1;
  c[0] = 2;
  d[0] = 2;
  d[1] = 1;
  const Path out = RemoveCollinear({a, b, b, c, d});
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], a);
  EXPECT_EQ(out[1], c);
  EXPECT_EQ(out[2], d);
}

TEST_F(SeedSmoothing, CertifierAgreesWithDenseSampling) {
  // Random short segments near the start: when certified, dense sampling finds nothing; when
  // dense sampling finds a collision, the certifier refuses.
  Certifier certifier(checker_);
  std::mt19937_64 rng(21);
  std::normal_distribution<double> n(0.0, 0.4);
  int certified = 0, refused = 0;
  // 200 segments; 60 in sanitizer builds.
  const int trials = testing::CaseCount("URPLAN_DENSE_SEGMENTS", 200, 60);
  for (int t = 0; t < trials; ++t) {
    JointVector a = problem_.start, b = problem_.goal;
    for (int i = 0; i < kArmJoints; ++i) {
      a[i] += n(rng);
      b[i] = a[i] + n(rng);
    }
    if (!checker_.IsValid(a)) continue;
    const SegmentCertificate c = certifier.Certify(a, b);
    bool dense_free = true;
    const int pieces = SegmentPieces(a, b, DegToRad(0.02));
    for (int k = 0; k <= pieces && dense_free; ++k) {
      dense_free = checker_.IsValid(a + (b - a) * (static_cast<double>(k) / pieces));
    }
    if (c.certified) {
      ++certified;
      EXPECT_TRUE(dense_free) << "trial " << t;
      EXPECT_GT(c.min_clearance, 0.0);
    } else {
      ++refused;
    }
    if (!dense_free) {
      EXPECT_FALSE(c.certified) << "trial " << t;
    }
  }
  EXPECT_GT(certified, trials / 10);
  EXPECT_GT(refused, trials / 10);
}

TEST_F(SeedSmoothing, CertifierNamesTheBlockingPair) {
  Certifier certifier(checker_);
  const SegmentCertificate c = certifier.Certify(problem_.start, problem_.goal);
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.failure, SegmentCertificate::Failure::kTooClose);
  EXPECT_EQ(scene_->GeomName(c.geom1), "obs_post");
  EXPECT_GT(c.s, 0.0);
  EXPECT_LT(c.s, 1.0);
  EXPECT_LT(c.min_clearance, 0.0);
}

TEST_F(SeedSmoothing, RequiredClearanceIsEnforced) {
  const double start_clearance = checker_.Clearance(problem_.start);
  Certifier strict(checker_, start_clearance + 0.001);
  EXPECT_FALSE(strict.Certify(problem_.start, problem_.start).certified);
  Certifier loose(checker_, start_clearance / 2);
  EXPECT_TRUE(loose.Certify(problem_.start, problem_.start).certified);
}

TEST(MotionBound, WeightsBoundTheRealMotion) {
  // For random small moves, no geom centre moves farther, relative to the other geom of a pair,
  // than the pair's motion weight allows.
  const auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  CollisionChecker a(scene), b(scene);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 0.01);
  for (int t = 0; t < 500; ++t) {
    const JointVector q = SampleUniform(*scene, rng);
    JointVector dq;
    for (int i = 0; i < kArmJoints; ++i) dq[i] = n(rng);
    a.Clearance(q);
    b.Clearance(q + dq);
    for (const GeomPair& p : scene->collision_pairs()) {
      if (p.self) continue;  // environment pairs: the arm geom's own displacement
      const int g = scene->geom_role(p.geom1) == GeomRole::kArm ? p.geom1 : p.geom2;
      const Eigen::Vector3d x0(a.data()->geom_xpos + 3 * g), x1(b.data()->geom_xpos + 3 * g);
      EXPECT_LE((x1 - x0).norm(), p.motion_weight.dot(dq.cwiseAbs()) * (1 + 1e-9) + 1e-12);
    }
  }
}

}  // namespace
}  // namespace urplan
