// EdgeCertifier, the planners' certified edges: every certificate re-checked by dense sampling
// on our own arms (the UR5 seed workspace, the mesh arm among boxes, cylinders, an ellipsoid and
// a mesh post, the URDF arm), answers independent of the order and of the cache, and parts of
// certified segments inherited.
#include "src/certify/edge_certifier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "src/certify/certifier.h"
#include "src/collision/collision_checker.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::SourcePath;

constexpr double kPadding = 0.001;

// Every configuration along a-b at <= 0.05 degrees is valid for `checker`.
bool DenseValid(CollisionChecker& checker, const JointVector& a, const JointVector& b) {
  const int n =
      std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / DegToRad(0.05))));
  for (int i = 0; i <= n; ++i) {
    if (!checker.IsValid(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

// Every configuration along a-b at <= 0.05 degrees keeps `clearance` (the checker's sound
// distance, MuJoCo's depth near contact). Not IsValid at that padding: it refused a URDF-arm
// configuration 6.0 mm clear at 0.999 mm only (valid at 0.9 and 1.0 mm; probably a GJK bound
// stopping just above the cap, inside the 1 mm band where MuJoCo is asked too; not confirmed).
bool DenseClear(CollisionChecker& checker, const JointVector& a, const JointVector& b,
                double clearance) {
  const int n =
      std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / DegToRad(0.05))));
  for (int i = 0; i <= n; ++i) {
    if (checker.Clearance(a + (b - a) * (static_cast<double>(i) / n), 2 * clearance + 1e-3) <
        clearance) {
      return false;
    }
  }
  return true;
}

JointVector Random(const Scene& scene, std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < kArmJoints; ++i) {
    q[i] = std::uniform_real_distribution<double>(scene.lower()[i], scene.upper()[i])(rng);
  }
  return q;
}

struct Tally {
  int segments = 0, certified = 0, refused_colliding = 0;
};

// Random segments of 0.05 to 0.8 rad between valid configurations, half of them through a
// configuration in collision, kept when they pass within 3 cm of something at their middle or
// collide there; each certificate (required 0 and the padding) re-checked.
Tally Hunt(const std::string& path, std::uint64_t seed, int count) {
  auto scene =
      Scene::Load(path, path.find("arm6.urdf") != std::string::npos ? testing::UrdfArmOptions()
                                                                    : SceneOptions{});
  CollisionChecker checker(scene), bare(scene);
  EdgeCertifier edges(checker, 0.0), padded_edges(checker, kPadding);
  std::mt19937_64 rng(seed);
  Tally t;
  int tries = 0;
  while (t.segments < count && ++tries < 200 * count) {
    // Every other segment runs through a configuration in collision (random ones seldom do).
    const bool through_collision = tries % 2 == 0;
    JointVector m = Random(*scene, rng);
    while (through_collision && bare.IsValid(m)) m = Random(*scene, rng);
    JointVector a, b;
    // Through a collision: directions and lengths until both ends are free (or give up).
    for (int draw = 0; draw < (through_collision ? 50 : 1); ++draw) {
      const JointVector dir = (Random(*scene, rng) - m).normalized();
      const double length = std::uniform_real_distribution<double>(0.05, 0.8)(rng);
      a = m - 0.5 * length * dir;
      b = m + 0.5 * length * dir;
      if (scene->WithinLimits(a) && scene->WithinLimits(b) && bare.IsValid(a) && bare.IsValid(b)) {
        break;
      }
    }
    if (!scene->WithinLimits(a)) continue;
    if (!scene->WithinLimits(b) || !bare.IsValid(a) || !bare.IsValid(b)) continue;
    const JointVector mid = 0.5 * (a + b);
    if (bare.IsValid(mid) && bare.Clearance(mid, 0.03) >= 0.03) continue;
    ++t.segments;
    const bool free = DenseValid(bare, a, b);
    const SegmentCertificate c = edges.Certify(a, b);
    if (c.certified) {
      ++t.certified;
      EXPECT_TRUE(free) << path << ": certified but collides: " << a.transpose() << " -> "
                        << b.transpose();
    } else if (!free) {
      ++t.refused_colliding;
    }
    if (padded_edges.Certify(a, b).certified) {
      EXPECT_TRUE(DenseClear(bare, a, b, kPadding - 1e-6))
          << path << ": certified to keep 1 mm, a sample is closer: " << a.transpose() << " -> "
          << b.transpose();
    }
  }
  std::printf("%s: %d segments, %d certified, %d colliding refused\n", path.c_str(), t.segments,
              t.certified, t.refused_colliding);
  return t;
}

int Count() { return testing::CaseCount("URPLAN_EDGE_SEGMENTS", 600, 150); }

TEST(EdgeCertifier, CertificatesHoldInTheSeedWorkspace) {
  const Tally t = Hunt(SourcePath("mjcf/scenes/seed_workspace.xml"), 1, Count());
  EXPECT_GT(t.certified, t.segments / 4);
  EXPECT_GT(t.refused_colliding, t.segments / 30);
}

TEST(EdgeCertifier, CertificatesHoldForTheMeshArmAmongBoxesCylindersAndMeshes) {
  const Tally t = Hunt(SourcePath("tests/data/mesh_arm/mesh_cell.xml"), 2, Count());
  EXPECT_GT(t.certified, t.segments / 4);
  EXPECT_GT(t.refused_colliding, t.segments / 30);
}

TEST(EdgeCertifier, CertificatesHoldForTheUrdfArm) {
  const Tally t = Hunt(SourcePath("tests/data/urdf_arm/arm6.urdf"), 3, Count());
  EXPECT_GT(t.certified, t.segments / 4);
  EXPECT_GT(t.refused_colliding, t.segments / 30);
}

TEST(EdgeCertifier, AnswersTheSameEitherWayRoundAndFromTheCache) {
  auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  CollisionChecker checker(scene), other(scene);
  std::mt19937_64 rng(4);
  int compared = 0;
  while (compared < 200) {
    const JointVector a = Random(*scene, rng), b = a + 0.3 * (Random(*scene, rng) - a);
    if (!checker.IsValid(a) || !checker.IsValid(b)) continue;
    ++compared;
    EdgeCertifier fresh(other, kPadding), cached(checker, kPadding);
    const SegmentCertificate ab = fresh.Certify(a, b);
    const SegmentCertificate ba = cached.Certify(b, a);
    EXPECT_EQ(ab.certified, ba.certified);
    EXPECT_EQ(ab.checks, ba.checks);
    EXPECT_NEAR(ab.s, 1.0 - ba.s, 1e-12);
    EXPECT_EQ(ab.min_clearance, ba.min_clearance);
    const std::optional<SegmentCertificate> known = cached.Known(a, b);
    ASSERT_TRUE(known.has_value());
    EXPECT_EQ(known->certified, ab.certified);
    EXPECT_NEAR(known->s, ab.s, 1e-12);
    const std::int64_t walks = cached.walks();
    EXPECT_EQ(cached.Certify(a, b).certified, ab.certified);
    EXPECT_EQ(cached.walks(), walks);  // from the cache
  }
}

TEST(EdgeCertifier, RefusesThePanPastThePostAndInheritsOnlyFromCertifiedSegments) {
  auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  CollisionChecker checker(scene);
  EdgeCertifier edges(checker, 0.0);
  const double d = kPi / 180;
  const JointVector a = (JointVector() << 178, -72, 142, -160, 90, 0).finished() * d;
  const JointVector b = (JointVector() << 128, -72, 142, -160, 90, 0).finished() * d;
  const SegmentCertificate pan = edges.Certify(a, b);
  EXPECT_FALSE(pan.certified);
  EXPECT_NE(pan.failure, SegmentCertificate::Failure::kNone);  // too close, or creeping there
  EXPECT_NE(scene->GeomName(pan.geom1) + scene->GeomName(pan.geom2), "");
  const JointVector mid = 0.5 * (a + b);
  EXPECT_FALSE(edges.Inherit(a, b, a, mid));
  EXPECT_FALSE(edges.Known(a, mid).has_value());
  // A short free piece of the same pan, then a part of it.
  const JointVector c = (JointVector() << 178, -72, 142, -160, 90, 0).finished() * d;
  const JointVector e = (JointVector() << 170, -72, 142, -160, 90, 0).finished() * d;
  ASSERT_TRUE(edges.Certify(c, e).certified);
  const JointVector part = c + 0.25 * (e - c);
  EXPECT_TRUE(edges.Inherit(c, e, part, e));
  const std::optional<SegmentCertificate> known = edges.Known(part, e);
  ASSERT_TRUE(known.has_value());
  EXPECT_TRUE(known->certified);
}

}  // namespace
}  // namespace urplan
