// The certificate follows MuJoCo's own rules on models that depart from urplan's: a geom on a
// base welded to the world, <flag filterparent="disable"/>, two hinges on one body, NaN. Each
// model here is judged by MuJoCo itself (mj_kinematics + mj_collision at margin 0), and the pair
// list of every model the tests load is compared with the pairs mj_collision returns.
#include "src/model/collision_rules.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>

#include "src/certify/blend.h"
#include "src/certify/certifier.h"
#include "src/certify/edge_certifier.h"
#include "src/collision/collision_checker.h"
#include "src/kinematics/kinematics.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/problem.h"
#include "tests/mujoco_judge.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

// The geom pairs (one on the arm) MuJoCo's mj_collision reports in contact at margin 0 at q.
std::set<std::pair<int, int>> MujocoContacts(const Scene& scene, const JointVector& q) {
  return testing::MujocoJudge(scene).Contacts(q);
}

int Geom(const Scene& scene, const char* name) {
  return mj_name2id(scene.model(), mjOBJ_GEOM, name);
}

// A small arm on a base welded to the world; `base_extra` goes into the base body, `wrist`
// replaces the two wrist bodies, `options` into <mujoco>.
std::string Arm(const std::string& base_extra, const std::string& options = "",
                const std::string& world_extra = "") {
  return R"(<mujoco model="rules">
  <compiler angle="radian"/>)" +
         options + R"(
  <worldbody>)" +
         world_extra + R"(
    <body name="base">
      <geom name="base_col" type="cylinder" size="0.07 0.02" pos="0 0 0.02"/>)" +
         base_extra + R"(
      <body name="shoulder" pos="0 0 0.05">
        <joint name="j1" axis="0 0 1" limited="true" range="-3.2 3.2"/>
        <geom name="shoulder_col" type="capsule" fromto="0 -0.08 0.05 0 0.08 0.05" size="0.05"/>
        <body name="upper" pos="0 0 0.15">
          <joint name="j2" axis="0 1 0" limited="true" range="-3 3"/>
          <geom name="upper_col" type="capsule" fromto="0 0 0.06 0 0 0.24" size="0.02"/>
          <geom name="stop" type="sphere" size="0.02" pos="0.0784 0 0.4279"/>
          <body name="fore" pos="0 0 0.3">
            <joint name="j3" axis="0 1 0" limited="true" range="-2 2"/>
            <geom name="fore_col" type="capsule" fromto="0 0 0.06 0 0 0.3" size="0.02"/>
            <body name="w1" pos="0 0 0.36">
              <joint name="j4" axis="0 1 0" limited="true" range="-3 3"/>
              <geom name="w1_col" type="sphere" size="0.02" pos="0 0 0.04"/>
              <body name="w2" pos="0 0 0.1">
                <joint name="j5" axis="0 0 1" limited="true" range="-3 3"/>
                <geom name="w2_col" type="sphere" size="0.02" pos="0 0 0.04"/>
                <body name="w3" pos="0 0 0.1">
                  <joint name="j6" axis="0 1 0" limited="true" range="-3 3"/>
                  <geom name="w3_col" type="sphere" size="0.02" pos="0 0 0.04"/>
                  <site name="tcp" pos="0 0 0.08"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>)";
}

// Example 1: a cable bracket on the base, beside the shoulder, with no <exclude>. MuJoCo collides
// the base (welded to the world) with the shoulder; so must urplan.
TEST(CollisionRules, AGeomOnAWorldWeldedBaseMeetsTheFirstLink) {
  testing::TempDir dir;
  const std::string path =
      dir.Write("bracket.xml",
                Arm(R"(<geom name="bracket" type="box" size="0.02 0.02 0.05" pos="0.12 0 0.1"/>)"));
  const auto scene = Scene::Load(path);
  const int bracket = Geom(*scene, "bracket"), shoulder = Geom(*scene, "shoulder_col");
  bool paired = false;
  for (const GeomPair& p : scene->collision_pairs()) {
    paired = paired || (std::min(p.geom1, p.geom2) == std::min(bracket, shoulder) &&
                        std::max(p.geom1, p.geom2) == std::max(bracket, shoulder));
  }
  EXPECT_TRUE(paired) << "the base's bracket is not checked against the shoulder";
  JointVector clear = JointVector::Zero(), pan = clear;
  pan[0] = kPi / 2;  // the shoulder capsule swings into the bracket
  EXPECT_TRUE(
      MujocoContacts(*scene, pan).count({std::min(bracket, shoulder), std::max(bracket, shoulder)}))
      << "the model does not show the case: MuJoCo sees no contact";
  CollisionChecker checker(scene);
  EXPECT_TRUE(checker.IsValid(clear));
  EXPECT_FALSE(checker.IsValid(pan));
  JointVector far = clear;
  far[0] = 3.0;
  Certifier certifier(checker);
  EXPECT_FALSE(certifier.Certify(clear, far).certified);
  EdgeCertifier edges(checker, 0.0);
  EXPECT_FALSE(edges.Certify(clear, far).certified);
  // The command line: check names the pair and says no (exit 1).
  const auto r = RunCli({"check", "--scene", path, "--q", "1.5707963,0,0,0,0,0"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.out, HasSubstr("bracket"));
}

// Example 2: <flag filterparent="disable"/> makes MuJoCo collide parent and child: the forearm
// against a hard stop on the upper arm.
TEST(CollisionRules, FilterParentDisabledCollidesParentAndChild) {
  testing::TempDir dir;
  const auto filtered = Scene::Load(dir.Write("on.xml", Arm("")));
  const auto unfiltered = Scene::Load(
      dir.Write("off.xml", Arm("", R"(<option><flag filterparent="disable"/></option>)")));
  JointVector bent = JointVector::Zero();
  bent[2] = 0.55;  // the forearm turns towards the stop
  const int stop = Geom(*unfiltered, "stop"), fore = Geom(*unfiltered, "fore_col");
  const std::pair<int, int> pair{std::min(stop, fore), std::max(stop, fore)};
  // MuJoCo itself: contact only without the filter.
  EXPECT_TRUE(MujocoContacts(*unfiltered, bent).count(pair));
  EXPECT_FALSE(MujocoContacts(*filtered, bent).count(pair));
  CollisionChecker on(filtered), off(unfiltered);
  EXPECT_TRUE(on.IsValid(bent));
  EXPECT_FALSE(off.IsValid(bent));
  const JointVector straight = JointVector::Zero();
  JointVector past = straight;
  past[2] = 1.2;
  Certifier certify_on(on), certify_off(off);
  EXPECT_TRUE(certify_on.Certify(straight, past).certified);
  EXPECT_FALSE(certify_off.Certify(straight, past).certified);
  EdgeCertifier edges_off(off, 0.0);
  EXPECT_FALSE(edges_off.Certify(straight, past).certified);
}

// Example 3: two arm hinges on one body. The edge certifier's speed bound takes each joint's axis
// as MuJoCo places it; from the body's final frame (turned by the later joint) the bound for a
// ball on a stalk was ten times too small and a wrist turn through an obstacle was certified.
std::string TwoHingeArm(const std::string& obstacle) {
  return R"(<mujoco model="two hinges">
  <compiler angle="radian"/>
  <worldbody>)" +
         obstacle + R"(
    <body name="base">
      <body name="l1">
        <joint name="j1" axis="0 0 1" limited="true" range="-3 3"/>
        <geom name="l1_col" type="capsule" fromto="0 0 0.05 0 0 0.3" size="0.03"/>
        <body name="l2" pos="0 0 0.35">
          <joint name="j2" axis="0 1 0" limited="true" range="-3 3"/>
          <geom name="l2_col" type="capsule" fromto="0.05 0 0 0.3 0 0" size="0.03"/>
          <body name="l3" pos="0.35 0 0">
            <joint name="j3" axis="0 1 0" limited="true" range="-3 3"/>
            <geom name="l3_col" type="capsule" fromto="0.05 0 0 0.25 0 0" size="0.02"/>
            <body name="l4" pos="0.3 0 0">
              <joint name="j4" axis="1 0 0" limited="true" range="-3 3"/>
              <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
              <body name="wrist" pos="0.05 0 0">
                <joint name="j5" axis="0 1 0" limited="true" range="-3 3"/>
                <joint name="j6" axis="1 0 0" limited="true" range="-3 3"/>
                <geom name="ball" type="sphere" size="0.02" pos="0 0.2 0"/>
                <site name="tcp" pos="0 0.2 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>)";
}

TEST(CollisionRules, TwoHingesOnOneBodyBoundTheTrueSpeed) {
  testing::TempDir dir;
  JointVector a = JointVector::Zero();
  a[5] = kPi / 2;  // j6 turns the stalk (body y) onto j5's plane of motion
  JointVector b = a;
  b[4] = kPi / 3;  // a 60° turn of j5
  // Where the ball is halfway: an obstacle goes there.
  Eigen::Vector3d middle;
  {
    const auto bare = Scene::Load(dir.Write("bare.xml", TwoHingeArm("")));
    CollisionChecker checker(bare);
    checker.Place((a + b) / 2);
    middle = Eigen::Vector3d(checker.data()->geom_xpos + 3 * Geom(*bare, "ball"));
  }
  char obstacle[200];
  std::snprintf(obstacle, sizeof obstacle,
                R"(<geom name="post" type="sphere" size="0.01" pos="%.9f %.9f %.9f"/>)", middle[0],
                middle[1], middle[2]);
  const auto scene = Scene::Load(dir.Write("post.xml", TwoHingeArm(obstacle)));
  CollisionChecker checker(scene);
  ASSERT_TRUE(checker.IsValid(a));
  ASSERT_TRUE(checker.IsValid(b));
  ASSERT_FALSE(checker.IsValid((a + b) / 2));
  EXPECT_FALSE(MujocoContacts(*scene, (a + b) / 2).empty());
  EdgeCertifier edges(checker, 0.0);
  EXPECT_FALSE(edges.Certify(a, b).certified);
  Certifier certifier(checker);
  EXPECT_FALSE(certifier.Certify(a, b).certified);
  // The checker's kinematics places each joint's axis where mj_kinematics does.
  ModelPtr m = CopyModel(scene->query_model());
  DataPtr d = MakeData(m.get());
  scene->SetArmQpos((a + b) / 3, d->qpos);
  mj_kinematics(m.get(), d.get());
  checker.Place((a + b) / 3);
  for (int i = 0; i < kArmJoints; ++i) {
    const int j = scene->joint_ids()[i];
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(checker.data()->xanchor[3 * j + k], d->xanchor[3 * j + k], 1e-12) << i;
      EXPECT_NEAR(checker.data()->xaxis[3 * j + k], d->xaxis[3 * j + k], 1e-12) << i;
    }
  }
}

// A model whose robot bodies touch in every configuration is refused, naming the pair and both
// fixes; the user's exclusion (or the model's) lets it load.
TEST(CollisionRules, BodiesInContactEverywhereAreRefusedUntilExcluded) {
  testing::TempDir dir;
  // The base's cylinder reaches up into the shoulder's capsule at every pan angle.
  const std::string path =
      dir.Write("overlap.xml",
                Arm(R"(<geom name="housing" type="cylinder" size="0.03 0.06" pos="0 0 0.06"/>)"));
  try {
    Scene::Load(path);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bodies 'base' and 'shoulder' are in contact in every one"));
    EXPECT_THAT(e.what(), HasSubstr("<contact><exclude body1=\"base\" body2=\"shoulder\"/>"));
    EXPECT_THAT(e.what(), HasSubstr("--exclude base:shoulder"));
  }
  const auto r = RunCli({"check", "--scene", path, "--q", "0,0,0,0,0,0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--exclude base:shoulder"));
  SceneOptions options;
  options.exclude = {{"shoulder", "base"}};
  const auto scene = Scene::Load(path, options);
  EXPECT_EQ(scene->user_excluded(), std::vector<std::string>{"shoulder:base"});
  const auto ok =
      RunCli({"check", "--scene", path, "--q", "0,0,0,0,0,0", "--exclude", "base:shoulder"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  // Bad exclusions: unknown body, a body with itself, not two names.
  for (const auto& [text, message] :
       std::vector<std::pair<std::string, std::string>>{{"base:nope", "no body named 'nope'"},
                                                        {"base:base", "a body with itself"},
                                                        {"base", "is not BODY:BODY"}}) {
    const auto bad = RunCli({"check", "--scene", path, "--q", "0,0,0,0,0,0", "--exclude", text});
    EXPECT_EQ(bad.exit_code, 2) << text;
    EXPECT_THAT(bad.err, HasSubstr(message)) << text;
    EXPECT_TRUE(bad.out.empty());
  }
}

// Models urplan cannot judge as MuJoCo does are refused at load, naming what to change.
TEST(CollisionRules, DisabledContactsAndBallJointsInTheArmAreRefused) {
  testing::TempDir dir;
  for (const char* flag : {R"(contact="disable")", R"(constraint="disable")"}) {
    const std::string path =
        dir.Write("off.xml", Arm("", std::string("<option><flag ") + flag + "/></option>"));
    const auto r = RunCli({"check", "--scene", path, "--q", "0,0,0,0,0,0"});
    EXPECT_EQ(r.exit_code, 2) << flag;
    EXPECT_THAT(r.err, HasSubstr("turns MuJoCo's collision detection off")) << flag;
  }
  std::string text = Arm("");
  const std::string site = R"(<site name="tcp" pos="0 0 0.08"/>)";
  text.replace(text.find(site), site.size(),
               site + R"(<body name="gripper" pos="0 0 0.1"><joint name="wobble" type="ball"/>
                   <geom type="sphere" size="0.01"/></body>)");
  const auto r = RunCli({"check", "--scene", dir.Write("ball.xml", text), "--q", "0,0,0,0,0,0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("joint 'wobble' on body 'gripper' is a ball joint inside the arm"));
}

// NaN never certifies: a configuration with NaN gives NaN distances, and no certifier takes them
// for clearance.
TEST(CollisionRules, NaNNeverCertifies) {
  const auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  const Problem problem = LoadProblem(SourcePath("mjcf/problems/seed.json"));
  CollisionChecker checker(scene);
  JointVector nan = problem.start;
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> distances;
  checker.PairDistances(nan, 0.2, &distances);
  bool any_nan = false;
  for (const double d : distances) any_nan = any_nan || std::isnan(d);
  ASSERT_TRUE(any_nan) << "the case is not shown: no NaN distance";
  Certifier certifier(checker);
  EXPECT_FALSE(certifier.Certify(problem.start, nan).certified);
  EXPECT_FALSE(certifier.Certify(nan, nan).certified);
  EXPECT_FALSE(CertifyBox(checker, nan, 0.001, 0.0).certified);
  EdgeCertifier edges(checker, 0.0);
  EXPECT_FALSE(edges.Certify(problem.start, nan).certified);
  Kinematics kinematics(scene);
  BlendCertifier blends(checker, kinematics, 0.0);
  EXPECT_FALSE(blends.Certify(problem.start, nan, problem.goal, 0.01).certified);
  EXPECT_FALSE(checker.IsValid(nan));
}

// Differential: every pair MuJoCo's mj_collision returns (with every geom's margin raised, so
// that its broad and narrow phase report each pair they test) is in urplan's list or excluded by
// the user, on every model the tests load.
struct Model {
  std::string path;
  SceneOptions options;
};

std::vector<Model> Models() {
  std::vector<Model> out = {
      {SourcePath("mjcf/ur5.xml"), {}},
      {SourcePath("mjcf/scenes/seed_workspace.xml"), {}},
      {SourcePath("mjcf/scenes/cluttered.xml"), {}},
      {SourcePath("mjcf/scenes/shelf.xml"), {}},
      {SourcePath("mjcf/scenes/window.xml"), {}},
      {SourcePath("tests/data/mesh_arm/mesh_cell.xml"), {}},
      {SourcePath("tests/data/offset_arm/offset_arm.xml"), {}},
      {SourcePath("tests/data/urdf_arm/arm6.urdf"), testing::UrdfArmOptions()},
  };
  const std::string ur5e = testing::SharedModel("menagerie_ur5e/scene_capsules.xml");
  if (!ur5e.empty()) out.push_back({ur5e, {}});
  return out;
}

TEST(CollisionRules, MujocoNeverCollidesAPairUrplanLeavesOut) {
  std::mt19937_64 rng(3);
  int compared = 0;
  for (const Model& model : Models()) {
    const auto scene = Scene::Load(model.path, model.options);
    const mjModel* base = scene->model();
    ModelPtr m = CopyModel(base);
    m->nconmax = 50000;
    for (int g = 0; g < m->ngeom; ++g) m->geom_margin[g] = 5.0;
    for (int p = 0; p < m->npair; ++p) m->pair_margin[p] = 5.0;
    DataPtr d = MakeData(m.get());
    std::set<std::pair<int, int>> ours, excluded_bodies, seen;
    for (const GeomPair& p : scene->collision_pairs()) {
      ours.insert({std::min(p.geom1, p.geom2), std::max(p.geom1, p.geom2)});
    }
    for (const auto& [a, b] : model.options.exclude) {
      const int b1 = mj_name2id(base, mjOBJ_BODY, a.c_str());
      const int b2 = mj_name2id(base, mjOBJ_BODY, b.c_str());
      excluded_bodies.insert({std::min(b1, b2), std::max(b1, b2)});
    }
    const CollisionRules rules(base);
    for (int sample = 0; sample < 20; ++sample) {
      JointVector q;
      for (int i = 0; i < kArmJoints; ++i) {
        q[i] = std::uniform_real_distribution<double>(scene->lower()[i], scene->upper()[i])(rng);
      }
      mju_copy(d->qpos, m->qpos0, m->nq);
      scene->SetArmQpos(q, d->qpos);
      mj_kinematics(m.get(), d.get());
      mj_collision(m.get(), d.get());
      ASSERT_LT(d->ncon, m->nconmax) << model.path << ": contact buffer full";
      for (int i = 0; i < d->ncon; ++i) {
        const int g1 = std::min(d->contact[i].geom1, d->contact[i].geom2);
        const int g2 = std::max(d->contact[i].geom1, d->contact[i].geom2);
        if (scene->geom_role(g1) != GeomRole::kArm && scene->geom_role(g2) != GeomRole::kArm) {
          continue;
        }
        seen.insert({g1, g2});
        const int b1 = base->geom_bodyid[g1], b2 = base->geom_bodyid[g2];
        if (excluded_bodies.count({std::min(b1, b2), std::max(b1, b2)})) continue;
        EXPECT_TRUE(ours.count({g1, g2}))
            << model.path << ": MuJoCo collides " << scene->GeomName(g1) << " and "
            << scene->GeomName(g2) << ", which urplan does not check ("
            << CollisionRules::Describe(rules.Judge(g1, g2)) << ")";
        ++compared;
      }
    }
    // The other way: a pair urplan checks that MuJoCo never returned is one of the narrow-phase
    // routines known to miss pairs at large margins (box-box, height fields) or never came near.
    int missing = 0;
    for (const auto& pair : ours) missing += !seen.count(pair);
    EXPECT_LE(missing, static_cast<int>(ours.size()) / 4)
        << model.path << ": " << missing << " of " << ours.size()
        << " pairs urplan checks were never returned by MuJoCo";
  }
  EXPECT_GT(compared, 1000);
}

}  // namespace
}  // namespace urplan
