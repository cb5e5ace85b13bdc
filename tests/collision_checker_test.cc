// The validity checker: known collisions name the right geoms, the seed problem is valid, limits
// are enforced, distances are exact, and the answers agree with MuJoCo's own mj_collision.
#include "src/collision/collision_checker.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "src/model/mujoco_ptr.h"
#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::SourcePath;

JointVector Deg(double a, double b, double c, double d, double e, double f) {
  return (JointVector() << a, b, c, d, e, f).finished() * (kPi / 180.0);
}

std::set<std::pair<std::string, std::string>> PairNames(const Scene& scene,
                                                        const std::vector<Contact>& contacts) {
  std::set<std::pair<std::string, std::string>> out;
  for (const Contact& c : contacts) {
    std::string a = scene.GeomName(c.geom1), b = scene.GeomName(c.geom2);
    if (b < a) std::swap(a, b);
    out.insert({a, b});
  }
  return out;
}

JointVector RandomConfiguration(const Scene& scene, std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < kArmJoints; ++i) {
    q[i] = std::uniform_real_distribution<double>(scene.lower()[i], scene.upper()[i])(rng);
  }
  return q;
}

class SeedWorkspace : public ::testing::Test {
 protected:
  std::shared_ptr<const Scene> scene_ = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  CollisionChecker checker_{scene_};

  void ExpectCollision(const JointVector& q, const std::string& a, const std::string& b) {
    EXPECT_FALSE(checker_.IsValid(q));
    const auto pairs = PairNames(*scene_, checker_.Contacts(q));
    EXPECT_TRUE(pairs.count({std::min(a, b), std::max(a, b)})) << a << " vs " << b;
    EXPECT_LT(checker_.Clearance(q), 0.0);
  }
};

TEST_F(SeedWorkspace, SeedStartAndGoalAreValid) {
  const Problem problem = LoadProblem(SourcePath("mjcf/problems/seed.json"));
  for (const JointVector& q : {problem.start, problem.goal}) {
    EXPECT_TRUE(scene_->WithinLimits(q));
    EXPECT_TRUE(checker_.IsValid(q));
    EXPECT_TRUE(checker_.Contacts(q).empty());
    EXPECT_GT(checker_.Clearance(q), 0.01);
  }
}

TEST_F(SeedWorkspace, StraightLineFromStartToGoalHitsTheMiddleObstacle) {
  const Problem problem = LoadProblem(SourcePath("mjcf/problems/seed.json"));
  std::set<std::string> hit;
  for (int s = 0; s <= 200; ++s) {
    const JointVector q = problem.start + (problem.goal - problem.start) * (s / 200.0);
    for (const Contact& c : checker_.Contacts(q)) hit.insert(scene_->GeomName(c.geom1));
  }
  EXPECT_TRUE(hit.count("obs_post"));
}

TEST_F(SeedWorkspace, ArmFoldedIntoTheTable) {
  ExpectCollision(Deg(0, 45, -90, 0, 0, 0), "obs_table", "upper_arm_col");
}

TEST_F(SeedWorkspace, ThroughTheMiddleObstacle) {
  ExpectCollision(Deg(-212.5, -80, 75, -85, -90, 0), "obs_post", "forearm_col");
}

TEST_F(SeedWorkspace, OutsideTheLimitsIsInvalid) {
  JointVector q = LoadProblem(SourcePath("mjcf/problems/seed.json")).start;
  ASSERT_TRUE(checker_.IsValid(q));
  q[2] = DegToRad(181);
  EXPECT_FALSE(checker_.IsValid(q));
  q[2] = std::nan("");
  EXPECT_FALSE(checker_.IsValid(q));
  q[2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(checker_.IsValid(q));
}

TEST_F(SeedWorkspace, CountsChecks) {
  const auto before = checker_.checks();
  checker_.IsValid(JointVector::Zero());
  checker_.Clearance(JointVector::Zero());
  EXPECT_EQ(checker_.checks(), before + 2);
}

TEST_F(SeedWorkspace, PaddingMakesNearMissesInvalid) {
  const JointVector q = LoadProblem(SourcePath("mjcf/problems/seed.json")).start;
  const double clearance = checker_.Clearance(q);
  CheckerOptions tight;
  tight.padding = clearance + 1e-6;
  CollisionChecker padded(scene_, tight);
  EXPECT_FALSE(padded.IsValid(q));
  tight.padding = clearance - 1e-6;
  CollisionChecker looser(scene_, tight);
  EXPECT_TRUE(looser.IsValid(q));
}

class Ur5Alone : public ::testing::Test {
 protected:
  std::shared_ptr<const Scene> scene_ = Scene::Load(SourcePath("mjcf/ur5.xml"));
  CollisionChecker checker_{scene_};
};

TEST_F(Ur5Alone, ForearmIntoTheBase) {
  const JointVector q = Deg(0, 75, -165, 0, -90, 0);
  EXPECT_FALSE(checker_.IsValid(q));
  EXPECT_THAT(
      PairNames(*scene_, checker_.Contacts(q)),
      ::testing::ElementsAre(std::make_pair(std::string("base_col"), std::string("forearm_col"))));
}

TEST_F(Ur5Alone, ToolIntoTheUpperArm) {
  const JointVector q = Deg(0, -180, -150, 45, -90, 0);
  EXPECT_FALSE(checker_.IsValid(q));
  EXPECT_THAT(PairNames(*scene_, checker_.Contacts(q)),
              ::testing::ElementsAre(
                  std::make_pair(std::string("tool_col"), std::string("upper_arm_col"))));
}

TEST_F(Ur5Alone, AdjacentLinksNeverReportContact) {
  const mjModel* m = scene_->model();
  auto adjacent = [m](int g1, int g2) {
    const int w1 = m->body_weldid[m->geom_bodyid[g1]], w2 = m->body_weldid[m->geom_bodyid[g2]];
    return w1 == w2 || m->body_weldid[m->body_parentid[w1]] == w2 ||
           m->body_weldid[m->body_parentid[w2]] == w1;
  };
  std::mt19937_64 rng(3);
  int colliding = 0;
  for (int n = 0; n < 5000; ++n) {
    const auto contacts = checker_.Contacts(RandomConfiguration(*scene_, rng));
    colliding += !contacts.empty();
    for (const Contact& c : contacts) {
      EXPECT_FALSE(adjacent(c.geom1, c.geom2))
          << scene_->GeomName(c.geom1) << " vs " << scene_->GeomName(c.geom2);
    }
  }
  EXPECT_GT(colliding, 0);  // non-adjacent links do meet
}

TEST_F(Ur5Alone, ZeroConfigurationIsFree) { EXPECT_TRUE(checker_.IsValid(JointVector::Zero())); }

// Distance between segments [p0,p1] and [q0,q1], by a fine search of one parameter and an exact
// projection for the other: independent of MuJoCo's closed form.
double SegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  auto point_to_segment = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = q1 - q0;
    const double t = std::clamp((x - q0).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (x - (q0 + t * d)).norm();
  };
  // Golden-section search on the convex function s -> dist(p(s), segment q).
  double lo = 0, hi = 1;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (point_to_segment(p0 + a * (p1 - p0)) < point_to_segment(p0 + b * (p1 - p0))) {
      hi = b;
    } else {
      lo = a;
    }
  }
  return point_to_segment(p0 + 0.5 * (lo + hi) * (p1 - p0));
}

TEST(Clearance, MatchesAnalyticCapsuleDistance) {
  // A one-hinge-per-axis arm whose last link is a capsule, and one capsule obstacle.
  testing::TempDir dir;
  const std::string path = dir.Write("two.xml", R"(<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <geom name="obstacle" type="capsule" fromto="0.35 -0.4 0.1 0.25 0.5 0.3" size="0.05"/>
    <body name="a"><inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/><joint name="j1" axis="0 0 1"/>
     <body name="b"><inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/><joint name="j2" axis="0 1 0"/>
      <body name="c"><inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/><joint name="j3" axis="1 0 0"/>
       <body name="d"><inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/><joint name="j4" axis="0 0 1"/>
        <body name="e"><inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/><joint name="j5" axis="0 1 0"/>
         <body name="f"><joint name="j6" axis="1 0 0"/>
          <geom name="link" type="capsule" fromto="0.1 0 0 0.45 0 0" size="0.04"/>
         </body></body></body></body></body></body>
  </worldbody>
</mujoco>)");
  const auto scene = Scene::Load(path);
  CollisionChecker checker(scene);
  const mjModel* m = scene->model();
  const int link = mj_name2id(m, mjOBJ_GEOM, "link");
  std::mt19937_64 rng(11);
  int near = 0;
  for (int n = 0; n < 300; ++n) {
    JointVector q;
    for (int i = 0; i < kArmJoints; ++i)
      q[i] = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
    Contact nearest;
    const double clearance = checker.Clearance(q, 10.0, &nearest);
    const mjData* d = checker.data();
    const Eigen::Map<const Eigen::Matrix3d> rot(d->geom_xmat + 9 * link);  // row-major: transpose
    const Eigen::Vector3d centre(d->geom_xpos + 3 * link);
    const Eigen::Vector3d axis = rot.transpose().col(2);
    const double half = m->geom_size[3 * link + 1];
    const double expected =
        SegmentDistance(centre - half * axis, centre + half * axis,
                        Eigen::Vector3d(0.35, -0.4, 0.1), Eigen::Vector3d(0.25, 0.5, 0.3)) -
        0.04 - 0.05;
    // A bound: never above, and exact but for its 1e-9 m rounding slack
    // (src/core/geom_distance.cc).
    EXPECT_LE(clearance, expected + 1e-12) << "configuration " << n;
    EXPECT_NEAR(clearance, expected, 2e-9) << "configuration " << n;
    near += clearance < 0.05;
  }
  EXPECT_GT(near, 10);  // the cases include touching and penetrating ones
}

TEST(Clearance, CapsIsALowerBound) {
  const auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  CollisionChecker checker(scene);
  const JointVector q = LoadProblem(SourcePath("mjcf/problems/seed.json")).start;
  const double exact = checker.Clearance(q, 10.0);
  EXPECT_DOUBLE_EQ(checker.Clearance(q, exact / 2), exact / 2);
  Contact nearest;
  EXPECT_DOUBLE_EQ(checker.Clearance(q, 10.0, &nearest), exact);
  EXPECT_EQ(nearest.dist, exact);
  EXPECT_GE(nearest.geom1, 0);
}

// Where MuJoCo's own filters and ours coincide (no world-welded robot geoms), IsValid must give
// the same answer as mj_kinematics + mj_collision.
void ExpectAgreementWithMujoco(const std::string& path, double expected_invalid_fraction) {
  const auto scene = Scene::Load(path);
  CollisionChecker checker(scene);
  const mjModel* m = scene->model();
  const DataPtr data = MakeData(m);
  mjData* d = data.get();
  std::mt19937_64 rng(5);
  int invalid = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const JointVector q = RandomConfiguration(*scene, rng);
    scene->SetArmQpos(q, d->qpos);
    mj_kinematics(m, d);
    mj_collision(m, d);
    ASSERT_LT(d->ncon, m->nconmax);
    bool penetrating = false;
    for (int c = 0; c < d->ncon; ++c) penetrating = penetrating || d->contact[c].dist < 0;
    const bool valid = checker.IsValid(q);
    EXPECT_EQ(valid, !penetrating) << "configuration " << i;
    invalid += !valid;
  }
  EXPECT_NEAR(invalid / static_cast<double>(n), expected_invalid_fraction, 0.03);
}

TEST(MujocoAgreement, MenagerieUr5eSelfContact) {
  const std::string path = testing::SharedModel("menagerie_ur5e/ur5e.xml");
  URPLAN_REQUIRE_SHARED(path);
  ExpectAgreementWithMujoco(path, 0.17);  // the model's README: about 17 % in self-contact
}

TEST(MujocoAgreement, MenagerieUr5eAmongCapsules) {
  const std::string path = testing::SharedModel("menagerie_ur5e/scene_capsules.xml");
  URPLAN_REQUIRE_SHARED(path);
  ExpectAgreementWithMujoco(path, 0.41);
}

TEST(MujocoAgreement, SeedWorkspace) {
  ExpectAgreementWithMujoco(SourcePath("mjcf/scenes/seed_workspace.xml"), 0.68);
}

TEST(ContactBuffer, AModelWithNoContactBufferStillCollides) {
  // nconmax="0" makes mj_collision find nothing; the checker sizes its own buffer.
  testing::TempDir dir;
  std::string common = testing::ReadSource("mjcf/ur5/ur5_common.xml");
  const auto at = common.find("<compiler");
  ASSERT_NE(at, std::string::npos);
  common.insert(at, "<size nconmax=\"0\"/>\n");
  dir.Write("ur5_common.xml", common);
  dir.Write("ur5_arm.xml", testing::ReadSource("mjcf/ur5/ur5_arm.xml"));
  const std::string path = dir.Write("scene.xml", R"(<mujoco>
  <include file="ur5_common.xml"/>
  <worldbody>
    <geom name="wall" type="capsule" fromto="-0.5 -1 0.1 -0.5 1 0.1" size="0.1"/>
    <body name="ur5_mount"><include file="ur5_arm.xml"/></body>
  </worldbody>
</mujoco>)");
  const auto scene = Scene::Load(path);
  ASSERT_EQ(scene->model()->nconmax, 0);
  CollisionChecker checker(scene);
  const JointVector q = Deg(0, 0, 0, 0, 0, 0);  // the arm lies along -x, through the wall
  EXPECT_FALSE(checker.IsValid(q));
  EXPECT_THAT(PairNames(*scene, checker.Contacts(q)),
              ::testing::Contains(std::make_pair(std::string("forearm_col"), std::string("wall"))));
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

// The scene is shared read-only; each thread owns its checker (the benchmark's and the planner
// tests' arrangement). Two threads give the answers one gives (run under ThreadSanitizer by
// tools/sanitize.sh tsan).
TEST(CheckerThreads, TwoCheckersOnOneSceneAgreeWithOne) {
  const auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  std::mt19937_64 rng(5);
  std::vector<JointVector> qs(4000);
  for (JointVector& q : qs) q = RandomConfiguration(*scene, rng);
  auto answers = [&](std::size_t begin, std::size_t step, std::vector<double>* out) {
    CollisionChecker checker(scene);
    for (std::size_t i = begin; i < qs.size(); i += step) {
      (*out)[i] = checker.IsValid(qs[i]) ? checker.Clearance(qs[i], 0.05) : -1.0;
    }
  };
  std::vector<double> one(qs.size()), two(qs.size());
  answers(0, 1, &one);
  std::thread other(answers, 1, 2, &two);
  answers(0, 2, &two);
  other.join();
  EXPECT_EQ(one, two);
  EXPECT_GT(std::count(one.begin(), one.end(), -1.0), 100);  // both kinds are in the sample
  EXPECT_LT(std::count(one.begin(), one.end(), -1.0), 3900);
}

}  // namespace
}  // namespace urplan
