// MoveIt motion plan requests in (issue 36, its fourth part): fixtures written from the
// moveit_msgs/MotionPlanRequest and Constraints definitions (tests/data/moveit/), on the project's
// UR5 (mjcf/ur5.xml in ur5_cell_scene.yaml) and the URDF arm (tests/data/urdf_arm/arm6.urdf): a
// link's pose as the goal, frames fixed to the world composed, several goal sets as alternatives,
// joint goals on a limit within their tolerance, and bad requests refused.
#include "src/model/moveit_request.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "src/core/pose.h"
#include "src/io/trajectory_file.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

const std::string kCell = SourcePath("tests/data/moveit/ur5_cell_scene.yaml");
const std::string kPose = SourcePath("tests/data/moveit/ur5_pose_request.yaml");
const std::string kTwoGoals = SourcePath("tests/data/moveit/ur5_two_goals_request.yaml");
const std::string kLimit = SourcePath("tests/data/moveit/ur5_limit_request.yaml");
const std::string kArm6 = SourcePath("tests/data/urdf_arm/arm6.urdf");

// The wall-clock limit as a safety net only: the planners' iterations decide.
const std::string kNoClock = std::to_string(testing::kSafetyNetSeconds);

// The world pose of the point `offset` (in the body's frame) of `body` at q, with the body's
// rotation.
Pose PointPose(const Scene& scene, const JointVector& q, const std::string& body,
               const Eigen::Vector3d& offset) {
  const mjModel* m = scene.model();
  DataPtr d = MakeData(m);
  scene.SetArmQpos(q, d->qpos);
  mj_kinematics(m, d.get());
  const int b = mj_name2id(m, mjOBJ_BODY, body.c_str());
  EXPECT_GE(b, 0) << body;
  Pose p;
  p.rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
  p.pos = Eigen::Vector3d(d->xpos + 3 * b) + p.rot * offset;
  return p;
}

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A pose request for the start `start` (the arm's joints by `names`) and the link's point at
// position / orientation (x, y, z, w) in `frame`.
std::string PoseRequest(const std::array<std::string, kArmJoints>& names, const JointVector& start,
                        const std::string& link, const Eigen::Vector3d& offset,
                        const std::string& frame, const Eigen::Vector3d& position,
                        const Eigen::Quaterniond& orientation) {
  std::string s = "start_state:\n  joint_state:\n    name: [";
  for (int i = 0; i < kArmJoints; ++i) s += (i ? ", " : "") + names[i];
  s += "]\n    position: [";
  for (int i = 0; i < kArmJoints; ++i) s += (i ? ", " : "") + Num(start[i]);
  s += "]\ngoal_constraints:\n  - position_constraints:\n      - header: {frame_id: " + frame +
       "}\n        link_name: " + link + "\n        target_point_offset: [" + Num(offset.x()) +
       ", " + Num(offset.y()) + ", " + Num(offset.z()) +
       "]\n        constraint_region:\n          primitives: [{type: 2, dimensions: [0.001]}]\n"
       "          primitive_poses: [{position: [" +
       Num(position.x()) + ", " + Num(position.y()) + ", " + Num(position.z()) +
       "], orientation: [0, 0, 0, 1]}]\n    orientation_constraints:\n      - header: {frame_id: " +
       frame + "}\n        link_name: " + link + "\n        orientation: [" + Num(orientation.x()) +
       ", " + Num(orientation.y()) + ", " + Num(orientation.z()) + ", " + Num(orientation.w()) +
       "]\n";
  return s;
}

class MoveItRequestTest : public ::testing::Test {
 protected:
  // The cell scene on mjcf/ur5.xml, imported once.
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    scene_path_ = (dir_->path() / "cell.xml").string();
    const auto r = RunCli({"scene", "import-moveit", kCell, "--robot", SourcePath("mjcf/ur5.xml"),
                           "--out", scene_path_});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  testing::CliResult Plan(const std::string& request, const std::string& out,
                          const std::string& planner = "rrt-connect") const {
    return RunCli({"plan", "--request", request, "--scene", scene_path_, "--planner", planner,
                   "--time-limit", kNoClock, "--out", out});
  }
  static testing::TempDir* dir_;
  static std::string scene_path_;
  testing::TempDir tmp_;
};
testing::TempDir* MoveItRequestTest::dir_ = nullptr;
std::string MoveItRequestTest::scene_path_;

TEST_F(MoveItRequestTest, APoseGoalEndsWithTheLinksPointAtThePose) {
  const MoveItRequest request = ReadMoveItRequest(kPose);
  ASSERT_EQ(request.goals.size(), 1u);
  ASSERT_TRUE(request.goals[0].pose);
  const MoveItPoseGoal& g = *request.goals[0].pose;
  EXPECT_EQ(g.link, "wrist_3_link");
  EXPECT_EQ(g.offset, Eigen::Vector3d(0, 0, 0.2323));
  EXPECT_EQ(g.position_tolerance, 0.001);  // the sphere's radius
  EXPECT_EQ(g.rotation_tolerance, Eigen::Vector3d(0.01, 0.01, 0.01));
  EXPECT_EQ(request.group, "manipulator");
  EXPECT_EQ(request.allowed_planning_time, 5.0);

  const auto scene = Scene::Load(scene_path_);
  const Problem p = ProblemFromMoveItRequest(request, *scene, scene_path_, nullptr);
  ASSERT_TRUE(p.goal_pose);
  EXPECT_EQ(p.goal_pose->frame, PoseFrame::kWorld);
  EXPECT_THAT(p.goal_pose->site, ::testing::StartsWith("wrist_3_link:0,0,0.2323"));

  const std::string out = (tmp_.path() / "t.json").string();
  const auto r = Plan(kPose, out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Path path = LoadTrajectory(out, *scene);
  EXPECT_EQ(path.front(), ArmValues(*scene, request.start, "start"));
  const Pose reached = PointPose(*scene, path.back(), g.link, g.offset);
  EXPECT_LT((reached.pos - g.position).norm(), 1e-6);
  EXPECT_LT(RotationDistance(reached.rot, g.orientation.toRotationMatrix()), 1e-6);
  // The point is mjcf/ur5.xml's tcp site.
  const Pose tcp = PointPose(*scene, path.back(), "tool0", Eigen::Vector3d(0, 0, 0.15));
  EXPECT_LT((tcp.pos - reached.pos).norm(), 1e-12);
}

TEST_F(MoveItRequestTest, AFixedLinkFrameIsComposedAndAMovingOneRefused) {
  // arm6.urdf's beam: a link fixed to the world, moved and turned (rpy 0 0 0.6).
  const auto scene = Scene::Load(kArm6, testing::UrdfArmOptions());
  JointVector start, target_q;
  start << DegToRad(140), DegToRad(-60), DegToRad(60), DegToRad(-90), DegToRad(-90), 0;
  target_q << DegToRad(220), DegToRad(-60), DegToRad(60), DegToRad(-90), DegToRad(-90), 0;
  const Eigen::Vector3d offset(0, 0, 0.1823);
  const Pose target = PointPose(*scene, target_q, "wrist_3_link", offset);
  const Pose beam = PointPose(*scene, start, "beam", Eigen::Vector3d::Zero());
  ASSERT_GT(RotationDistance(beam.rot, Eigen::Matrix3d::Identity()), 0.5);
  const Pose in_beam = beam.Inverse() * target;
  const std::string request =
      tmp_.Write("beam.yaml", PoseRequest(scene->joint_names(), start, "wrist_3_link", offset,
                                          "beam", in_beam.pos, Eigen::Quaterniond(in_beam.rot)));
  const Problem p = ProblemFromMoveItRequest(ReadMoveItRequest(request), *scene, kArm6, nullptr);
  ASSERT_TRUE(p.goal_pose);
  const Pose world = FromPendant(p.goal_pose->pose);
  EXPECT_LT((world.pos - target.pos).norm(), 1e-12);
  EXPECT_LT(RotationDistance(world.rot, target.rot), 1e-12);

  const std::string out = (tmp_.path() / "t.json").string();
  const auto r = RunCli({"plan", "--request", request, "--scene", kArm6, "--exclude",
                         testing::kUrdfArmExclude, "--time-limit", kNoClock, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Pose reached =
      PointPose(*scene, LoadTrajectory(out, *scene).back(), "wrist_3_link", offset);
  EXPECT_LT((reached.pos - target.pos).norm(), 1e-6);
  EXPECT_LT(RotationDistance(reached.rot, target.rot), 1e-6);

  // A frame that moves with the arm: exit 2, naming the frame; nothing written.
  const std::string moving = tmp_.Write(
      "moving.yaml", PoseRequest(scene->joint_names(), start, "wrist_3_link", offset,
                                 "wrist_1_link", in_beam.pos, Eigen::Quaterniond(in_beam.rot)));
  const std::string none = (tmp_.path() / "none.json").string();
  const auto bad = RunCli({"plan", "--request", moving, "--scene", kArm6, "--exclude",
                           testing::kUrdfArmExclude, "--out", none});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr(moving + ": goal_constraints[0].position_constraints[0]: frame "
                                          "'wrist_1_link' moves with the robot"));
  EXPECT_FALSE(std::filesystem::exists(none));
}

TEST_F(MoveItRequestTest, SeveralGoalSetsAreAlternatives) {
  const auto scene = Scene::Load(scene_path_);
  const MoveItRequest request = ReadMoveItRequest(kTwoGoals);
  const Problem p = ProblemFromMoveItRequest(request, *scene, scene_path_, nullptr);
  ASSERT_EQ(p.more_goals.size(), 1u);
  const JointVector in_collision = p.goal, free = p.more_goals[0];
  // rrt-connect grows toward both: the first, in collision, is left out.
  const std::string out = (tmp_.path() / "t.json").string();
  auto r = Plan(kTwoGoals, out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(LoadTrajectory(out, *scene).back(), free);
  EXPECT_NE(free, in_collision);
  // A planner of one goal plans to the first valid one: here the second.
  const std::string one = (tmp_.path() / "one.json").string();
  r = Plan(kTwoGoals, one, "rrt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(LoadTrajectory(one, *scene).back(), free);
  // Both free (the free set, then it with another pan angle): rrt ends on the first.
  std::string text = testing::ReadFile(kTwoGoals);
  const std::size_t sets = text.find("  - name: into_the_post"),
                    second = text.find("  - name: free"), end = text.find("path_constraints");
  ASSERT_LT(sets, second);
  ASSERT_LT(second, end);
  const std::string free_set = text.substr(second, end - second);
  std::string moved = free_set;
  moved.replace(moved.find("-4.799655442984406"), 18, "-4.5");
  text.replace(sets, end - sets, free_set + moved);
  const std::string both = tmp_.Write("both.yaml", text);
  const Problem pb =
      ProblemFromMoveItRequest(ReadMoveItRequest(both), *scene, scene_path_, nullptr);
  EXPECT_EQ(pb.goal, free);
  r = Plan(both, out, "rrt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(LoadTrajectory(out, *scene).back(), free);
  // Every goal set in collision: an invalid goal, naming how many.
  text = testing::ReadFile(kTwoGoals);
  const std::string collide_set = text.substr(sets, second - sets);
  text.replace(sets, end - sets, collide_set + collide_set);
  const std::string none = (tmp_.path() / "none.json").string();
  r = Plan(tmp_.Write("neither.yaml", text), none);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("all 2 goals are invalid"));
  EXPECT_FALSE(std::filesystem::exists(none));
}

TEST_F(MoveItRequestTest, AProblemFileNamesARequestAndVerifiesAgainstItsGoalSets) {
  // The two-goal request through a problem file: planned to the free set, and verify --problem
  // takes either set as the goal (the first is in collision).
  const std::string problem = tmp_.Write(
      "p.json", "{\"scene\": \"" + scene_path_ + "\", \"request\": \"" + kTwoGoals + "\"}");
  const std::string out = (tmp_.path() / "t.json").string();
  auto r = RunCli({"plan", "--problem", problem, "--time-limit", kNoClock, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto scene = Scene::Load(scene_path_);
  const Problem p = LoadProblem(problem);
  ASSERT_EQ(p.more_goals.size(), 1u);
  EXPECT_EQ(LoadTrajectory(out, *scene).back(), p.more_goals[0]);
  EXPECT_EQ(LoadTrajectory(out, *scene).front(), p.start);
  r = RunCli({"verify", "--scene", scene_path_, "--problem", problem, out});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  // A start beside the request is refused, naming both.
  const std::string both =
      tmp_.Write("both.json", "{\"scene\": \"" + scene_path_ + "\", \"request\": \"" + kTwoGoals +
                                  "\", \"start\": [0, 0, 0, 0, 0, 0]}");
  r = RunCli({"plan", "--problem", both, "--out", (tmp_.path() / "no.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("field 'start' beside 'request'"));
  EXPECT_FALSE(std::filesystem::exists(tmp_.path() / "no.json"));
}

TEST_F(MoveItRequestTest, AJointGoalBeyondALimitWithinItsToleranceIsPlannedOnTheLimit) {
  const auto scene = Scene::Load(scene_path_);
  std::vector<std::string> notes;
  const Problem p =
      ProblemFromMoveItRequest(ReadMoveItRequest(kLimit), *scene, scene_path_, &notes);
  EXPECT_EQ(p.goal[5], scene->upper()[5]);
  EXPECT_EQ(p.goal[0], -4.799655442984406);  // the others as given
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_THAT(notes[0], HasSubstr("wrist_3_joint = 6.283685307179586 is outside its limit by "
                                  "less than its tolerance: the limit is planned to"));
  const std::string out = (tmp_.path() / "t.json").string();
  auto r = Plan(kLimit, out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(LoadTrajectory(out, *scene).back(), p.goal);
  // Beyond the tolerance: the goal stays outside the limits, bad input.
  std::string text = testing::ReadFile(kLimit);
  const std::string last = "6.2836853071795862, tolerance_above: 0.001, tolerance_below: 0.001";
  ASSERT_NE(text.find(last), std::string::npos);
  text.replace(text.find(last), last.size(),
               "6.2836853071795862, tolerance_above: 0.001, tolerance_below: 0.0001");
  const std::string none = (tmp_.path() / "none.json").string();
  r = Plan(tmp_.Write("beyond.yaml", text), none);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("wrist_3_joint"));
  EXPECT_FALSE(std::filesystem::exists(none));
}

TEST_F(MoveItRequestTest, BadRequestsAreExit2NamingTheFileAndKey) {
  const std::string start =
      "start_state:\n  joint_state:\n    name: [shoulder_pan_joint, shoulder_lift_joint, "
      "elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]\n    position: [-2.6, -1.4, 1.3, "
      "-1.5, -1.6, 0]\n";
  const std::string joints =
      "    joint_constraints:\n"
      "      - {joint_name: shoulder_pan_joint, position: -4.8, tolerance_above: 0.001, "
      "tolerance_below: 0.001}\n"
      "      - {joint_name: shoulder_lift_joint, position: -1.4}\n"
      "      - {joint_name: elbow_joint, position: 1.3}\n"
      "      - {joint_name: wrist_1_joint, position: -1.5}\n"
      "      - {joint_name: wrist_2_joint, position: -1.6}\n"
      "      - {joint_name: wrist_3_joint, position: 0}\n";
  const std::string position =
      "    position_constraints:\n      - link_name: wrist_3_link\n        constraint_region:\n"
      "          primitives: [{type: sphere, dimensions: [0.01]}]\n"
      "          primitive_poses: [{position: [0.4, -0.4, 0.3], orientation: [0, 0, 0, 1]}]\n";
  const std::string orientation =
      "    orientation_constraints:\n      - link_name: wrist_3_link\n"
      "        orientation: [0, 1, 0, 0]\n";
  auto with = [&](std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  };
  const std::string good = start + "goal_constraints:\n  - name: g\n" + joints;
  const std::string pose = start + "goal_constraints:\n  - name: g\n" + position + orientation;
  struct Case {
    std::string name, text, key, what;
  };
  const std::vector<Case> cases = {
      {"unknown_joint", with(good, "elbow_joint, position", "elbow_jiont, position"),
       "goal_constraints[0].joint_constraints[2].joint_name", "'elbow_jiont' is not a joint"},
      {"visibility", good + "    visibility_constraints:\n      - {target_radius: 0.1}\n",
       "goal_constraints[0].visibility_constraints", "visibility constraints are not supported"},
      {"negative_tolerance", with(good, "tolerance_below: 0.001", "tolerance_below: -0.001"),
       "goal_constraints[0].joint_constraints[0].tolerance_below", "not negative"},
      {"quaternion", with(pose, "orientation: [0, 1, 0, 0]", "orientation: [0, 1, 0.1, 0]"),
       "goal_constraints[0].orientation_constraints[0].orientation", "a quaternion of norm"},
      {"position_alone", start + "goal_constraints:\n  - name: g\n" + position,
       "goal_constraints[0]", "1 position and 0 orientation constraints"},
      {"no_goal", start, "goal_constraints", "expected a list of goal constraint sets"},
  };
  const std::string out = (tmp_.path() / "t.json").string();
  for (const Case& c : cases) {
    const std::string file = tmp_.Write(c.name + ".yaml", c.text);
    const auto r = Plan(file, out);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(file + ": " + c.key)) << c.name;
    EXPECT_THAT(r.err, HasSubstr(c.what)) << c.name;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.name;
  }
  // A planning scene is not a request.
  const auto r = Plan(kCell, out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(kCell + ": not a motion plan request"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace urplan
