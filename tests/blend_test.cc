// Blended corners: the certified triangle is sound, the blend extent is where the TCP can be
// within r, and corners that cut through an obstacle are refused.
#include "src/certify/blend.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "src/certify/certifier.h"
#include "src/certify/verifier.h"
#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::SourcePath;

class SeedBlend : public ::testing::Test {
 protected:
  Problem problem_ = LoadProblem(SourcePath("mjcf/problems/seed.json"));
  std::shared_ptr<const Scene> scene_ = Scene::Load(problem_.scene_path);
  CollisionChecker checker_{scene_};
  Kinematics kinematics_{scene_};
};

TEST_F(SeedBlend, CertifiedTrianglesAreSoundAndSomeCornersAreRefused) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  CollisionChecker sampler(scene_);
  int certified = 0, refused = 0, trials = 0;
  for (const double required : {0.0, 0.003}) {
    Certifier segments(checker_, required);
    BlendCertifier blends(checker_, kinematics_, required);
    int found = 0;
    while (found < 60 && trials < 5000) {
      ++trials;
      JointVector b;
      for (int j = 0; j < kArmJoints; ++j) {
        b[j] = scene_->lower()[j] + unit(rng) * (scene_->upper()[j] - scene_->lower()[j]);
      }
      // Corners near an obstacle, where a blend that cuts the corner can hit it.
      if (sampler.Clearance(b) > 0.03) continue;
      JointVector a = b, c = b;
      for (int j = 0; j < kArmJoints; ++j) {
        a[j] += (unit(rng) - 0.5) * 2.0;
        c[j] += (unit(rng) - 0.5) * 2.0;
      }
      if (!scene_->WithinLimits(a) || !scene_->WithinLimits(c)) continue;
      if (!segments.Certify(a, b).certified || !segments.Certify(b, c).certified) continue;
      ++found;
      const double r = 0.01 + 0.15 * unit(rng);
      const BlendCertificate cert = blends.Certify(a, b, c, r);
      if (!cert.certified) ++refused;
      if (!cert.certified) continue;
      ++certified;
      ASSERT_LT(cert.enter, 1.0);
      ASSERT_LT(cert.exit, 1.0);
      const JointVector enter = b + cert.enter * (a - b), exit = b + cert.exit * (c - b);
      // Every configuration of the triangle keeps the required clearance.
      for (int k = 0; k < 300; ++k) {
        double u = unit(rng), v = unit(rng);
        if (u + v > 1) u = 1 - u, v = 1 - v;
        const JointVector q = b + u * (enter - b) + v * (exit - b);
        ASSERT_GE(sampler.Clearance(q), required) << "a certified blend triangle is too close";
      }
      // Beyond the extent, the TCP is farther than r from the corner's TCP.
      const Eigen::Vector3d centre = kinematics_.TcpPose(b).pos;
      for (int k = 1; k <= 100; ++k) {
        // Over the whole segment, up to the neighbouring waypoint.
        const double u = cert.enter + (1.0 - cert.enter) * k / 100.0;
        ASSERT_GT((kinematics_.TcpPose(b + u * (a - b)).pos - centre).norm(), r * (1 - 1e-9));
      }
    }
  }
  EXPECT_GE(certified, 20) << "too few blends certified to test soundness";
  EXPECT_GE(refused, 3) << "no blend was refused: the corners are too easy";
}

TEST_F(SeedBlend, VerifierRefusesABlendThatCutsThroughThePost) {
  // Over the post with a corner: both legs are collision-free, but a blend with a large radius
  // cuts the corner through obs_post (the straight line start -> goal hits it).
  const JointVector start = problem_.start, goal = problem_.goal;
  JointVector corner = (start + goal) / 2;
  corner[1] -= 0.6;  // shoulder up
  Certifier segments(checker_);
  ASSERT_TRUE(segments.Certify(start, corner).certified);
  ASSERT_TRUE(segments.Certify(corner, goal).certified);
  VerifyOptions options;
  options.move.r = 0.05;
  const VerifyReport small = Verify(scene_, {start, corner, goal}, options);
  EXPECT_TRUE(small.verified);
  EXPECT_EQ(small.blends, 1);
  options.move.r = 0.2;
  const VerifyReport large = Verify(scene_, {start, corner, goal}, options);
  EXPECT_FALSE(large.verified);
  ASSERT_EQ(large.violations.size(), 1u);
  EXPECT_EQ(large.violations[0].kind, "blend");
  EXPECT_THAT(large.violations[0].message,
              HasSubstr("cuts into an obstacle: obs_post vs tool_col"));
  EXPECT_THAT(large.violations[0].message, HasSubstr("r = 0"));
  options.move.r = 0.3;
  EXPECT_THAT(Verify(scene_, {start, corner, goal}, options).violations.at(0).message,
              HasSubstr("cuts into an obstacle"));
  // Blends at the ends of a path cannot be certified.
  options.move.r = 0.05;
  ProgramMotion motion = ProgramMotion::Uniform({start, corner, goal}, options.move);
  motion.blend = {0.05, 0.0, 0.0};
  EXPECT_THAT(Verify(scene_, motion, options).violations.at(0).message,
              HasSubstr("first or last waypoint"));
}

// A long pan into a corner brings the TCP back next to it: the previous waypoint's TCP is inside
// the blend sphere although the middle of the segment is far outside. The controller's blend
// would start at the previous waypoint; the corner is refused, not certified on a small triangle.
TEST_F(SeedBlend, AWaypointInsideTheSphereOfTheNextIsRefused) {
  const JointVector corner = problem_.start;
  JointVector previous = corner;
  previous[0] += previous[0] > 0 ? -(2 * kPi - 0.06) : 2 * kPi - 0.06;
  ASSERT_TRUE(scene_->WithinLimits(previous));
  const double apart = (kinematics_.TcpPose(previous).pos - kinematics_.TcpPose(corner).pos).norm();
  const double middle =
      (kinematics_.TcpPose((previous + corner) / 2).pos - kinematics_.TcpPose(corner).pos).norm();
  ASSERT_LT(apart, 0.05);
  ASSERT_GT(middle, 0.2);
  BlendCertifier blends(checker_, kinematics_, 0.0);
  const BlendCertificate c = blends.Certify(previous, corner, problem_.goal, 0.05);
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.failure, BlendCertificate::Failure::kTooLarge);
  VerifyOptions options;
  options.move.r = 0.05;
  const VerifyReport report = Verify(scene_, {previous, corner, problem_.goal}, options);
  EXPECT_FALSE(report.verified);
  bool named = false;
  for (const Violation& v : report.violations) {
    named = named || (v.kind == "blend" && v.segment == 1 &&
                      v.message.find("waypoint lies inside the blend sphere") != std::string::npos);
  }
  EXPECT_TRUE(named);
}

// Two corners whose blend regions share the segment between them: each waypoint is outside the
// other's sphere, but the second blend would begin before the first ends.
TEST_F(SeedBlend, OverlappingNeighbouringBlendsAreRefused) {
  const JointVector a = problem_.start;
  JointVector b = a, c = a, d = a;
  b[1] -= 0.3;
  c = b;
  c[0] += 0.12;
  d = c;
  d[1] += 0.3;
  const double bc = (kinematics_.TcpPose(b).pos - kinematics_.TcpPose(c).pos).norm();
  const double r = 0.7 * bc;  // each sphere reaches past the middle of b-c
  Certifier segments(checker_);
  for (const auto& [p, q] : {std::pair{a, b}, {b, c}, {c, d}}) {
    ASSERT_TRUE(segments.Certify(p, q).certified);
  }
  BlendCertifier blends(checker_, kinematics_, 0.0);
  const BlendCertificate first = blends.Certify(a, b, c, r);
  const BlendCertificate second = blends.Certify(b, c, d, r);
  ASSERT_NE(first.failure, BlendCertificate::Failure::kTooLarge);
  ASSERT_NE(second.failure, BlendCertificate::Failure::kTooLarge);
  EXPECT_GE(first.exit + second.enter, 1.0);
  VerifyOptions options;
  options.move.r = r;
  const VerifyReport report = Verify(scene_, {a, b, c, d}, options);
  EXPECT_FALSE(report.verified);
  ASSERT_FALSE(report.violations.empty());
  EXPECT_EQ(report.violations.back().segment, 2);
  EXPECT_THAT(report.violations.back().message, HasSubstr("would overlap the blend at waypoint 1"));
  // Half the radius: no overlap.
  options.move.r = 0.3 * bc;
  const VerifyReport smaller = Verify(scene_, {a, b, c, d}, options);
  for (const Violation& v : smaller.violations) {
    EXPECT_EQ(v.message.find("overlap"), std::string::npos) << v.message;
  }
}

}  // namespace
}  // namespace urplan
