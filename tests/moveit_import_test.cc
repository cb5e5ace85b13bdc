// MoveIt's world in (issue 36): planning scenes (YAML) as obstacles, motion plan requests as a
// start and goal, on fixtures written from the message definitions (tests/data/moveit/) and, when
// ../shared is there, on the MoveIt robot of MotionBenchMaker's problems.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "src/app/moveit.h"
#include "src/collision/collision_checker.h"
#include "src/io/trajectory_file.h"
#include "src/model/moveit_request.h"
#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

const std::string kCell = SourcePath("tests/data/moveit/ur5_cell_scene.yaml");
const std::string kRequest = SourcePath("tests/data/moveit/ur5_cell_request.yaml");
const std::string kShelf = SourcePath("tests/data/moveit/shelf_scene_ros.yaml");

TEST(MoveItScene, PrimitivesAreReadWithTheirPosesComposed) {
  const MoveItScene cell = ReadMoveItScene(kCell);
  ASSERT_EQ(cell.objects.size(), 7u);
  EXPECT_EQ(cell.objects[0].obstacle.name, "table");
  EXPECT_EQ(cell.objects[0].obstacle.type, ObstacleType::kBox);
  EXPECT_EQ(cell.objects[0].obstacle.size, Eigen::Vector3d(0.8, 0.6, 0.02));  // full -> half
  // The post: the object's pose composed with the primitive's, a cylinder along its z.
  const Obstacle& post = cell.objects[1].obstacle;
  EXPECT_EQ(post.type, ObstacleType::kCylinder);
  EXPECT_NEAR((post.from - Eigen::Vector3d(0.45, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((post.to - Eigen::Vector3d(0.45, 0, 0.46)).norm(), 0, 1e-12);
  EXPECT_EQ(post.radius, 0.07);
  // One object of four primitives: its id and the primitive's index.
  EXPECT_EQ(cell.objects[2].obstacle.name, "cage_0");
  EXPECT_EQ(cell.objects[6].frame, "base_link");
  EXPECT_NEAR(cell.objects[6].obstacle.quat.norm(), 1.0, 1e-15);
  EXPECT_EQ(cell.robot_state.at("finger_joint"), 0.0);
  const MoveItScene shelf = ReadMoveItScene(kShelf);
  ASSERT_EQ(shelf.objects.size(), 3u);
  EXPECT_EQ(shelf.objects[1].obstacle.name, "shelf_1");
  EXPECT_NEAR((shelf.objects[1].obstacle.pos - Eigen::Vector3d(0, 0.6, 0.7)).norm(), 0, 1e-12);
  EXPECT_EQ(shelf.objects[2].obstacle.type, ObstacleType::kSphere);
}

TEST(MoveItScene, ImportPlanAndVerifyFromARequest) {
  testing::TempDir dir;
  const std::string scene = (dir.path() / "cell.xml").string();
  const auto imported = RunCli(
      {"scene", "import-moveit", kCell, "--robot", SourcePath("mjcf/ur5.xml"), "--out", scene});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  const auto s = Scene::Load(scene);
  for (const char* name : {"table", "post", "cage_0", "cage_3", "lid"}) {
    EXPECT_GE(mj_name2id(s->model(), mjOBJ_GEOM, name), 0) << name;
  }
  const std::string out = (dir.path() / "t.json").string();
  const auto planned = RunCli({"plan", "--request", kRequest, "--scene", scene, "--out", out});
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  const Path path = LoadTrajectory(out, *s);
  const MoveItRequest request = ReadMoveItRequest(kRequest);
  EXPECT_EQ(path.front(), ArmValues(*s, request.start, "start"));
  EXPECT_EQ(path.back(), ProblemFromMoveItRequest(request, *s, "", nullptr).goal);
  EXPECT_EQ(RunCli({"verify", "--scene", scene, out}).exit_code, 0);
}

TEST(MoveItScene, BadScenesAndRequestsAreRefusedNamingTheFileAndKey) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "x.xml").string();
  auto import = [&](const std::string& yaml) {
    return RunCli({"scene", "import-moveit", dir.Write("s.yaml", yaml), "--robot",
                   SourcePath("mjcf/ur5.xml"), "--out", out});
  };
  const std::string head = "world:\n  collision_objects:\n    - id: thing\n      primitives:\n";
  auto r = import(head +
                  "        - {type: cone, dimensions: [0.2, 0.1]}\n      primitive_poses:\n"
                  "        - {position: [1, 1, 0.1], orientation: [0, 0, 0, 1]}\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("world.collision_objects[0].primitives[0]: a cone"));
  EXPECT_THAT(r.err, HasSubstr("replace it with a cylinder"));
  r = import(head +
             "        - {type: 9, dimensions: [0.2]}\n      primitive_poses:\n"
             "        - {position: [1, 1, 0.1], orientation: [0, 0, 0, 1]}\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown primitive type '9'"));
  r = import(head +
             "        - {type: box, dimensions: [0.2, 0.2, 0.2]}\n      primitive_poses:\n"
             "        - {position: [1, 1, 0.1], orientation: [0, 0, 0.1, 1]}\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("primitive_poses[0].orientation: a quaternion of norm 1.00498756"));
  r = import(head +
             "        - {type: box, dimensions: [0.2, 0.2]}\n      primitive_poses:\n"
             "        - {position: [1, 1, 0.1], orientation: [0, 0, 0, 1]}\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("a box has 3 dimensions"));
  r = import("header: {frame_id: world}\nid: not_a_scene\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not a planning scene"));
  r = import(
      "world:\n  collision_objects:\n    - id: held\n      header: {frame_id: wrist_3_link}\n"
      "      primitives:\n        - {type: sphere, dimensions: [0.02]}\n"
      "      primitive_poses:\n        - {position: [0, 0, 0.2], orientation: [0, 0, 0, 1]}\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("its frame 'wrist_3_link' moves with the robot"));
  EXPECT_FALSE(std::filesystem::exists(out));

  // A request without an arm joint, and one that is no request.
  const std::string scene = (dir.path() / "cell.xml").string();
  ASSERT_EQ(RunCli({"scene", "import-moveit", kCell, "--robot", SourcePath("mjcf/ur5.xml"), "--out",
                    scene})
                .exit_code,
            0);
  std::string request = testing::ReadFile(kRequest);
  request.replace(request.find("wrist_3_joint]"), 14, "tool_joint]");
  const std::string traj = (dir.path() / "t.json").string();
  r = RunCli({"plan", "--request", dir.Write("r.yaml", request), "--scene", scene, "--out", traj});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err,
              HasSubstr("start_state.joint_state: no value for the arm's joints wrist_3_joint"));
  r = RunCli({"plan", "--request", kCell, "--scene", scene, "--out", traj});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not a motion plan request"));
  EXPECT_FALSE(std::filesystem::exists(traj));
}

TEST(MoveItScene, TheMoveItRobotFromUrdfAndSrdfWithAScene) {
  const std::string urdf = testing::SharedModel("ur5_robotiq85/ur5.urdf");
  if (urdf.empty()) GTEST_SKIP() << "../shared/models is absent";
  testing::TempDir dir;
  // A table under the robot's base (0.9144 m up) and a wall behind it.
  const std::string yaml = dir.Write(
      "table.yaml",
      "world:\n  collision_objects:\n"
      "    - {id: table, header: {frame_id: world}, primitives: [{type: box, dimensions: [1.5, "
      "1.5, 0.1]}], primitive_poses: [{position: [0, 0.6, 0.8], orientation: [0, 0, 0, 1]}]}\n"
      "    - {id: wall, header: {frame_id: world}, primitives: [{type: box, dimensions: [0.05, "
      "1.5, 1.0]}], primitive_poses: [{position: [-0.7, 0, 1.4], orientation: [0, 0, 0, 1]}]}\n");
  const std::string scene = (dir.path() / "ur5r.xml").string();
  const auto r = RunCli({"scene", "import-moveit", yaml, "--robot", urdf, "--srdf",
                         testing::SharedModel("ur5_robotiq85/ur5.srdf"), "--out", scene});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  SceneOptions o;
  o.tcp = "robotiq_85_base_link";
  const auto s = Scene::Load(scene, o);
  EXPECT_GE(mj_name2id(s->model(), mjOBJ_GEOM, "table"), 0);
  CollisionChecker checker(s);
  JointVector home;
  home << 0, -1.57, 0, -1.57, 0, 0;
  EXPECT_TRUE(checker.IsValid(home));
}

}  // namespace
}  // namespace urplan
