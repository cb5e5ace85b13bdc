// CertifyBox, the certificate behind an exported program's start guard: every configuration
// within the tolerance of the start keeps the clearance. Hunted where it could be wrong: at the
// box's corners and faces, in boxes certified only after halving, and around a configuration a
// hair from contact whose box holds a colliding configuration.
#include <gtest/gtest.h>

#include <random>

#include "src/certify/certifier.h"
#include "src/collision/collision_checker.h"
#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::SourcePath;

// Random configurations of the box: a third at corners, a third on faces, the rest inside.
std::vector<JointVector> BoxSamples(const JointVector& c, double h, int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<JointVector> out;
  for (int k = 0; k < n; ++k) {
    JointVector q;
    for (int i = 0; i < kArmJoints; ++i) {
      const double x = u(rng);
      q[i] = c[i] + h * (k % 3 == 0 ? (x < 0 ? -1.0 : 1.0) : x);
    }
    if (k % 3 == 1) q[k % kArmJoints] = c[k % kArmJoints] + (u(rng) < 0 ? -h : h);
    out.push_back(q);
  }
  return out;
}

// The clearance at every sample is at least the certificate's bound (less the checker's own
// measuring tolerance: it never reports more than the truth, and at most 2e-5 m + 1e-4 less).
void ExpectBoundHolds(CollisionChecker& checker, const BoxCertificate& box, const JointVector& c,
                      int n) {
  ASSERT_TRUE(box.certified);
  double worst = 1e9;
  for (const JointVector& q : BoxSamples(c, box.half_width, n, 7)) {
    const double d = checker.Clearance(q);
    worst = std::min(worst, d);
    ASSERT_GE(d, box.clearance_bound - 2e-5 - 1e-4 * d) << q.transpose();
  }
  EXPECT_GE(worst, box.clearance_bound - 2e-4);
}

TEST(StartBox, TheSeedStartsBoxAtTheDefaultToleranceHoldsAtEverySample) {
  const ProblemScene seed = LoadProblemScene(SourcePath("mjcf/problems/seed.json"));
  const Problem& problem = seed.problem;
  CollisionChecker checker(seed.scene);
  const BoxCertificate box = CertifyBox(checker, problem.start, 0.01, 0.0);
  EXPECT_TRUE(box.certified);
  EXPECT_EQ(box.checks, 1);  // the start's distances alone
  EXPECT_GT(box.certifiable_half_width, 0.01);
  EXPECT_LT(box.clearance_bound, box.centre_clearance);
  ExpectBoundHolds(checker, box, problem.start,
                   testing::CaseCount("URPLAN_BOX_SAMPLES", 3000, 300));
  // With a required clearance the box is held to it too.
  const BoxCertificate padded = CertifyBox(checker, problem.start, 0.01, 0.005);
  EXPECT_TRUE(padded.certified);
  EXPECT_GE(padded.clearance_bound, 0.005);
  // A requirement above the start's own clearance: refused at the centre.
  const BoxCertificate above = CertifyBox(checker, problem.start, 0.01, 0.0195);
  EXPECT_FALSE(above.certified);
  EXPECT_TRUE(above.too_close);
}

TEST(StartBox, ABoxCertifiedByHalvingHoldsAtEverySample) {
  const ProblemScene seed = LoadProblemScene(SourcePath("mjcf/problems/seed.json"));
  const Problem& problem = seed.problem;
  CollisionChecker checker(seed.scene);
  const double alone = CertifyBox(checker, problem.start, 0.01, 0.0).certifiable_half_width;
  // Wider than the start's distances certify alone: halving must do the rest, or it is refused.
  int halved = 0;
  for (const double factor : {1.2, 1.5, 2.0, 3.0}) {
    const BoxCertificate box = CertifyBox(checker, problem.start, factor * alone, 0.0, 20000);
    if (!box.certified) continue;
    EXPECT_GT(box.checks, 1) << factor;
    ++halved;
    ExpectBoundHolds(checker, box, problem.start,
                     testing::CaseCount("URPLAN_BOX_SAMPLES", 3000, 300));
  }
  EXPECT_GE(halved, 1) << "no box wider than the centre's bound was certified by halving";
}

TEST(StartBox, ABoxThatHoldsAContactIsNeverCertified) {
  // The straight line from the seed start to its goal runs into the post: find where contact
  // begins, and centre boxes just before it.
  const ProblemScene seed = LoadProblemScene(SourcePath("mjcf/problems/seed.json"));
  const Problem& problem = seed.problem;
  CollisionChecker checker(seed.scene);
  const JointVector a = problem.start, b = problem.goal;
  double lo = 0.0, hi = 0.0;
  while (hi < 1.0 && checker.Clearance(a + hi * (b - a)) > 0) hi += 0.01;
  ASSERT_GT(checker.Clearance(a + lo * (b - a)), 0.0);
  ASSERT_LT(checker.Clearance(a + hi * (b - a)), 0.0);
  for (int i = 0; i < 60; ++i) {
    const double mid = (lo + hi) / 2;
    (checker.Clearance(a + mid * (b - a)) > 0 ? lo : hi) = mid;
  }
  const double step = (b - a).cwiseAbs().maxCoeff();
  for (const double gap : {1e-6, 1e-4, 1e-3, 1e-2}) {
    const JointVector centre = a + (lo - gap) * (b - a);
    const JointVector inside = a + (hi + gap) * (b - a);  // in contact
    ASSERT_LT(checker.Clearance(inside), 0.0) << gap;
    const double h = (inside - centre).cwiseAbs().maxCoeff() * 1.0001;
    EXPECT_LE(h, 2 * gap * step * 1.01);
    const BoxCertificate box = CertifyBox(checker, centre, h, 0.0, 20000);
    EXPECT_FALSE(box.certified) << "gap " << gap << ": a box holding a contact was certified";
  }
}

TEST(StartBox, BadArgumentsAreRefused) {
  const ProblemScene seed = LoadProblemScene(SourcePath("mjcf/problems/seed.json"));
  const Problem& problem = seed.problem;
  CollisionChecker checker(seed.scene);
  EXPECT_THROW(CertifyBox(checker, problem.start, -0.01, 0.0), InputError);
  EXPECT_THROW(CertifyBox(checker, problem.start, std::nan(""), 0.0), InputError);
  EXPECT_THROW(CertifyBox(checker, problem.start, 0.01, -1.0), InputError);
  const BoxCertificate zero = CertifyBox(checker, problem.start, 0.0, 0.0);
  EXPECT_TRUE(zero.certified);
  EXPECT_NEAR(zero.clearance_bound, zero.centre_clearance, 1e-12);
}

}  // namespace
}  // namespace urplan
