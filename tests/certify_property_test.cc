// Hunting for wrong certificates where they live: links exactly parallel to obstacles. Round
// pendant angles with q2 + q3 + q4 a multiple of 90 degrees make the wrist links exactly vertical
// or horizontal, parallel to posts, pillars and bars; pans in q1 keep them so, and moves in
// (q2, q3) with q4 compensating keep the sum. Every segment the certifier accepts is re-checked
// densely (max joint step 0.05 degrees) with MuJoCo's margin-0 contact test: none may touch.
// Also the segment of the report that drove the wrist 38 mm into the post (issue 14).
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "src/certify/certifier.h"
#include "src/certify/edge_certifier.h"
#include "src/certify/verifier.h"
#include "src/collision/collision_checker.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::SharedModel;
using testing::SourcePath;

JointVector Deg(double a, double b, double c, double d, double e, double f) {
  return (JointVector() << a, b, c, d, e, f).finished() * (kPi / 180.0);
}

// Segments per model (URPLAN_PROPERTY_SEGMENTS overrides).
int Segments() { return testing::CaseCount("URPLAN_PROPERTY_SEGMENTS", 20000, 500); }

// The first configuration closer than MuJoCo's contact along a-b, sampled at <= 0.05 degrees.
bool DenseFree(CollisionChecker& checker, const JointVector& a, const JointVector& b) {
  const double step = DegToRad(0.05);
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / step)));
  for (int i = 0; i <= n; ++i) {
    if (!checker.IsValid(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

// Whether the arm passes something on its way: a pair of arm and environment within 5 cm at the
// middle of the segment, and closer there than at either end.
bool Passes(CollisionChecker& checker, const JointVector& a, const JointVector& mid,
            const JointVector& b) {
  std::vector<double> da, dm, db;
  checker.PairDistances(a, 0.3, &da);
  checker.PairDistances(mid, 0.3, &dm);
  checker.PairDistances(b, 0.3, &db);
  const auto& pairs = checker.scene().collision_pairs();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!pairs[i].self && dm[i] < 0.05 && dm[i] < std::min(da[i], db[i])) return true;
  }
  return false;
}

struct Hunt {
  int segments = 0, certified = 0, colliding_rejected = 0, wrong = 0;
  int edge_certified = 0, padded_certified = 0;  // by EdgeCertifier, required 0 and kPadding
};

constexpr double kPadding = 0.001;

// Parallel-link segments in scene `path`: returns the tally; every certificate checked.
Hunt HuntParallel(const std::string& path, const std::string& tcp, std::uint64_t seed, int count) {
  SceneOptions options;
  options.tcp = tcp;
  auto scene = Scene::Load(path, options);
  CollisionChecker checker(scene), dense(scene), edge_checker(scene);
  CheckerOptions padded_options;
  // A micrometre less: a sample where the true distance is the padding to the nanometre may
  // measure a rounding below it.
  padded_options.padding = kPadding - 1e-6;
  CollisionChecker dense_padded(scene, padded_options);
  Certifier certifier(checker, 0.0);
  // The planners' certifier, on the bare geometry and with the planning padding.
  EdgeCertifier edges(edge_checker, 0.0), padded_edges(edge_checker, kPadding);
  std::mt19937_64 rng(seed);
  auto deg = [&](int lo, int hi) {
    return static_cast<double>(std::uniform_int_distribution<int>(lo, hi)(rng));
  };
  const double sums[] = {-270, -180, -90, 0, 90, 180, 270};
  const double wrists[] = {-90, 0, 90, 180};
  Hunt hunt;
  while (hunt.segments < count) {
    const double q2 = deg(-180, 0), q3 = deg(-160, 160);
    const double sum = sums[std::uniform_int_distribution<int>(0, 6)(rng)];
    const JointVector a = Deg(deg(-180, 180), q2, q3, sum - q2 - q3,
                              wrists[std::uniform_int_distribution<int>(0, 3)(rng)], deg(-90, 90));
    JointVector b = a;
    if (rng() % 2) {
      b[0] += DegToRad(deg(-30, 30));  // a pan: every link keeps its tilt
    } else {
      const double d2 = DegToRad(deg(-15, 15)), d3 = DegToRad(deg(-15, 15));
      b[1] += d2;
      b[2] += d3;
      b[3] -= d2 + d3;  // the wrist keeps its direction
    }
    if (!scene->WithinLimits(a) || !scene->WithinLimits(b) || !checker.IsValid(a) ||
        !checker.IsValid(b)) {
      continue;
    }
    // Targets only: segments that pass close by something or whose middle is in contact; the
    // rest are certified trivially.
    const JointVector mid = 0.5 * (a + b);
    if (checker.IsValid(mid) && !Passes(checker, a, mid, b)) continue;
    ++hunt.segments;
    const SegmentCertificate c = certifier.Certify(a, b);
    const bool free = DenseFree(dense, a, b);
    if (c.certified) {
      ++hunt.certified;
      if (!free) {
        ++hunt.wrong;
        ADD_FAILURE() << path << ": certified but collides: " << a.transpose() * (180 / kPi)
                      << " -> " << b.transpose() * (180 / kPi);
      }
    } else if (!free) {
      ++hunt.colliding_rejected;
    }
    // Either way round.
    const bool forward = rng() % 2;
    const SegmentCertificate e = forward ? edges.Certify(a, b) : edges.Certify(b, a);
    if (e.certified) {
      ++hunt.edge_certified;
      if (!free) {
        ++hunt.wrong;
        ADD_FAILURE() << path << ": edge certified but collides: " << a.transpose() * (180 / kPi)
                      << " -> " << b.transpose() * (180 / kPi);
      }
    }
    // The padded certificate re-checked on every fourth segment (dense sampling is the cost).
    if (padded_edges.Certify(a, b).certified) {
      ++hunt.padded_certified;
      if (hunt.segments % 4 == 0 && !DenseFree(dense_padded, a, b)) {
        ++hunt.wrong;
        ADD_FAILURE() << path << ": certified to keep " << kPadding
                      << " m but a sample is closer: " << a.transpose() * (180 / kPi) << " -> "
                      << b.transpose() * (180 / kPi);
      }
    }
  }
  std::printf(
      "%s: %d parallel-link segments, %d certified, %d colliding (all rejected); edge "
      "certifier: %d certified, %d keeping %.0f mm; %d wrong\n",
      path.c_str(), hunt.segments, hunt.certified, hunt.colliding_rejected, hunt.edge_certified,
      hunt.padded_certified, kPadding * 1000, hunt.wrong);
  return hunt;
}

TEST(CertifyProperty, ParallelLinksInTheSeedWorkspace) {
  const Hunt h = HuntParallel(SourcePath("mjcf/scenes/seed_workspace.xml"), "tcp", 1, Segments());
  EXPECT_EQ(h.wrong, 0);
  // The hunt must find what it hunts: many colliding segments near the posts, many certified.
  EXPECT_GT(h.colliding_rejected, h.segments / 200);
  EXPECT_GT(h.certified, h.segments / 5);
  EXPECT_GT(h.edge_certified, h.segments / 5);
  EXPECT_GT(h.padded_certified, h.segments / 10);
}

TEST(CertifyProperty, ParallelLinksOnMenageriesUr5e) {
  const std::string path = SharedModel("menagerie_ur5e/scene_capsules.xml");
  URPLAN_REQUIRE_SHARED(path);
  const Hunt h = HuntParallel(path, "attachment_site", 2, Segments() / 4);
  EXPECT_EQ(h.wrong, 0);
  EXPECT_GT(h.colliding_rejected, h.segments / 200);
  EXPECT_GT(h.certified, h.segments / 5);
}

// The pan of issue 14: wrist exactly vertical, past the post; once certified with 4 mm.
TEST(CertifyProperty, ThePanPastThePostIsRefused) {
  auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  CollisionChecker checker(scene);
  const JointVector a = Deg(178, -72, 142, -160, 90, 0), b = Deg(128, -72, 142, -160, 90, 0);
  ASSERT_TRUE(checker.IsValid(a));
  ASSERT_TRUE(checker.IsValid(b));
  EXPECT_FALSE(checker.IsValid(Deg(140.5, -72, 142, -160, 90, 0)));
  const VerifyReport r = Verify(scene, {a, b}, VerifyOptions{});
  EXPECT_FALSE(r.verified);
  EXPECT_LE(r.min_clearance, 0.0);
  ASSERT_FALSE(r.violations.empty());
  EXPECT_EQ(r.violations[0].kind, "collision");
  EXPECT_NE(r.violations[0].message.find("obs_post"), std::string::npos) << r.violations[0].message;
}

}  // namespace
}  // namespace urplan
