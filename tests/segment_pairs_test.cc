// The checker's batched sphere and capsule pairs (src/collision/segment_pairs.h), and the pairs it
// screens by covers and box faces: their bounds never exceed the true distance, equal
// SegmentPairBound where they measure segment to segment, and the checker's answers (IsValid,
// PairDistances) are those of its pair-by-pair path.
#include "src/collision/segment_pairs.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "planners/planner.h"
#include "src/collision/collision_checker.h"
#include "src/core/geom_distance.h"
#include "src/model/mujoco_ptr.h"
#include "tests/distance_reference.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::SourcePath;
using testing::TempDir;

// A six-joint arm of capsules with a sphere on its wrist and a point-like capsule on its last
// link (a capsule of length 2e-14: a point to the bounds), among spheres and capsules at every
// angle, some parallel to the links: every case of the closest-points computation (segment, point,
// parallel) occurs, and many pairs are within millimetres of each other.
constexpr char kArm[] = R"(<mujoco model="pairs_arm">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <geom type="capsule" size="0.04"/>
    <joint type="hinge" range="-3.14159 3.14159"/>
  </default>
  <worldbody>
    <geom name="ball_a" type="sphere" size="0.08" pos="0.45 0.1 0.45"/>
    <geom name="ball_b" type="sphere" size="0.05" pos="-0.3 0.35 0.25"/>
    <geom name="rod_x" fromto="-0.6 -0.4 0.5 0.6 -0.4 0.5" size="0.03"/>
    <geom name="rod_z" fromto="0.35 0.35 0 0.35 0.35 0.9" size="0.04"/>
    <geom name="rod_tilt" fromto="-0.5 0.2 0.1 0.2 -0.5 0.8" size="0.02"/>
    <geom name="dot" type="capsule" size="0.03 1e-14" pos="0.1 0.5 0.6"/>
    <body name="base" pos="0 0 0.05">
      <geom type="sphere" size="0.07"/>
      <body name="link1">
        <joint name="j1" axis="0 0 1" range="-6.28319 6.28319"/>
        <geom fromto="0 0 0 0 0 0.3"/>
        <body name="link2" pos="0 0 0.3">
          <joint name="j2" axis="0 1 0"/>
          <geom fromto="0 0 0 0.4 0 0"/>
          <body name="link3" pos="0.4 0 0">
            <joint name="j3" axis="0 1 0"/>
            <geom fromto="0 0 0 0.35 0 0" size="0.035"/>
            <body name="link4" pos="0.35 0 0">
              <joint name="j4" axis="1 0 0" range="-6.28319 6.28319"/>
              <geom type="sphere" size="0.045"/>
              <body name="link5" pos="0.08 0 0">
                <joint name="j5" axis="0 1 0"/>
                <geom fromto="0 0 0 0.06 0 0" size="0.03"/>
                <body name="link6" pos="0.06 0 0">
                  <joint name="j6" axis="1 0 0" range="-6.28319 6.28319"/>
                  <geom type="capsule" size="0.025 1e-14" pos="0.05 0 0"/>
                  <site name="tcp" pos="0.1 0 0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <contact><exclude body1="base" body2="link1"/></contact>
</mujoco>
)";

PlacedShape Placed(const Scene& scene, const mjData* d, int geom) {
  PlacedShape s;
  s.shape = &scene.geom_shape(geom);
  s.pos = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * geom);
  s.rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * geom);
  return s;
}

class SegmentPairsTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::shared_ptr<const Scene> Load() {
    if (GetParam() == "pairs_arm") return Scene::Load(dir_.Write("pairs_arm.xml", kArm));
    return Scene::Load(SourcePath(GetParam()));
  }
  TempDir dir_;
};

TEST_P(SegmentPairsTest, BoundsAreSoundAndExactWhereMeasured) {
  const auto scene = Load();
  CollisionChecker checker(scene);
  SegmentPairs pairs(*scene, checker.data());
  ASSERT_FALSE(pairs.empty());
  std::mt19937_64 rng(7);
  int measured = 0, near = 0, screened = 0, screened_near = 0;
  const bool meshes = GetParam().find("mesh_cell") != std::string::npos;
  // Fewer samples in sanitizer builds (the reference distance on meshes is slow there).
  const int samples = meshes ? testing::CaseCount("URPLAN_PAIR_CASES", 400, 150)
                             : testing::CaseCount("URPLAN_PAIR_CASES", 1500, 600);
  for (int n = 0; n < samples; ++n) {
    checker.Place(SampleUniform(*scene, rng));
    const mjData* d = checker.data();
    const double cull = n % 3 == 0 ? 1e-3 : (n % 3 == 1 ? 0.2 : 1e9);
    pairs.Compute(d, cull);
    for (std::size_t k = 0; k < pairs.slots(); ++k) {
      const int i = pairs.slot_pair(k);
      if (i < 0) continue;
      const GeomPair& pair = scene->collision_pairs()[i];
      const PlacedShape a = Placed(*scene, d, pair.geom1), b = Placed(*scene, d, pair.geom2);
      const double truth =
          testing::ReferenceDistance(testing::ReferenceShape(a), testing::ReferenceShape(b));
      const double scalar = SegmentPairBound(
          a.shape[0], d->geom_xpos + 3 * pair.geom1, d->geom_xmat + 9 * pair.geom1, b.shape[0],
          d->geom_xpos + 3 * pair.geom2, d->geom_xmat + 9 * pair.geom2);
      const double bound = pairs.slot_bound(k);
      ASSERT_LE(bound, truth + 1e-12) << scene->GeomName(pair.geom1) << " vs "
                                      << scene->GeomName(pair.geom2) << " at n = " << n;
      if (!pairs.slot_exact(k)) {
        ++screened;
        screened_near += truth < 0.05;
      } else if (bound < cull) {
        // Measured segment to segment: SegmentPairBound's value.
        ASSERT_NEAR(bound, scalar, 1e-12)
            << scene->GeomName(pair.geom1) << " vs " << scene->GeomName(pair.geom2);
        ++measured;
      }
      near += truth < 0.02;
    }
  }
  if (meshes) {
    // Meshes, boxes, cylinders and an ellipsoid: screened by covers and box faces.
    EXPECT_GT(screened, samples * 12);
    EXPECT_GT(screened_near, samples / 4);
  } else {
    EXPECT_GT(measured, 100);
    EXPECT_GT(near, 50);  // the case that matters is exercised
  }
}

TEST_P(SegmentPairsTest, CheckerAnswersAsPairByPair) {
  const auto scene = Load();
  for (const double padding : {0.0, 1e-3, 0.01}) {
    CheckerOptions options;
    options.padding = padding;
    CollisionChecker checker(scene, options);
    std::mt19937_64 rng(11);
    std::vector<double> batch;
    int valid = 0, invalid = 0, stood = 0;
    const bool meshes = GetParam().find("mesh_cell") != std::string::npos;
    const int samples = testing::CaseCount("URPLAN_PAIR_CASES", 1500, meshes ? 400 : 1500);
    for (int n = 0; n < samples; ++n) {
      const JointVector q = SampleUniform(*scene, rng);
      // Within (pair by pair) lists every pair closer than the padding; at padding 0 MuJoCo's
      // contacts.
      const bool reference = scene->WithinLimits(q) && checker.Contacts(q).empty();
      ASSERT_EQ(checker.IsValid(q), reference) << "padding " << padding << ", n = " << n;
      reference ? ++valid : ++invalid;
      checker.PairDistances(q, 0.2, &batch);
      checker.Place(q);
      const double stands = CollisionChecker::kCoverStands * 0.2;
      for (std::size_t i = 0; i < batch.size(); ++i) {
        const double single = checker.PairDistance(i, 0.2);
        // Both are lower bounds; below the cap they are the same measure, except a pair whose
        // covers stand far enough apart: their bound, no more than the true distance.
        if (batch[i] >= stands && batch[i] < 0.2) {
          const GeomPair& pair = scene->collision_pairs()[i];
          const mjData* d = checker.data();
          const double truth =
              testing::ReferenceDistance(testing::ReferenceShape(Placed(*scene, d, pair.geom1)),
                                         testing::ReferenceShape(Placed(*scene, d, pair.geom2)));
          ASSERT_LE(batch[i], truth + 1e-12) << i << " at n = " << n;
          ++stood;
        } else if (single < 0.2 || batch[i] < 0.2) {
          ASSERT_NEAR(batch[i], single, 1e-12) << i << " at n = " << n;
        } else {
          ASSERT_GE(batch[i], 0.2 - 1e-12);
        }
      }
    }
    EXPECT_GT(valid, 50) << padding;
    EXPECT_GT(invalid, 50) << padding;
    if (meshes) {
      EXPECT_GT(stood, samples / 15) << padding;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, SegmentPairsTest,
                         ::testing::Values("pairs_arm", "mjcf/scenes/seed_workspace.xml",
                                           "mjcf/scenes/cluttered.xml",
                                           "tests/data/mesh_arm/mesh_cell.xml"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace urplan
