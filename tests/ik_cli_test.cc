// urplan ik, fk's pendant pose, and planning to a pose: outputs, exit statuses, bad input; a pose
// goal on the seed problem planned, verified and exported.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "src/app/ik.h"
#include "src/kinematics/kinematics.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

const std::string kSeedScene = SourcePath("mjcf/scenes/seed_workspace.xml");
const std::string kSeedProblem = SourcePath("mjcf/problems/seed.json");
const std::string kUr5 = SourcePath("mjcf/ur5.xml");

// "p[x,y,z,rx,ry,rz]" with every digit.
std::string PoseText(const nlohmann::json& pose) {
  std::string out = "p[";
  for (std::size_t i = 0; i < pose.size(); ++i) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", pose[i].get<double>());
    out += (i ? "," : "") + std::string(buf);
  }
  return out + "]";
}

// The seed problem's goal as the pendant shows the TCP there.
std::string SeedGoalPose() {
  const auto r = RunCli({"fk", "--problem", kSeedProblem});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return PoseText(nlohmann::json::parse(r.out)["goal"]["pose"]);
}

TEST(CliIk, FkPoseIsTheBaseFramePoseAndIkFindsTheConfiguration) {
  // The seed workspace mounts the arm at 22.5 degrees: the pose is not the world's.
  const auto fk = RunCli({"fk", "--scene", kSeedScene, "--q", "-150,-80,75,-85,-90,0", "--deg"});
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  const auto pose = nlohmann::json::parse(fk.out)["pose"];
  ASSERT_EQ(pose.size(), 6u);
  const auto ik = RunCli({"ik", "--scene", kSeedScene, "--pose", PoseText(pose), "--near",
                          "-150,-80,75,-85,-90,0", "--deg"});
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  const auto doc = nlohmann::json::parse(ik.out);
  EXPECT_EQ(doc["method"], "closed-form");
  EXPECT_EQ(doc["frame"], "base");
  EXPECT_EQ(doc["site"], "tcp");
  const auto& first = doc["solutions"][0];
  EXPECT_TRUE(first["valid"].get<bool>());
  const double expected[6] = {-150, -80, 75, -85, -90, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(first["q_deg"][i].get<double>(), expected[i], 1e-8);
  EXPECT_GT(first["clearance"].get<double>(), 0.0);
  // Valid ones first.
  bool invalid_seen = false;
  for (const auto& s : doc["solutions"]) {
    if (!s["valid"].get<bool>()) invalid_seen = true;
    EXPECT_FALSE(invalid_seen && s["valid"].get<bool>());
    EXPECT_EQ(s["contacts"].empty(), s["valid"].get<bool>());
  }
}

TEST(CliIk, MillimetresAndTheWorldFrame) {
  auto scene = Scene::Load(kSeedScene);
  Kinematics k(scene);
  const JointVector q = (JointVector() << -2.6, -1.4, 1.3, -1.5, -1.57, 0.3).finished();
  const Pose world = k.TcpPose(q);
  const PendantPose base = ToPendant(WorldToBase(*scene, world));
  const PendantPose w = ToPendant(world);
  nlohmann::json mm = {base[0] * 1000, base[1] * 1000, base[2] * 1000, base[3], base[4], base[5]};
  const auto a = RunCli({"ik", "--scene", kSeedScene, "--pose", PoseText(mm), "--mm"});
  const auto b = RunCli({"ik", "--scene", kSeedScene, "--pose",
                         PoseText(nlohmann::json(std::vector<double>(w.begin(), w.end()))),
                         "--frame", "world"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto da = nlohmann::json::parse(a.out), db = nlohmann::json::parse(b.out);
  // The same solutions (their order may differ where distances tie to rounding).
  ASSERT_EQ(da["solutions"].size(), db["solutions"].size());
  for (const auto& sa : da["solutions"]) {
    bool found = false;
    for (const auto& sb : db["solutions"]) {
      double gap = 0;
      for (int j = 0; j < 6; ++j) {
        gap = std::max(gap, std::abs(sa["q"][j].get<double>() - sb["q"][j].get<double>()));
      }
      found = found || (gap < 1e-9 && sa["valid"] == sb["valid"]);
    }
    EXPECT_TRUE(found) << sa["q"].dump();
  }
}

TEST(CliIk, UnreachableAndCollidingPosesExitOneAndSayWhich) {
  const auto far = RunCli({"ik", "--scene", kSeedScene, "--pose", "p[2,0,0.3,0,3.14159,0]"});
  EXPECT_EQ(far.exit_code, 1);
  EXPECT_THAT(far.err, HasSubstr("no solution: out of reach"));
  EXPECT_TRUE(nlohmann::json::parse(far.out)["solutions"].empty());
  // The TCP 5 cm inside the table: every solution collides.
  const auto table = RunCli({"ik", "--scene", kSeedScene, "--pose", "p[0.4,0,-0.05,0,3.14159,0]"});
  EXPECT_EQ(table.exit_code, 1);
  EXPECT_THAT(table.err, HasSubstr("reachable only in collision"));
  const auto doc = nlohmann::json::parse(table.out);
  ASSERT_FALSE(doc["solutions"].empty());
  EXPECT_FALSE(doc["solutions"][0]["valid"].get<bool>());
  EXPECT_FALSE(doc["solutions"][0]["contacts"].empty());
}

TEST(CliIk, AWristSingularPoseIsNamed) {
  const auto fk = RunCli({"fk", "--scene", kUr5, "--q", "0.3,-1.2,1.0,-1.3,0,0.4"});
  const auto pose = nlohmann::json::parse(fk.out)["pose"];
  const auto ik = RunCli({"ik", "--scene", kUr5, "--pose", PoseText(pose)});
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  EXPECT_THAT(ik.err, HasSubstr("wrist singularity"));
  const auto doc = nlohmann::json::parse(ik.out);
  EXPECT_THAT(doc["singular"].dump(), HasSubstr("wrist"));
  for (const auto& s : doc["solutions"]) {
    for (const auto& v : s["q"]) ASSERT_TRUE(v.is_number());  // never NaN (JSON null)
  }
}

TEST(CliIk, NumericSolverOnRequestAndOnArmsWithoutTheUrStructure) {
  const std::string offset = SourcePath("tests/data/offset_arm/offset_arm.xml");
  const auto fk = RunCli({"fk", "--scene", offset, "--q", "0.3,-0.5,0.8,0.2,0.6,0.4"});
  const auto pose = PoseText(nlohmann::json::parse(fk.out)["pose"]);
  const auto r =
      RunCli({"ik", "--scene", offset, "--pose", pose, "--near", "0.3,-0.5,0.8,0.2,0.6,0.4"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["method"], "numeric");
  const double q[6] = {0.3, -0.5, 0.8, 0.2, 0.6, 0.4};
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(doc["solutions"][0]["q"][j].get<double>(), q[j], 1e-8);
  const auto numeric = RunCli({"ik", "--scene", kUr5, "--pose", "p[0.4,0.2,0.3,0,3.1416,0]",
                               "--numeric", "--restarts", "8"});
  ASSERT_EQ(numeric.exit_code, 0) << numeric.err;
  EXPECT_EQ(nlohmann::json::parse(numeric.out)["method"], "numeric");
}

struct BadIk {
  std::string name;
  std::vector<std::string> args;
  std::string message;
};
void PrintTo(const BadIk& b, std::ostream* os) { *os << b.name; }
class CliIkBadInput : public ::testing::TestWithParam<BadIk> {};

TEST_P(CliIkBadInput, ExitTwoWithTheReason) {
  const BadIk& c = GetParam();
  const auto r = RunCli(c.args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(c.message));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

std::vector<BadIk> BadIks() {
  auto ik = [](std::vector<std::string> more) {
    std::vector<std::string> args = {"ik", "--scene", kUr5};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  return {
      {"nan", ik({"--pose", "p[0.4,nan,0.3,0,3.14,0]"}), "--pose: value 2 is not a finite number"},
      {"five", ik({"--pose", "p[0.4,0.2,0.3,0,3.14]"}), "--pose has 5 values; expected 6"},
      {"long_rotation", ik({"--pose", "p[0.4,0.2,0.3,0,70,0]"}), "rad long"},
      {"bracket", ik({"--pose", "p[0.4,0.2,0.3,0,3.14,0"}), "without its ']'"},
      {"unknown_site", ik({"--pose", "p[0.4,0.2,0.3,0,3.14,0]", "--site", "nose"}),
       "the frame 'nose' is neither a site nor a body"},
      {"frame", ik({"--pose", "p[0.4,0.2,0.3,0,3.14,0]", "--frame", "tool"}),
       "--frame 'tool' is not a frame: give base"},
      {"near_five", ik({"--pose", "p[0.4,0.2,0.3,0,3.14,0]", "--near", "0,0,0,0,0"}),
       "--near has 5 values"},
      {"site_not_moved", ik({"--pose", "p[0.4,0.2,0.3,0,3.14,0]", "--site", "wrist_2_link"}),
       "is not moved by the arm joint 'wrist_3_joint'"},
      {"plan_pose_nan",
       {"plan", "--problem", kSeedProblem, "--goal-pose", "p[0,nan,0,0,0,0]", "--out",
        "/tmp/x.json"},
       "--goal-pose: value 2 is not a finite number"},
      {"plan_branch",
       {"plan", "--problem", kSeedProblem, "--goal-pose", "p[0.06,-0.57,0.31,0.14,3.14,0]",
        "--goal-branch", "left", "--out", "/tmp/x.json"},
       "--goal-branch 'left': give nearest or any"},
      {"plan_any_rrt",
       {"plan", "--problem", kSeedProblem, "--goal-pose", "p[0.06,-0.57,0.31,0.14,3.14,0]",
        "--goal-branch", "any", "--planner", "rrt", "--out", "/tmp/x.json"},
       "--goal-branch any: rrt plans to one goal"},
      {"plan_unreachable",
       {"plan", "--problem", kSeedProblem, "--goal-pose", "p[2,0,0.3,0,3.14,0]", "--out",
        "/tmp/x.json"},
       "goal pose: no inverse-kinematics solution: out of reach"},
      {"plan_in_table",
       {"plan", "--problem", kSeedProblem, "--goal-pose", "p[0.4,0,-0.05,0,3.14159,0]", "--out",
        "/tmp/x.json"},
       "goal pose: all 256 inverse-kinematics solutions within the limits collide"},
      {"pose_nan_bare", ik({"--pose", "nan,0,0,0,0,0"}), "--pose: value 1 is not a finite number"},
      {"plan_branch_without_pose",
       {"plan", "--problem", kSeedProblem, "--goal-branch", "any", "--out", "/tmp/x.json"},
       "--goal-branch is for a goal pose"},
      {"plan_scene_without_goal",
       {"plan", "--scene", kSeedScene, "--start", "0,0,0,0,0,0", "--out", "/tmp/x.json"},
       "--scene needs a goal"},
      {"plan_goal_and_pose",
       {"plan", "--scene", kSeedScene, "--start", "0,0,0,0,0,0", "--goal", "0,0,0,0,0,0",
        "--goal-pose", "p[0.4,0,0.3,0,3.14,0]", "--out", "/tmp/x.json"},
       "excludes"},
  };
}

INSTANTIATE_TEST_SUITE_P(All, CliIkBadInput, ::testing::ValuesIn(BadIks()),
                         [](const auto& info) { return info.param.name; });

TEST(CliPlanToPose, SeedGoalPosePlannedVerifiedAndExported) {
  testing::TempDir dir;
  const std::string pose = SeedGoalPose();
  const std::string out = (dir.path() / "pose.json").string();
  const auto plan = RunCli({"plan", "--problem", kSeedProblem, "--goal-pose", pose, "--out", out});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const auto doc = nlohmann::json::parse(testing::ReadFile(out));
  // It ends on the solution nearest the start, which is the seed goal itself.
  const auto& last = doc["points"].back()["positions"];
  const double goal_deg[6] = {-275, -80, 75, -85, -90, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(last[i].get<double>(), DegToRad(goal_deg[i]), 1e-9);
  const auto& g = doc["problem"]["goal_pose"];
  EXPECT_EQ(g["frame"], "base");
  EXPECT_EQ(g["branch"], "nearest");
  EXPECT_EQ(g["method"], "closed-form");
  EXPECT_TRUE(g["solution_branch"].is_number_integer());
  EXPECT_EQ(doc["problem"]["goal"], last);

  // A problem file whose goal is that pose: verify and export hold the path to the pose.
  const std::string problem = dir.Write(
      "pose_problem.json",
      "{\"scene\": \"" + kSeedScene +
          "\", \"start_deg\": [-150, -80, 75, -85, -90, 0], \"goal_pose\": \"" + pose + "\"}");
  const auto verify = RunCli({"verify", out, "--scene", kSeedScene, "--problem", problem});
  EXPECT_EQ(verify.exit_code, 0) << verify.err;
  const std::string script = (dir.path() / "pose.script").string();
  const auto exported =
      RunCli({"export", out, "--scene", kSeedScene, "--problem", problem, "--out", script});
  EXPECT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_TRUE(std::filesystem::exists(script));
  // The same file planned from the problem alone.
  const std::string out2 = (dir.path() / "pose2.json").string();
  const auto plan2 = RunCli({"plan", "--problem", problem, "--out", out2});
  ASSERT_EQ(plan2.exit_code, 0) << plan2.err;
  EXPECT_EQ(nlohmann::json::parse(testing::ReadFile(out2))["points"],
            nlohmann::json::parse(testing::ReadFile(out))["points"]);

  // Another path that ends elsewhere is refused by the pose problem.
  const std::string other = (dir.path() / "other.json").string();
  ASSERT_EQ(RunCli({"plan", "--scene", kSeedScene, "--deg", "--start", "-150,-80,75,-85,-90,0",
                    "--goal", "-150,-80,75,-85,-60,0", "--out", other})
                .exit_code,
            0);
  const auto refused = RunCli({"verify", other, "--scene", kSeedScene, "--problem", problem});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_THAT(refused.err, HasSubstr("does not put tcp at the problem's goal pose"));
}

TEST(CliPlanToPose, AnyBranchAndEveryPlanner) {
  testing::TempDir dir;
  const std::string pose = SeedGoalPose();
  auto scene = Scene::Load(kSeedScene);
  Kinematics k(scene);
  const Pose target = FromPendant(ParsePendantPose(pose, false, "pose"));
  for (const std::vector<std::string>& extra :
       std::vector<std::vector<std::string>>{{"--goal-branch", "any"},
                                             {"--planner", "rrt"},
                                             {"--planner", "pf"},
                                             {"--planner", "ompl:RRTConnect"}}) {
    const std::string out = (dir.path() / "t.json").string();
    std::vector<std::string> args = {"plan", "--problem", kSeedProblem, "--goal-pose",
                                     pose,   "--out",     out};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = RunCli(args);
    if (extra[1] == "ompl:RRTConnect" && r.exit_code == 2 &&
        r.err.find("OMPL") != std::string::npos) {
      continue;  // a build without OMPL
    }
    ASSERT_EQ(r.exit_code, 0) << extra[1] << ": " << r.err;
    const auto doc = nlohmann::json::parse(testing::ReadFile(out));
    JointVector last;
    for (int i = 0; i < 6; ++i) last[i] = doc["points"].back()["positions"][i].get<double>();
    const Pose reached = WorldToBase(*scene, k.TcpPose(last));
    EXPECT_LT((reached.pos - target.pos).norm(), 1e-9) << extra[1];
    EXPECT_LT(RotationDistance(reached.rot, target.rot), 1e-9) << extra[1];
    const auto verify = RunCli({"verify", out, "--scene", kSeedScene});
    EXPECT_EQ(verify.exit_code, 0) << extra[1] << ": " << verify.err;
  }
}

// A model nobody on the team tuned for this: the mesh arm's cell, its problem's goal as a pose.
TEST(CliPlanToPose, TheMeshCellsGoalPose) {
  testing::TempDir dir;
  const std::string problem = SourcePath("tests/data/mesh_arm/mesh_cell_a.json");
  const auto fk = RunCli({"fk", "--problem", problem});
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  const std::string pose = PoseText(nlohmann::json::parse(fk.out)["goal"]["pose"]);
  const std::string out = (dir.path() / "mesh.json").string();
  const auto plan = RunCli({"plan", "--problem", problem, "--goal-pose", pose, "--out", out});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const auto verify =
      RunCli({"verify", out, "--scene", SourcePath("tests/data/mesh_arm/mesh_cell.xml")});
  EXPECT_EQ(verify.exit_code, 0) << verify.err;
}

TEST(CliPlanToPose, ProblemFilesGoalPoseFields) {
  testing::TempDir dir;
  auto write = [&](const std::string& goal_pose) {
    return dir.Write("p.json", "{\"scene\": \"" + kSeedScene +
                                   "\", \"start_deg\": [-150,-80,75,-85,-90,0], \"goal_pose\": " +
                                   goal_pose + "}");
  };
  const std::string out = (dir.path() / "t.json").string();
  // As an object, in millimetres, with the flange as the frame.
  const auto fk = RunCli({"fk", "--problem", kSeedProblem, "--site", "flange"});
  const auto flange = nlohmann::json::parse(fk.out)["goal"]["pose"];
  nlohmann::json mm = flange;
  for (int i = 0; i < 3; ++i) mm[i] = flange[i].get<double>() * 1000;
  const auto r = RunCli({"plan", "--problem",
                         write("{\"pose\": " + mm.dump() +
                               ", \"mm\": true, \"site\": \"flange\", \"branch\": \"any\"}"),
                         "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(testing::ReadFile(out));
  EXPECT_EQ(doc["problem"]["goal_pose"]["site"], "flange");
  EXPECT_EQ(doc["problem"]["goal_pose"]["branch"], "any");
  // The problem's TCP (tcp_site) is the frame its goal pose places, for plan and for verify.
  const std::string with_tcp = dir.Write(
      "tcp.json", "{\"scene\": \"" + kSeedScene +
                      "\", \"tcp_site\": \"flange\", \"start_deg\": [-150,-80,75,-85,-90,0], "
                      "\"goal_pose\": " +
                      flange.dump() + "}");
  const std::string out_tcp = (dir.path() / "tcp_t.json").string();
  const auto planned = RunCli({"plan", "--problem", with_tcp, "--out", out_tcp});
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  const auto verified = RunCli({"verify", out_tcp, "--scene", kSeedScene, "--problem", with_tcp});
  EXPECT_EQ(verified.exit_code, 0) << verified.err;
  // The seed goal puts the flange there; the TCP (0.15 m on) is elsewhere: the default problem
  // frame would refuse it.
  const std::string with_tcp_site = dir.Write(
      "tcp_site.json",
      "{\"scene\": \"" + kSeedScene +
          "\", \"start_deg\": [-150,-80,75,-85,-90,0], \"goal_pose\": " + flange.dump() + "}");
  const auto refused =
      RunCli({"verify", out_tcp, "--scene", kSeedScene, "--problem", with_tcp_site});
  EXPECT_EQ(refused.exit_code, 1) << refused.err;
  const auto bad = [&](const std::string& goal_pose, const std::string& message) {
    const auto b = RunCli({"plan", "--problem", write(goal_pose), "--out", out});
    EXPECT_EQ(b.exit_code, 2) << goal_pose;
    EXPECT_THAT(b.err, HasSubstr(message)) << goal_pose;
  };
  bad("\"p[1,2,3]\"", "field 'goal_pose' has 3 values");
  bad("{\"pose\": [0,0,0,0,0,0], \"units\": \"mm\"}", "unknown field 'units'");
  bad("{\"pose\": [0,0,0,0,0,0], \"frame\": \"tool\"}", "'frame' 'tool' is not a frame");
  bad("{\"pose\": [0,0,0,0,0,0], \"branch\": \"left\"}", "'branch' is 'left'");
  bad("{\"frame\": \"base\"}", "'pose' is missing");
  bad("true", "must be \"p[x, y, z, rx, ry, rz]\", six numbers or an object");
  const std::string both = dir.Write(
      "both.json", "{\"scene\": \"" + kSeedScene +
                       "\", \"start\": [0,0,0,0,0,0], \"goal\": [0,0,0,0,0,0], \"goal_pose\": "
                       "\"p[0,0,0,0,0,0]\"}");
  const auto b = RunCli({"plan", "--problem", both, "--out", out});
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_THAT(b.err, HasSubstr("give one goal"));
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

TEST(CliBenchIk, PrintsFiguresForBothSolvers) {
  const auto r = testing::RunCli({"bench", "ik", "--scene", kSeedScene, "--poses", "200",
                                  "--numeric-poses", "3", "--restarts", "4", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["closed_form"].get<bool>());
  EXPECT_GT(doc["closed_form_us_per_pose"].get<double>(), 0.0);
  EXPECT_GT(doc["solutions_per_pose"].get<double>(), 2.0);
  EXPECT_GT(doc["numeric_solutions_per_pose"].get<double>(), 0.0);
  EXPECT_GT(doc["numeric_ms_per_solution"].get<double>(), 0.0);
  const auto offset =
      testing::RunCli({"bench", "ik", "--scene", SourcePath("tests/data/offset_arm/offset_arm.xml"),
                       "--numeric-poses", "2", "--restarts", "4"});
  ASSERT_EQ(offset.exit_code, 0) << offset.err;
  EXPECT_THAT(offset.out,
              HasSubstr("closed form: not this arm (joints 2, 3 and 4 are not parallel)"));
}

}  // namespace
}  // namespace urplan
