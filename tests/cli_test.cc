// End-to-end tests of the urplan command line: outputs, exit statuses and bad-input messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/core/names.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

const std::string kSeedScene = SourcePath("mjcf/scenes/seed_workspace.xml");
const std::string kUr5 = SourcePath("mjcf/ur5.xml");

TEST(Cli, FkPrintsTheTcpPose) {
  const auto r = RunCli({"fk", "--scene", kUr5, "--q", "0,0,0,0,0,0", "--site", "flange"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["site"], "flange");
  EXPECT_NEAR(doc["pos"][0].get<double>(), -0.81725, 1e-12);
  EXPECT_NEAR(doc["pos"][1].get<double>(), -0.19145, 1e-12);
  EXPECT_EQ(doc["quat"].size(), 4u);
}

TEST(Cli, FkDegreesEqualRadians) {
  const auto deg = RunCli({"fk", "--scene", kUr5, "--q", "10,-90,90,0,45,0", "--deg"});
  const auto rad = RunCli({"fk", "--scene", kUr5, "--q",
                           "0.17453292519943295,-1.5707963267948966,1.5707963267948966,0,"
                           "0.7853981633974483,0"});
  ASSERT_EQ(deg.exit_code, 0) << deg.err;
  const auto a = nlohmann::json::parse(deg.out), b = nlohmann::json::parse(rad.out);
  EXPECT_EQ(a["site"], "tcp");
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(a["pos"][i].get<double>(), b["pos"][i].get<double>(), 1e-12);
}

TEST(Cli, CheckProblemReportsStartAndGoal) {
  const auto r = RunCli({"check", "--problem", SourcePath("mjcf/problems/seed.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["valid"].get<bool>());
  for (const char* which : {"start", "goal"}) {
    EXPECT_TRUE(doc[which]["valid"].get<bool>());
    EXPECT_TRUE(doc[which]["within_limits"].get<bool>());
    EXPECT_GT(doc[which]["clearance"].get<double>(), 0.0);
    EXPECT_TRUE(doc[which]["contacts"].empty());
    EXPECT_EQ(doc[which]["tcp"]["pos"].size(), 3u);
  }
}

TEST(Cli, CheckCollisionExitsOneAndNamesThePair) {
  const auto r =
      RunCli({"check", "--scene", kSeedScene, "--q", "-212.5,-80,75,-85,-90,0", "--deg"});
  EXPECT_EQ(r.exit_code, 1);
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_FALSE(doc["valid"].get<bool>());
  EXPECT_LT(doc["clearance"].get<double>(), 0.0);
  bool post = false;
  for (const auto& c : doc["contacts"]) {
    post = post || (c["geom1"] == "obs_post" && c["geom2"] == "forearm_col");
    EXPECT_LT(c["dist"].get<double>(), 0.0);
  }
  EXPECT_TRUE(post) << r.out;
}

TEST(Cli, CheckWorksOnMenagerieWithItsTcp) {
  const std::string path = testing::SharedModel("menagerie_ur5e/scene_capsules.xml");
  URPLAN_REQUIRE_SHARED(path);
  const auto r = RunCli({"check", "--scene", path, "--q", "-90,-90,90,-90,-90,0", "--deg", "--tcp",
                         "attachment_site"});
  EXPECT_LE(r.exit_code, 1) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["tcp"]["site"], "attachment_site");
}

TEST(Cli, HelpListsTheCommands) {
  const auto r = RunCli({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("fk"));
  EXPECT_THAT(r.out, HasSubstr("check"));
  EXPECT_THAT(r.out, HasSubstr("bench"));
  const auto fk = RunCli({"fk", "--help"});
  EXPECT_EQ(fk.exit_code, 0);
  EXPECT_THAT(fk.out, HasSubstr("--site"));
  EXPECT_THAT(fk.out, HasSubstr("Examples"));
}

TEST(Cli, BenchCheckerPrintsFigures) {
  const auto r = RunCli({"bench", "checker", "--scene", kSeedScene, "--configs", "500", "--seconds",
                         "0.06", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_GT(doc["checks_per_s"].get<double>(), 0.0);
  EXPECT_GT(doc["floor_checks_per_s"].get<double>(), 0.0);
  EXPECT_GT(doc["ratio"].get<double>(), 0.0);
  EXPECT_GT(doc["valid_fraction"].get<double>(), 0.0);
  EXPECT_GT(doc["distances_per_s"].get<double>(), 0.0);
  EXPECT_GT(doc["margin_floor_per_s"].get<double>(), 0.0);
}

struct BadInput {
  std::string name;
  std::vector<std::string> args;
  int exit_code;
  std::string message;  // a fragment of stderr
};

void PrintTo(const BadInput& input, std::ostream* os) { *os << input.name; }

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ClearMessageAndExitCode) {
  const BadInput& c = GetParam();
  const auto r = RunCli(c.args);
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  EXPECT_THAT(r.err, HasSubstr(c.message));
}

testing::TempDir& Dir() {
  static testing::TempDir dir;
  return dir;
}

std::vector<BadInput> BadInputs() {
  const std::string broken =
      Dir().Write("broken.xml", "<mujoco>\n<worldbody>\n<geom size=\"1\">\n");
  const std::string bad_json = Dir().Write("bad.json", "{\"scene\": ");
  const std::string five =
      Dir().Write("five.json", "{\"scene\": \"" + kSeedScene +
                                   "\", \"start_deg\": [1,2,3,4,5], \"goal\": [0,0,0,0,0,0]}");
  const std::string both = Dir().Write(
      "both.json",
      "{\"scene\": \"" + kSeedScene +
          "\", \"start\": [0,0,0,0,0,0], \"start_deg\": [0,0,0,0,0,0], \"goal\": [0,0,0,0,0,0]}");
  const std::string goal_limits =
      Dir().Write("limits.json",
                  "{\"scene\": \"" + kSeedScene +
                      "\", \"start_deg\": [-150,-80,75,-85,-90,0], \"goal_deg\": [0,0,200,0,0,0]}");
  const std::string no_scene = Dir().Write("noscene.json", "{\"start\": [0,0,0,0,0,0]}");
  return {
      {"missing_scene_file",
       {"check", "--scene", "/nonexistent/s.xml", "--q", "0,0,0,0,0,0"},
       2,
       "/nonexistent/s.xml: no such file"},
      {"unparsable_scene",
       {"check", "--scene", broken, "--q", "0,0,0,0,0,0"},
       2,
       "XML parse error"},
      {"five_values",
       {"check", "--scene", kSeedScene, "--q", "0,0,0,0,0"},
       2,
       "--q has 5 values; expected 6"},
      {"seven_values",
       {"fk", "--scene", kUr5, "--q", "0,0,0,0,0,0,0"},
       2,
       "--q has 7 values; expected 6"},
      {"nan",
       {"check", "--scene", kSeedScene, "--q", "0,nan,0,0,0,0"},
       2,
       "--q: value 2 is not a finite number"},
      {"inf", {"fk", "--scene", kUr5, "--q", "0,0,inf,0,0,0"}, 2, "value 3 is not a finite number"},
      {"not_a_number",
       {"fk", "--scene", kUr5, "--q", "0,0,x,0,0,0"},
       2,
       "--q: value 3 ('x') is not a number"},
      {"empty_value", {"fk", "--scene", kUr5, "--q", "0,,0,0,0,0"}, 2, "--q: value 2 is empty"},
      {"outside_limits",
       {"check", "--scene", kSeedScene, "--q", "0,-90,200,-90,0,0", "--deg"},
       2,
       "elbow_joint = 200° is outside [-180°, 180°]"},
      {"fk_outside_limits",
       {"fk", "--scene", kUr5, "--q", "7,0,0,0,0,0"},
       2,
       "shoulder_pan_joint = 7 is outside [-6.28319, 6.28319] rad"},
      {"unknown_option",
       {"check", "--scene", kSeedScene, "--q", "0,0,0,0,0,0", "--bogus"},
       2,
       "--bogus"},
      {"unknown_command", {"teleport"}, 2, "teleport"},
      {"no_command", {}, 2, "subcommand"},
      {"q_without_scene", {"check", "--q", "0,0,0,0,0,0"}, 2, "--scene"},
      {"unknown_site",
       {"fk", "--scene", kUr5, "--q", "0,0,0,0,0,0", "--site", "nose"},
       2,
       "no site named 'nose'; sites are: flange, tcp"},
      {"unknown_joint",
       {"fk", "--scene", kUr5, "--q", "0,0,0,0,0,0", "--joints", "a,b,c,d,e,f"},
       2,
       "no joint named 'a'"},
      {"problem_missing",
       {"check", "--problem", "/nonexistent/p.json"},
       2,
       "/nonexistent/p.json: cannot be read"},
      {"problem_bad_json", {"check", "--problem", bad_json}, 2, "not valid JSON"},
      {"problem_five", {"check", "--problem", five}, 2, "field 'start_deg' has 5 values"},
      {"problem_both", {"check", "--problem", both}, 2, "give exactly one of 'start_deg'"},
      {"problem_no_scene", {"check", "--problem", no_scene}, 2, "field 'scene'"},
      {"problem_goal_limits",
       {"check", "--problem", goal_limits},
       2,
       "goal: elbow_joint = 200° is outside [-180°, 180°]"},
      {"plan_five_values",
       {"plan", "--scene", kSeedScene, "--start", "0,0,0,0,0", "--goal", "0,0,0,0,0,0", "--out",
        Dir().path().string() + "/p.json"},
       2,
       "--start has 5 values; expected 6"},
      {"plan_nan_goal",
       {"plan", "--scene", kSeedScene, "--start", "0,0,0,0,0,0", "--goal", "0,0,0,nan,0,0", "--out",
        Dir().path().string() + "/p.json"},
       2,
       "--goal: value 4 is not a finite number"},
      {"plan_goal_outside_limits",
       {"plan", "--problem", goal_limits, "--out", Dir().path().string() + "/p.json"},
       2,
       "goal is outside the joint limits: elbow_joint = 200° is outside [-180°, 180°]"},
      {"plan_without_out", {"plan", "--problem", goal_limits}, 2, "--out is required"},
      {"plan_zero_time",
       {"plan", "--problem", goal_limits, "--time-limit", "0", "--out", "x.json"},
       2,
       "--time-limit"},
      {"plan_setting_of_another_planner",
       {"plan", "--problem", SourcePath("mjcf/problems/seed.json"), "--goal-bias", "0.5", "--out",
        Dir().path().string() + "/p.json"},
       2,
       "--goal-bias: planner 'rrt-connect' has no setting 'goal_bias'; its settings are: "},
      {"plan_zero_step",
       {"plan", "--problem", SourcePath("mjcf/problems/seed.json"), "--step", "0", "--out",
        Dir().path().string() + "/p.json"},
       2,
       "--step: value 0 must be in (0, 10]"},
      {"negative_padding",
       {"check", "--scene", kSeedScene, "--q", "0,0,0,0,0,0", "--padding", "-1"},
       2,
       "--padding"},
  };
}

INSTANTIATE_TEST_SUITE_P(All, CliBadInput, ::testing::ValuesIn(BadInputs()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

TEST(CliPlan, WritesTrajectoryAndCsvAndIsDeterministic) {
  testing::TempDir dir;
  const std::string a = (dir.path() / "a.json").string(), b = (dir.path() / "b.json").string();
  const std::string csv = (dir.path() / "a.csv").string();
  const std::string problem = SourcePath("mjcf/problems/seed.json");
  auto r = RunCli({"plan", "--problem", problem, "--seed", "4", "--out", a, "--csv", csv});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("rrt-connect solved"));
  r = RunCli({"plan", "--problem", problem, "--seed", "4", "--out", b});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream fa(a), fb(b), fc(csv);
  std::stringstream sa, sb, sc;
  sa << fa.rdbuf();
  sb << fb.rdbuf();
  sc << fc.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  const auto doc = nlohmann::json::parse(sa.str());
  EXPECT_EQ(doc["format"], "urplan-trajectory");
  EXPECT_EQ(doc["version"], 1);
  EXPECT_EQ(doc["joint_names"][2], "elbow_joint");
  EXPECT_EQ(doc["planner"]["name"], "rrt-connect");
  EXPECT_EQ(doc["planner"]["seed"], 4);
  EXPECT_EQ(doc["stats"]["status"], "solved");
  const auto& points = doc["points"];
  ASSERT_GE(points.size(), 2u);
  EXPECT_EQ(points[0]["positions"].size(), 6u);
  // Timed with the movej model: starts at 0, rises, ends at the reported duration.
  EXPECT_EQ(points[0]["time_from_start"].get<double>(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) {
    EXPECT_GT(points[i]["time_from_start"].get<double>(),
              points[i - 1]["time_from_start"].get<double>());
  }
  EXPECT_DOUBLE_EQ(points.back()["time_from_start"].get<double>(),
                   doc["timing"]["duration_s"].get<double>());
  // The CSV has one row of six numbers per waypoint.
  int rows = 0;
  std::string line;
  while (std::getline(sc, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 5);
  }
  EXPECT_EQ(rows, static_cast<int>(points.size()));
}

// A setting flag reaches the planner chosen, and the file records that planner's settings alone.
TEST(CliPlan, SettingFlagsGoToThePlannerChosen) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "t.json").string();
  // A goal 1 degree from the start: every planner reaches it at once (no time limit decides).
  const std::vector<std::string> problem = {"--scene",
                                            kSeedScene,
                                            "--deg",
                                            "--start",
                                            "-150,-80,75,-85,-90,0",
                                            "--goal",
                                            "-149,-80,75,-85,-90,0"};
  auto with = [&](std::vector<std::string> args) {
    std::vector<std::string> all = {"plan"};
    all.insert(all.end(), problem.begin(), problem.end());
    all.insert(all.end(), args.begin(), args.end());
    return all;
  };
  auto r = RunCli(with({"--planner", "rrt", "--step", "0.1", "--goal-bias", "0.5", "--out", out}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(doc["planner"]["step"], 0.1);
  EXPECT_EQ(doc["planner"]["goal_bias"], 0.5);
  EXPECT_EQ(doc["planner"]["max_extend_steps"], 10);
  r = RunCli(with({"--step", "0.2", "--out", out}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  doc = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(doc["planner"]["step"], 0.2);
  EXPECT_FALSE(doc["planner"].contains("goal_bias"));
  r = RunCli(with({"--out", out}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  doc = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(doc["planner"]["step"], 0.3);  // rrt-connect's own default
}

// --tcp and --joints apply over a problem's scene options in every command, plan included
// (plan --problem once ignored --tcp).
TEST(CliPlan, ProblemTakesTcpAndJointsFromTheCommandLine) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "t.json").string();
  const std::string problem = SourcePath("mjcf/problems/seed.json");
  for (const char* command : {"plan", "check"}) {
    std::vector<std::string> args = {command, "--problem", problem, "--tcp",
                                     "no_such_body:0,0,0.1"};
    if (std::string(command) == "plan") args.insert(args.end(), {"--out", out});
    auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_THAT(r.err, HasSubstr("TCP 'no_such_body:0,0,0.1': no body named 'no_such_body'"))
        << command;
    args = {command, "--problem", problem, "--joints", "a,b,c,d,e,f"};
    if (std::string(command) == "plan") args.insert(args.end(), {"--out", out});
    r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_THAT(r.err, HasSubstr("'a'")) << command;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  // A TCP that exists is taken: the plan succeeds with it.
  auto r = RunCli({"plan", "--problem", problem, "--tcp", "wrist_3_link:0,0,0.1", "--out", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// One version, CMakeLists.txt's project(), reaches --version.
TEST(Cli, VersionIsTheProjects) {
  const std::string cmake = testing::ReadSource("CMakeLists.txt");
  const auto at = cmake.find("project(urplan VERSION ");
  ASSERT_NE(at, std::string::npos);
  const std::string version = cmake.substr(at + 23, cmake.find(' ', at + 23) - at - 23);
  const auto r = RunCli({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "urplan " + version + "\n");
}

TEST(CliPlan, FailuresWriteNothing) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "t.json").string();
  const std::string wall = SourcePath("tests/data/wall.json");
  auto r = RunCli({"plan", "--problem", wall, "--time-limit", "0.2", "--out", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("no path found within the time limit"));
  EXPECT_FALSE(std::filesystem::exists(out));
  r = RunCli({"plan", "--scene", kSeedScene, "--deg", "--start", "-212.5,-80,75,-85,-90,0",
              "--goal", "0,-90,0,-90,0,0", "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("start is in collision: obs_post"));
  EXPECT_FALSE(std::filesystem::exists(out));
  r = RunCli({"plan", "--problem", SourcePath("mjcf/problems/seed.json"), "--planner", "prm",
              "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown planner 'prm'; planners are: rrt, rrt-connect"));
  r = RunCli({"plan", "--problem", SourcePath("mjcf/problems/seed.json"), "--out",
              "/nonexistent/dir/t.json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("cannot write '/nonexistent/dir/t.json'"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            0);
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

TEST(CliVerify, PlannedPathVerifiesAndTheStraightLineDoesNot) {
  testing::TempDir dir;
  const std::string t = (dir.path() / "t.json").string();
  const std::string problem = SourcePath("mjcf/problems/seed.json");
  ASSERT_EQ(RunCli({"plan", "--problem", problem, "--out", t}).exit_code, 0);
  auto r = RunCli({"verify", "--scene", kSeedScene, t, "--problem", problem});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["verified"].get<bool>());
  EXPECT_GT(doc["min_clearance"].get<double>(), 0.0);
  EXPECT_EQ(doc["min_clearance_at"]["geoms"].size(), 2u);
  EXPECT_GT(doc["checks"].get<int>(), 0);
  EXPECT_GT(doc["duration_s"].get<double>(), 0.0);
  // start -> goal directly: both ends are valid, the middle is not.
  const std::string straight = dir.Write(
      "straight.json",
      R"({"format": "urplan-trajectory", "version": 1, "points": [)"
      R"({"positions": [-2.6179938779914944, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802, -1.5707963267948966, 0]},)"
      R"({"positions": [-4.7996554429844061, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802, -1.5707963267948966, 0]}]})");
  r = RunCli({"verify", "--scene", kSeedScene, straight});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("segment 0"));
  EXPECT_THAT(r.err, HasSubstr("obs_post"));
}

TEST(CliVerify, BadTrajectories) {
  testing::TempDir dir;
  const std::string other = dir.Write(
      "other.json",
      R"({"format": "urplan-trajectory", "version": 1, "joint_names": ["a","b","c","d","e","f"], "points": []})");
  auto r = RunCli({"verify", "--scene", kSeedScene, other});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("are not the scene's arm joints"));
  const std::string five = dir.Write(
      "five.json",
      R"({"format": "urplan-trajectory", "version": 1, "points": [{"positions": [0,0,0,0,0]}]})");
  r = RunCli({"verify", "--scene", kSeedScene, five});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("points[0].positions must be an array of 6 numbers"));
  r = RunCli({"verify", "--scene", kSeedScene, dir.Write("x.json", "not json")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not valid JSON"));
  r = RunCli({"verify", "--scene", kSeedScene, dir.Write("p.script", "def p():\nend\n")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("p.script: the program has no movej"));
  r = RunCli({"verify", "--scene", kSeedScene,
              dir.Write("q.script",
                        "def q():\n  movej([0,0,0,0,0,0])\n  set_digital_out(1, True)\nend\n")});
  EXPECT_EQ(r.exit_code, 2);
  // An output makes it a task program, which `verify` sends to `urplan task verify`.
  EXPECT_THAT(r.err, HasSubstr("q.script:3: a task program"));
  EXPECT_THAT(r.err, HasSubstr("urplan task verify"));
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

TEST(CliBench, VerifyPrintsFigures) {
  const auto r = RunCli({"bench", "verify", "--problem", SourcePath("mjcf/problems/seed.json"),
                         "--runs", "3", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["paths"], 3);
  EXPECT_EQ(doc["verified"], 3);
  EXPECT_GT(doc["median_checks"].get<double>(), 0.0);
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

TEST(CliPlan, JsonAndCsvAreWrittenTogetherOrNotAtAll) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "t.json").string();
  const auto r = RunCli({"plan", "--problem", SourcePath("mjcf/problems/seed.json"), "--out", out,
                         "--csv", "/nonexistent/dir/t.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("cannot write '/nonexistent/dir/t.csv'"));
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            0);
}

TEST(CliVerify, WrongFieldTypesAreBadInput) {
  testing::TempDir dir;
  const auto r = RunCli({"verify", "--scene", kSeedScene, dir.Write("t.json", R"({"format": 5})")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not a urplan trajectory"));
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

// A mistyped command, option or planner: exit 2 naming it, with the nearest name; an unknown
// option is refused before the command's required options are asked for.
TEST(CliNames, AMistypedNameIsRefusedWithTheNearestOne) {
  auto r = testing::RunCli({"plan", "--hlep"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("urplan plan: unknown option '--hlep' (did you mean "
                                          "'--help'?)"));
  EXPECT_THAT(r.err, ::testing::Not(::testing::HasSubstr("required")));
  r = testing::RunCli({"plna"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("unknown command 'plna' (did you mean 'plan'?)"));
  r = testing::RunCli({"plan", "--problem", testing::SourcePath("mjcf/problems/seed.json"), "--out",
                       "/nonexistent/x.json", "--planner", "rrt-conect"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("unknown planner 'rrt-conect' (did you mean "
                                          "'rrt-connect'?)"));
  r = testing::RunCli(
      {"plan", "--problem", testing::SourcePath("mjcf/problems/seed.json"), "--seeds", "3"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("unknown option '--seeds' (did you mean '--seed'?)"));
  // The README's obstacle file exists and builds its scene.
  testing::TempDir dir;
  const std::string lab = (dir.path() / "lab.xml").string();
  r = testing::RunCli({"scene", "new", "--robot", testing::SourcePath("mjcf/ur5.xml"),
                       "--obstacles", testing::SourcePath("mjcf/seed_obstacles.csv"), "--yaw-deg",
                       "22.5", "--out", lab});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // ik --limit: the first N solutions and how many there were.
  r = testing::RunCli({"ik", "--scene", testing::SourcePath("mjcf/scenes/seed_workspace.xml"),
                       "--pose", "p[0.06,-0.567,0.31,0.137,3.139,0]", "--limit", "2"});
  ASSERT_LE(r.exit_code, 1) << r.err;
  const auto ik = nlohmann::json::parse(r.out);
  EXPECT_EQ(ik["solutions"].size(), 2u);
  EXPECT_GT(ik["solutions_total"].get<int>(), 2);
  // One time-limit range for every command.
  for (const char* command : {"plan", "bench"}) {
    EXPECT_THAT(testing::RunCli({command, "--help"}).out, ::testing::HasSubstr("[0.001 - 86400]"))
        << command;
  }
  // Integer settings read as integers in --help.
  const std::string help = testing::RunCli({"plan", "--help"}).out;
  EXPECT_THAT(help, ::testing::ContainsRegex("--max-iterations INT=1000000"));
  EXPECT_THAT(help, ::testing::ContainsRegex("--max-extend-steps INT=10"));
  EXPECT_THAT(help, ::testing::Not(::testing::HasSubstr("--max-iterations FLOAT")));
  EXPECT_THAT(help, ::testing::ContainsRegex("--goal-tolerance FLOAT=0.05"));
  // Degrees without --deg: the hint, in check and in plan; radians out of range get none.
  r = testing::RunCli({"check", "--scene", testing::SourcePath("mjcf/scenes/seed_workspace.xml"),
                       "--q", "0,-90,90,0,45,0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("these look like degrees"));
  EXPECT_THAT(r.err, ::testing::HasSubstr("add --deg"));
  r = testing::RunCli({"check", "--scene", testing::SourcePath("mjcf/scenes/seed_workspace.xml"),
                       "--q", "0,-1,4,0,0,0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("elbow_joint = 4 is outside"));
  EXPECT_THAT(r.err, ::testing::Not(::testing::HasSubstr("degrees")));
  const std::string problem = (dir.path() / "deg.json").string();
  {
    std::ofstream f(problem);
    f << R"({"scene": ")" << testing::SourcePath("mjcf/scenes/seed_workspace.xml")
      << R"(", "start": [-150, -80, 75, -85, -90, 0], "goal": [0, -1, 1, 0, 1, 0]})";
  }
  r = testing::RunCli({"plan", "--problem", problem, "--out", (dir.path() / "t.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("look like degrees"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "t.json"));
  // The distance itself.
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("plna", "plan"), 1u);
  EXPECT_EQ(DidYouMean("prm", {"rrt", "pf"}), "");
  EXPECT_EQ(DidYouMean("zzzzzz", {"plan", "check"}), "");
}

}  // namespace
}  // namespace urplan
