// URDF in (issue 36, its first part): scene new --robot X.urdf writes MJCF itself from urdfdom's
// reading, every number at full precision; package:// paths resolved (and the folders tried
// named when not); an SRDF's disable_collisions as excludes, checked as MoveIt checks.
#include "src/edit/urdf_import.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "src/collision/collision_checker.h"
#include "src/io/trajectory_file.h"
#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;

// A binary STL tetrahedron of side `s`.
std::string Tetrahedron(float s) {
  const float v[4][3] = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string out(80, '\0');
  const std::uint32_t n = 4;
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : faces) {
    out.append(12, '\0');
    for (const int k : f) out.append(reinterpret_cast<const char*>(v[k]), 12);
    out.append(2, '\0');
  }
  return out;
}

// A two-link arm on six hinges whose meshes live in a package.
std::string ArmUrdf(const std::string& mesh_uri) {
  std::string s = "<robot name=\"pkg_arm\">\n<link name=\"base\"/>\n";
  std::string parent = "base";
  for (int i = 1; i <= 6; ++i) {
    const std::string link = "l" + std::to_string(i);
    s += "<link name=\"" + link +
         "\"><inertial><mass value=\"0.5\"/><origin xyz=\"0 0 0.01\" rpy=\"0.1 0.2 0.3\"/>"
         "<inertia ixx=\"0.002\" ixy=\"0.0001\" ixz=\"0\" iyy=\"0.003\" iyz=\"0\" izz=\"0.001\"/>"
         "</inertial><collision><origin xyz=\"0 0 0.05\"/><geometry>" +
         (i == 3 ? "<mesh filename=\"" + mesh_uri + "\" scale=\"0.5 0.5 0.5\"/>"
                 : std::string("<cylinder radius=\"0.03\" length=\"0.08\"/>")) +
         "</geometry></collision></link>\n";
    s +=
        "<joint name=\"j" + std::to_string(i) + "\" type=\"revolute\"><parent link=\"" + parent +
        "\"/><child link=\"" + link + "\"/><origin xyz=\"0 0.0123456789012345 0.1\" " +
        "rpy=\"0.3141592653589793 0 -1.5707963267948966\"/><axis xyz=\"0 0 1\"/>" +
        "<limit lower=\"-3.14159265\" upper=\"3.14159265\" effort=\"1\" velocity=\"1\"/></joint>\n";
    parent = link;
  }
  s += "<link name=\"tool\"/><joint name=\"tool_fixed\" type=\"fixed\"><parent link=\"l6\"/>"
       "<child link=\"tool\"/><origin xyz=\"0 0 0.1\"/></joint>\n</robot>\n";
  return s;
}

class UrdfImportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.Write("ws/src/arm_description/meshes/link3.stl", Tetrahedron(0.1f));
    urdf_ = dir_.Write("robot/arm.urdf", ArmUrdf("package://arm_description/meshes/link3.stl"));
  }
  std::string Root() const { return (dir_.path() / "ws/src").string(); }
  testing::TempDir dir_;
  std::string urdf_;
};

TEST_F(UrdfImportTest, PackagePathsAreResolvedOrTheFoldersTriedNamed) {
  EXPECT_EQ(ResolveUrdfPath("package://arm_description/meshes/link3.stl", urdf_, {Root()}),
            (dir_.path() / "ws/src/arm_description/meshes/link3.stl").string());
  // ROS_PACKAGE_PATH, as ROS users set it.
  setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + Root()).c_str(), 1);
  EXPECT_NO_THROW(ResolveUrdfPath("package://arm_description/meshes/link3.stl", urdf_, {}));
  unsetenv("ROS_PACKAGE_PATH");
  try {
    ResolveUrdfPath("package://arm_description/meshes/link3.stl", urdf_, {});
    ADD_FAILURE() << "an unresolvable package:// path was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("package://arm_description/meshes/link3.stl"));
    EXPECT_THAT(e.what(), HasSubstr((dir_.path() / "robot/arm_description").string()));
    EXPECT_THAT(e.what(), HasSubstr("--package-path"));
  }
  // file:// and plain paths.
  const std::string abs = (dir_.path() / "ws/src/arm_description/meshes/link3.stl").string();
  EXPECT_EQ(ResolveUrdfPath("file://" + abs, urdf_, {}), abs);
  EXPECT_EQ(ResolveUrdfPath("../ws/src/arm_description/meshes/link3.stl", urdf_, {}), abs);
}

TEST_F(UrdfImportTest, SceneNewWritesEveryNumberAtFullPrecision) {
  const std::string out = (dir_.path() / "scenes/arm_scene.xml").string();
  std::filesystem::create_directories(dir_.path() / "scenes");
  const auto r = RunCli({"scene", "new", "--robot", urdf_, "--package-path", Root(), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto scene = Scene::Load(out, [] {
    SceneOptions o;
    o.tcp = "tool";
    return o;
  }());
  // Limits as the URDF states them, not to 6 digits.
  for (int i = 0; i < kArmJoints; ++i) {
    EXPECT_NEAR(scene->lower()[i], -3.14159265, 1e-12);
    EXPECT_NEAR(scene->upper()[i], 3.14159265, 1e-12);
  }
  // Joint origins: every body's pose in its parent as urdfdom read it (rpy to a quaternion).
  const mjModel* m = scene->model();
  const int l2 = mj_name2id(m, mjOBJ_BODY, "l2");
  ASSERT_GT(l2, 0);
  EXPECT_NEAR(m->body_pos[3 * l2 + 1], 0.0123456789012345, 1e-15);
  const double half = 0.3141592653589793 / 2, yaw = -1.5707963267948966 / 2;
  // q = qz(yaw) * qx(roll): w = cos(r/2)cos(y/2), x = sin(r/2)cos(y/2), y = sin(r/2)sin(y/2)...
  EXPECT_NEAR(m->body_quat[4 * l2 + 0], std::cos(half) * std::cos(yaw), 1e-12);
  EXPECT_NEAR(m->body_quat[4 * l2 + 1], std::sin(half) * std::cos(yaw), 1e-12);
  EXPECT_NEAR(m->body_quat[4 * l2 + 3], std::cos(half) * std::sin(yaw), 1e-12);
  // The package's mesh is the scene's, scaled; the scene finds it from its own folder.
  EXPECT_EQ(m->nmesh, 1);
  EXPECT_THAT(testing::ReadFile(out), HasSubstr("scale=\"0.5 0.5 0.5\""));
  EXPECT_EQ(scene->joint_names()[0], "j1");
  // Without the package folder: exit 2, naming the path, nothing written.
  const std::string other = (dir_.path() / "scenes/none.xml").string();
  const auto bad = RunCli({"scene", "new", "--robot", urdf_, "--out", other});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("package://arm_description/meshes/link3.stl"));
  EXPECT_FALSE(std::filesystem::exists(other));
}

TEST_F(UrdfImportTest, BadUrdfAndSrdfAreRefusedNamingTheFile) {
  const std::string out = (dir_.path() / "x.xml").string();
  const std::string floating =
      dir_.Write("robot/floating.urdf",
                 "<robot name=\"f\"><link name=\"a\"/><link name=\"b\"/><joint name=\"free\" "
                 "type=\"floating\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>");
  auto r = RunCli({"scene", "new", "--robot", floating, "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("joint 'free' is floating or planar"));
  const std::string other_srdf =
      dir_.Write("robot/other.srdf", "<robot name=\"someone_else\"></robot>");
  r = RunCli({"scene", "new", "--robot", urdf_, "--package-path", Root(), "--srdf", other_srdf,
              "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("an SRDF of the robot 'someone_else'"));
  r = RunCli({"scene", "new", "--robot", testing::SourcePath("mjcf/ur5.xml"), "--srdf", other_srdf,
              "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--srdf goes with a URDF robot"));
  EXPECT_FALSE(std::filesystem::exists(out));
  // An SRDF's pair of a link the model lacks is a note, not a failure.
  const std::string srdf = dir_.Write(
      "robot/arm.srdf",
      "<robot name=\"pkg_arm\"><disable_collisions link1=\"l1\" link2=\"l2\" reason=\"Adjacent\"/>"
      "<disable_collisions link1=\"l1\" link2=\"camera\" reason=\"Never\"/></robot>");
  r = RunCli(
      {"scene", "new", "--robot", urdf_, "--package-path", Root(), "--srdf", srdf, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("camera is not a link of pkg_arm"));
  const std::string text = testing::ReadFile(out);
  EXPECT_THAT(text, HasSubstr("<exclude body1=\"l1\" body2=\"l2\"/>  <!-- Adjacent -->"));
  EXPECT_THAT(text, HasSubstr("filterparent=\"disable\""));
}

// An SRDF for tests/data/urdf_arm/arm6.urdf, as MoveIt's Setup Assistant writes one: a chain
// group, a joints group (with a joint the URDF lacks), a chain from a moving link, a group of a
// link the URDF lacks, group states (one naming a joint the URDF lacks), an end effector, the
// adjacent links' disable_collisions, and the elements urplan ignores.
std::string Arm6Srdf(const std::string& home_wrist_3 = "0.123456789012345678") {
  return R"(<?xml version="1.0"?>
<robot name="arm6">
  <virtual_joint name="fixed_base" type="fixed" parent_frame="world" child_link="base_link"/>
  <group name="manipulator">
    <chain base_link="base_link" tip_link="tool0"/>
  </group>
  <group name="wrist">
    <joint name="wrist_1_joint"/>
    <joint name="wrist_2_joint"/>
    <joint name="wrist_3_joint"/>
    <joint name="gripper_joint"/>
  </group>
  <group name="from_upper_arm">
    <chain base_link="upper_arm_link" tip_link="wrist_3_link"/>
  </group>
  <group name="hand">
    <link name="camera_link"/>
  </group>
  <group_state name="home" group="manipulator">
    <joint name="shoulder_pan_joint" value="2.4434609527920612"/>
    <joint name="shoulder_lift_joint" value="-1.0471975511965976"/>
    <joint name="elbow_joint" value="1.0471975511965976"/>
    <joint name="wrist_1_joint" value="-1.5707963267948966"/>
    <joint name="wrist_2_joint" value="-1.5707963267948966"/>
    <joint name="wrist_3_joint" value=")" +
         home_wrist_3 + R"("/>
  </group_state>
  <group_state name="away" group="manipulator">
    <joint name="shoulder_pan_joint" value="3.839724354387525"/>
    <joint name="shoulder_lift_joint" value="-1.0471975511965976"/>
    <joint name="elbow_joint" value="1.0471975511965976"/>
    <joint name="wrist_1_joint" value="-1.5707963267948966"/>
    <joint name="wrist_2_joint" value="-1.5707963267948966"/>
    <joint name="wrist_3_joint" value="0"/>
    <joint name="finger_joint" value="0.2"/>
  </group_state>
  <end_effector name="tool" parent_link="tool0" group="hand"/>
  <passive_joint name="gripper_joint"/>
  <disable_collisions link1="base_link" link2="shoulder_link" reason="Adjacent"/>
  <disable_collisions link1="shoulder_link" link2="upper_arm_link" reason="Adjacent"/>
  <disable_collisions link1="upper_arm_link" link2="forearm_link" reason="Adjacent"/>
  <disable_collisions link1="forearm_link" link2="wrist_1_link" reason="Adjacent"/>
  <disable_collisions link1="wrist_1_link" link2="wrist_2_link" reason="Adjacent"/>
  <disable_collisions link1="wrist_2_link" link2="wrist_3_link" reason="Adjacent"/>
  <disable_collisions link1="wrist_3_link" link2="camera_link" reason="Never"/>
</robot>
)";
}

std::string CustomText(const mjModel* m, const std::string& name) {
  const int t = mj_name2id(m, mjOBJ_TEXT, name.c_str());
  return t < 0 ? "(none)" : std::string(m->text_data + m->text_adr[t]);
}

TEST(UrdfImportSrdf, GroupsStatesAndTheEndEffectorComeIn) {
  testing::TempDir dir;
  const std::string srdf = dir.Write("arm6.srdf", Arm6Srdf());
  const std::string out = (dir.path() / "arm6.xml").string();
  const auto r =
      RunCli({"scene", "new", "--robot", testing::SourcePath("tests/data/urdf_arm/arm6.urdf"),
              "--srdf", srdf, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Names the model lacks: notes, not failures.
  EXPECT_THAT(r.err, HasSubstr("gripper_joint is not a joint of arm6: left out of the group"));
  EXPECT_THAT(r.err, HasSubstr("camera_link is not a link of arm6: left out of the group"));
  EXPECT_THAT(r.err, HasSubstr("group hand moves no joint of the model: left out"));
  EXPECT_THAT(r.err, HasSubstr("finger_joint is not a joint of arm6: left out of the state away"));
  EXPECT_THAT(r.err, HasSubstr("camera_link is not a link of arm6"));
  const auto scene = Scene::Load(out);
  const mjModel* m = scene->model();
  EXPECT_EQ(CustomText(m, "group:manipulator"),
            "shoulder_pan_joint shoulder_lift_joint elbow_joint wrist_1_joint wrist_2_joint "
            "wrist_3_joint");
  EXPECT_EQ(CustomText(m, "group:wrist"), "wrist_1_joint wrist_2_joint wrist_3_joint");
  // A chain's joints are its links' parent joints except the base link's (as MoveIt builds it).
  EXPECT_EQ(CustomText(m, "group:from_upper_arm"),
            "elbow_joint wrist_1_joint wrist_2_joint wrist_3_joint");
  EXPECT_EQ(CustomText(m, "group:hand"), "(none)");
  EXPECT_EQ(ModelGroups(m), (std::vector<std::string>{"manipulator", "wrist", "from_upper_arm"}));
  // The states as keys, at full precision; the model's joints are the arm's six.
  ASSERT_EQ(m->nq, 6);
  EXPECT_EQ(scene->ConfigurationNames(), (std::vector<std::string>{"home", "away"}));
  const int home = mj_name2id(m, mjOBJ_KEY, "home");
  ASSERT_GE(home, 0);
  const double expected[6] = {2.4434609527920612,  -1.0471975511965976, 1.0471975511965976,
                              -1.5707963267948966, -1.5707963267948966, 0.123456789012345678};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(m->key_qpos[home * m->nq + i], expected[i], 1e-12) << i;
  EXPECT_EQ((*scene->NamedConfiguration("home"))[5], m->key_qpos[home * m->nq + 5]);
  EXPECT_FALSE(scene->NamedConfiguration("nowhere"));
  // The end effector's parent link carries the site tcp, at its origin.
  const int tcp = mj_name2id(m, mjOBJ_SITE, "tcp");
  ASSERT_GE(tcp, 0);
  EXPECT_STREQ(m->names + m->name_bodyadr[m->site_bodyid[tcp]], "tool0");
  EXPECT_EQ(Eigen::Vector3d(m->site_pos + 3 * tcp), Eigen::Vector3d::Zero());
  // The URDF's root link "world" is the world: no body of that name besides MuJoCo's own.
  EXPECT_EQ(mj_name2id(m, mjOBJ_BODY, "world"), 0);

  // A problem by group and configuration names: the path starts at the key exactly.
  const std::string problem = dir.Write(
      "p.json",
      R"({"scene": "arm6.xml", "group": "manipulator", "start": "home", "goal": "away"})");
  const std::string traj = (dir.path() / "t.json").string();
  const auto planned = RunCli({"plan", "--problem", problem, "--time-limit",
                               std::to_string(testing::kSafetyNetSeconds), "--out", traj});
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  const Path path = LoadTrajectory(traj, *scene);
  EXPECT_EQ(path.front(), *scene->NamedConfiguration("home"));
  EXPECT_EQ(path.back(), *scene->NamedConfiguration("away"));

  // An unknown configuration name, an unknown group: exit 2, naming them; nothing written.
  const std::string other = (dir.path() / "u.json").string();
  auto bad =
      RunCli({"plan", "--problem", dir.Write("p2.json", R"({"scene": "arm6.xml", "start": "nowhere",
                                              "goal": "away"})"),
              "--out", other});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("field 'start'"));
  EXPECT_THAT(bad.err, HasSubstr("no configuration named 'nowhere' (it has: home, away)"));
  bad = RunCli({"plan", "--problem",
                dir.Write("p3.json", R"({"scene": "arm6.xml", "start": "home", "goal": "up"})"),
                "--out", other});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("field 'goal'"));
  EXPECT_THAT(bad.err, HasSubstr("no configuration named 'up'"));
  bad = RunCli({"plan", "--problem",
                dir.Write("p4.json",
                          R"({"scene": "arm6.xml", "group": "arms", "start": [0, -1, 1, -1, -1, 0],
                               "goal": [0.5, -1, 1, -1, -1, 0]})"),
                "--out", other});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("no joint group 'arms'"));
  EXPECT_THAT(bad.err, HasSubstr("its groups: manipulator, wrist, from_upper_arm"));
  // A group of four joints is not an arm.
  bad = RunCli({"plan", "--problem",
                dir.Write("p5.json", R"({"scene": "arm6.xml", "group": "from_upper_arm",
                                         "start": [0, -1, 1, -1, -1, 0], "goal": [0.5, -1, 1, -1, -1, 0]})"),
                "--out", other});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("the joint group 'from_upper_arm' has 4 joints"));
  EXPECT_FALSE(std::filesystem::exists(other));
}

TEST(UrdfImportSrdf, AGroupStateValueThatIsNotANumberIsRefused) {
  testing::TempDir dir;
  const std::string srdf = dir.Write("arm6.srdf", Arm6Srdf("0.1rad"));
  const std::string out = (dir.path() / "arm6.xml").string();
  const auto r =
      RunCli({"scene", "new", "--robot", testing::SourcePath("tests/data/urdf_arm/arm6.urdf"),
              "--srdf", srdf, "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(srdf + ":"));
  EXPECT_THAT(r.err, HasSubstr("group_state home: joint wrist_3_joint: value must be a finite "
                               "number, got '0.1rad'"));
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(UrdfImportShared, TheMoveItRobotsSrdfGivesItsArmGroupAndHome) {
  const std::string urdf = testing::SharedModel("ur5_robotiq85/ur5.urdf");
  if (urdf.empty()) GTEST_SKIP() << "../shared/models/ur5_robotiq85 is absent";
  testing::TempDir dir;
  const std::string out = (dir.path() / "ur5_robotiq85.xml").string();
  const auto r = RunCli({"scene", "new", "--robot", urdf, "--srdf",
                         testing::SharedModel("ur5_robotiq85/ur5.srdf"), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  SceneOptions o;
  o.group = "manipulator";
  const auto scene = Scene::Load(out, o);
  EXPECT_EQ(GroupJoints(scene->model(), "manipulator"),
            (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                      "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
  EXPECT_EQ(std::vector<std::string>(scene->joint_names().begin(), scene->joint_names().end()),
            GroupJoints(scene->model(), "manipulator"));
  JointVector home;
  home << 0, -1.57, 0, -1.57, 0, 0;
  ASSERT_TRUE(scene->NamedConfiguration("home"));
  EXPECT_EQ(*scene->NamedConfiguration("home"), home);
  // The end effector's parent link (ee_link) carries the site tcp.
  const mjModel* m = scene->model();
  const int tcp = mj_name2id(m, mjOBJ_SITE, "tcp");
  ASSERT_GE(tcp, 0);
  EXPECT_STREQ(m->names + m->name_bodyadr[m->site_bodyid[tcp]], "ee_link");
}

TEST(UrdfImportShared, TheMoveItRobotWithItsSrdfIsCheckedAsMoveItChecksIt) {
  const std::string urdf = testing::SharedModel("ur5_robotiq85/ur5.urdf");
  if (urdf.empty()) GTEST_SKIP() << "../shared/models is absent";
  testing::TempDir dir;
  const std::string out = (dir.path() / "ur5_robotiq85.xml").string();
  const auto r = RunCli({"scene", "new", "--robot", urdf, "--srdf",
                         testing::SharedModel("ur5_robotiq85/ur5.srdf"), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = testing::ReadFile(out);
  std::size_t excludes = 0;
  for (std::size_t at = text.find("<exclude "); at != std::string::npos;
       at = text.find("<exclude ", at + 1)) {
    ++excludes;
  }
  EXPECT_EQ(excludes, 88u);
  SceneOptions o;
  o.tcp = "robotiq_85_base_link";
  const auto scene = Scene::Load(out, o);
  EXPECT_TRUE(scene->model()->opt.disableflags & mjDSBL_FILTERPARENT);
  EXPECT_NEAR(scene->upper()[0], 3.14159265, 1e-12);
  // The SRDF's "home", valid as MoveIt finds it.
  CollisionChecker checker(scene);
  JointVector home;
  home << 0, -1.57, 0, -1.57, 0, 0;
  EXPECT_TRUE(checker.IsValid(home));
  // wrist_2_link and fts_robotside (parent and child of a kind the parent filter would skip) are
  // a checked pair now.
  const int w2 = mj_name2id(scene->model(), mjOBJ_BODY, "wrist_2_link");
  const int fts = mj_name2id(scene->model(), mjOBJ_BODY, "fts_robotside");
  bool found = false;
  for (const GeomPair& p : scene->collision_pairs()) {
    const int b1 = scene->model()->geom_bodyid[p.geom1], b2 = scene->model()->geom_bodyid[p.geom2];
    found |= (b1 == w2 && b2 == fts) || (b1 == fts && b2 == w2);
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace urplan
