// Scene loading: the project's UR5, a model it did not write (Menagerie's UR5e), a small arm
// written here, and broken models with the messages they must produce.
#include "src/model/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::SourcePath;

std::string ErrorOf(const std::string& path, const SceneOptions& options = {}) {
  try {
    Scene::Load(path, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Scene, FindsTheUr5ArmJointsAndLimits) {
  const auto scene = Scene::Load(SourcePath("mjcf/ur5.xml"));
  const std::array<std::string, 6> names = {"shoulder_pan_joint", "shoulder_lift_joint",
                                            "elbow_joint",        "wrist_1_joint",
                                            "wrist_2_joint",      "wrist_3_joint"};
  EXPECT_EQ(scene->joint_names(), names);
  for (int i = 0; i < kArmJoints; ++i) {
    const double limit = i == 2 ? kPi : 2 * kPi;
    EXPECT_NEAR(scene->lower()[i], -limit, 1e-12) << names[i];
    EXPECT_NEAR(scene->upper()[i], limit, 1e-12) << names[i];
  }
  EXPECT_TRUE(scene->has_tcp());
  EXPECT_GE(scene->FindSite("flange"), 0);
  EXPECT_EQ(scene->model()->nu, 6);  // position actuators for dynamic playback
}

TEST(Scene, Ur5MassIsTheRealRobots) {
  const auto scene = Scene::Load(SourcePath("mjcf/ur5.xml"));
  const mjModel* m = scene->model();
  double arm = 0;
  for (int b = 0; b < m->nbody; ++b) {
    if (scene->BodyName(b) != "tool0") arm += m->body_mass[b];
  }
  EXPECT_NEAR(arm, 18.4, 0.01);
}

TEST(Scene, ClassifiesArmBaseAndEnvironmentGeoms) {
  const auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  const mjModel* m = scene->model();
  int obstacles = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    const std::string name = scene->GeomName(g);
    if (name.rfind("obs_", 0) == 0) {
      ++obstacles;
      EXPECT_EQ(scene->geom_role(g), GeomRole::kEnvironment) << name;
      EXPECT_EQ(m->geom_type[g], mjGEOM_CAPSULE) << name;
    } else if (name == "base_col") {
      EXPECT_EQ(scene->geom_role(g), GeomRole::kBase);
    } else if (name == "floor") {
      // For pictures: environment, and never collides.
      EXPECT_EQ(scene->geom_role(g), GeomRole::kEnvironment);
      EXPECT_EQ(m->geom_contype[g] | m->geom_conaffinity[g], 0);
    } else {
      EXPECT_EQ(scene->geom_role(g), GeomRole::kArm) << name;
    }
  }
  EXPECT_EQ(obstacles, 9);
  for (const GeomPair& pair : scene->collision_pairs()) {
    EXPECT_NE(scene->GeomName(pair.geom1), "floor");
    EXPECT_NE(scene->GeomName(pair.geom2), "floor");
    // No pair that no arm motion changes: base vs environment, environment vs environment.
    EXPECT_TRUE(scene->geom_role(pair.geom1) == GeomRole::kArm ||
                scene->geom_role(pair.geom2) == GeomRole::kArm);
  }
}

TEST(Scene, MountYawIsInTheMountBody) {
  const auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  const mjModel* m = scene->model();
  const int mount = mj_name2id(m, mjOBJ_BODY, "ur5_mount");
  ASSERT_GE(mount, 0);
  // quaternion of a 22.5 degree rotation about z
  EXPECT_NEAR(m->body_quat[4 * mount + 0], std::cos(DegToRad(22.5) / 2), 1e-12);
  EXPECT_NEAR(m->body_quat[4 * mount + 3], std::sin(DegToRad(22.5) / 2), 1e-12);
}

TEST(Scene, LoadsMenagerieUr5e) {
  const std::string path = testing::SharedModel("menagerie_ur5e/scene_capsules.xml");
  URPLAN_REQUIRE_SHARED(path);
  SceneOptions options;
  options.tcp = "attachment_site";
  const auto scene = Scene::Load(path, options);
  EXPECT_EQ(scene->joint_names()[0], "shoulder_pan_joint");
  EXPECT_EQ(scene->joint_names()[5], "wrist_3_joint");
  EXPECT_NEAR(scene->upper()[2], 3.1415, 1e-9);
  EXPECT_TRUE(scene->has_tcp());
  EXPECT_FALSE(scene->collision_pairs().empty());
}

TEST(Scene, MissingTcpListsTheSitesAndBodies) {
  const std::string path = testing::SharedModel("menagerie_ur5e/scene_capsules.xml");
  URPLAN_REQUIRE_SHARED(path);
  const auto scene = Scene::Load(path);  // default TCP 'tcp' is not in this model
  EXPECT_FALSE(scene->has_tcp());
  try {
    scene->tcp();
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no site or body named 'tcp' for the TCP; sites are: "
                                    "attachment_site; bodies are: "));
    EXPECT_THAT(e.what(), HasSubstr("wrist_3_link"));
  }
}

// A small arm of six hinges, unlimited, on a base welded to the world, in a model of its own.
const char kSmallArm[] = R"(<mujoco model="small arm">
  <compiler angle="radian"/>
  <worldbody>
    <geom name="floor_post" type="capsule" fromto="0.5 0 0 0.5 0 1" size="0.05"/>
    <body name="b0">
      <body name="b1"><joint name="j1" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.2" size="0.04"/>
        <body name="b2" pos="0 0 0.2"><joint name="j2" axis="0 1 0"/>
          <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03"/>
          <body name="b3" pos="0.3 0 0"><joint name="j3" axis="0 1 0"/>
            <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03"/>
            <body name="b4" pos="0.3 0 0"><joint name="j4" axis="1 0 0"/>
              <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
              <body name="b5"><joint name="j5" axis="0 1 0"/>
                <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
                <body name="b6"><joint name="j6" axis="1 0 0"/>
                  <geom type="sphere" size="0.03" pos="0.05 0 0"/>
                  <site name="tip" pos="0.08 0 0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <!-- The wrist sphere and the forearm's end overlap in every pose (b4 and b5 have no geoms). -->
  <contact><exclude body1="b3" body2="b6"/></contact>
</mujoco>)";

TEST(Scene, LoadsASmallArmItDidNotWrite) {
  testing::TempDir dir;
  SceneOptions options;
  options.tcp = "tip";
  const auto scene = Scene::Load(dir.Write("arm.xml", kSmallArm), options);
  EXPECT_EQ(scene->joint_names()[0], "j1");
  EXPECT_EQ(scene->joint_names()[5], "j6");
  for (int i = 0; i < kArmJoints; ++i) {
    EXPECT_EQ(scene->lower()[i], -2 * kPi);  // unlimited hinges are treated as +-2 pi
    EXPECT_EQ(scene->upper()[i], 2 * kPi);
  }
  // Unnamed geoms get a name from their body.
  const mjModel* m = scene->model();
  EXPECT_EQ(scene->GeomName(m->body_geomadr[mj_name2id(m, mjOBJ_BODY, "b2")]), "b2/geom0");
}

// A height field in the environment is measured like any other obstacle (src/geom_distance).
TEST(Scene, AHeightFieldIsAnObstacle) {
  testing::TempDir dir;
  std::string text = kSmallArm;
  text.insert(text.find("<worldbody>"),
              R"(<asset><hfield name="terrain" nrow="4" ncol="4" size="2 2 0.1 0.1"/></asset>)");
  text.insert(text.find("<worldbody>") + 11,
              R"(<geom name="ground" type="hfield" hfield="terrain" pos="0 0 -0.3"/>)");
  SceneOptions options;
  options.tcp = "tip";
  const auto scene = Scene::Load(dir.Write("hfield.xml", text), options);
  const int ground = mj_name2id(scene->model(), mjOBJ_GEOM, "ground");
  int pairs = 0;
  for (const GeomPair& p : scene->collision_pairs()) pairs += p.geom1 == ground;
  EXPECT_GT(pairs, 0);
  EXPECT_EQ(scene->geom_shape(ground).core, CoreKind::kHField);
}

TEST(Scene, NamedJointsMustBeAChainBaseToTip) {
  testing::TempDir dir;
  const std::string path = dir.Write("arm.xml", kSmallArm);
  SceneOptions options;
  options.joint_names = {"j1", "j2", "j3", "j4", "j5", "j6"};
  EXPECT_EQ(Scene::Load(path, options)->joint_names()[3], "j4");
  options.joint_names = {"j2", "j1", "j3", "j4", "j5", "j6"};
  EXPECT_THAT(ErrorOf(path, options), HasSubstr("'j1' does not come after 'j2'"));
  options.joint_names = {"j1", "j2", "j3", "j4", "j5", "nope"};
  EXPECT_THAT(ErrorOf(path, options), HasSubstr("no joint named 'nope'; hinge joints are: j1, j2"));
  options.joint_names = {"j1", "j2"};
  EXPECT_THAT(ErrorOf(path, options), HasSubstr("2 arm joints named; expected 6"));
}

TEST(Scene, RejectsModelsWithoutOneSixHingeChain) {
  testing::TempDir dir;
  std::string five = kSmallArm;
  five.replace(five.find("<joint name=\"j6\" axis=\"1 0 0\"/>"), 31, "");
  EXPECT_THAT(ErrorOf(dir.Write("five.xml", five)),
              HasSubstr("no unbranched chain(s) of 6 hinge joints among the model's 5 hinges"));

  // Two copies of the arm side by side: which one is meant must be said.
  std::string two = kSmallArm;
  std::string body = two.substr(two.find("<body name=\"b0\">"));
  body = body.substr(0, body.find("</worldbody>"));
  std::string copy = body;
  for (const char* n :
       {"b0", "b1", "b2", "b3", "b4", "b5", "b6", "j1", "j2", "j3", "j4", "j5", "j6", "tip"}) {
    const std::string from = std::string("\"") + n + "\"", to = std::string("\"") + n + "_b\"";
    for (auto at = copy.find(from); at != std::string::npos; at = copy.find(from, at + to.size())) {
      copy.replace(at, from.size(), to);
    }
  }
  two.insert(two.find("</worldbody>"), copy);
  EXPECT_THAT(ErrorOf(dir.Write("two.xml", two)), HasSubstr("2 unbranched chain(s) of 6 hinge"));
}

TEST(Scene, BrokenFilesGiveMujocosMessageAndTheFile) {
  testing::TempDir dir;
  const std::string bad =
      dir.Write("bad.xml", "<mujoco>\n  <worldbody>\n    <geom type=\"capsule\"\n");
  const std::string message = ErrorOf(bad);
  EXPECT_THAT(message, HasSubstr(bad));
  EXPECT_THAT(message, HasSubstr("MuJoCo cannot load it"));
  EXPECT_THAT(message, HasSubstr("XML parse error"));
  EXPECT_THAT(message, HasSubstr("Line number=3"));
  EXPECT_THAT(ErrorOf(dir.path().string() + "/absent.xml"), HasSubstr("no such file"));
  EXPECT_THAT(ErrorOf(dir.path().string()), HasSubstr("not a regular file"));
  EXPECT_THAT(ErrorOf(dir.Write("empty.xml", "")), HasSubstr("MuJoCo cannot load it"));
  EXPECT_THAT(
      ErrorOf(dir.Write("noarm.xml", "<mujoco><worldbody><geom size=\"1\"/></worldbody></mujoco>")),
      HasSubstr("cannot find the arm"));
}

TEST(Scene, LimitViolationsNameJointAndRange) {
  const auto scene = Scene::Load(SourcePath("mjcf/ur5.xml"));
  JointVector q = JointVector::Zero();
  q[2] = DegToRad(200);
  const auto violations = scene->LimitViolations(q);
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(scene->DescribeViolation(violations[0], true),
            "elbow_joint = 200° is outside [-180°, 180°]");
  q[2] = std::nan("");
  EXPECT_FALSE(scene->WithinLimits(q));
  q[2] = 0;
  EXPECT_TRUE(scene->WithinLimits(q));
  q[0] = 2 * kPi + 1e-9;
  EXPECT_FALSE(scene->WithinLimits(q));
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

TEST(Scene, AGuardWeldedToTheBaseIsCheckedAgainstTheShoulder) {
  // The base and all welded to it form the world's rigid group; only the body that carries the
  // shoulder counts as its parent.
  std::string arm = testing::ReadSource("mjcf/ur5/ur5_arm.xml");
  const std::string anchor = "<body name=\"shoulder_link\">";
  ASSERT_NE(arm.find(anchor), std::string::npos);
  arm.insert(arm.find(anchor),
             "<body name=\"guard\"><geom name=\"guard_col\" type=\"capsule\" "
             "fromto=\"0.2 -0.2 0.1 0.2 0.2 0.1\" size=\"0.02\"/></body>\n");
  testing::TempDir dir;
  dir.Write("ur5_common.xml", testing::ReadSource("mjcf/ur5/ur5_common.xml"));
  dir.Write("ur5_arm.xml", arm);
  const auto scene = Scene::Load(dir.Write("scene.xml", R"(<mujoco>
  <include file="ur5_common.xml"/>
  <worldbody><body name="ur5_mount"><include file="ur5_arm.xml"/></body></worldbody>
</mujoco>)"));
  const mjModel* m = scene->model();
  const int guard = mj_name2id(m, mjOBJ_GEOM, "guard_col");
  const int shoulder = mj_name2id(m, mjOBJ_GEOM, "shoulder_col");
  const int base = mj_name2id(m, mjOBJ_GEOM, "base_col");
  EXPECT_EQ(scene->geom_role(guard), GeomRole::kBase);
  bool guard_pair = false, base_pair = false;
  for (const GeomPair& p : scene->collision_pairs()) {
    auto is = [&](int a, int b) {
      return (p.geom1 == a && p.geom2 == b) || (p.geom1 == b && p.geom2 == a);
    };
    guard_pair = guard_pair || is(guard, shoulder);
    base_pair = base_pair || is(base, shoulder);
  }
  EXPECT_TRUE(guard_pair);  // checked
  EXPECT_FALSE(base_pair);  // parent and child: never
}

}  // namespace
}  // namespace urplan
