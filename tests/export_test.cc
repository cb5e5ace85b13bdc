// urplan export, verify of a program and send, end to end: what is written is what was verified,
// what cannot be verified is not written, and an edited program is not sent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/io/trajectory_file.h"
#include "src/io/urscript.h"
#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

const std::string kSeedScene = SourcePath("mjcf/scenes/seed_workspace.xml");
const std::string kSeedProblem = SourcePath("mjcf/problems/seed.json");

class Export : public ::testing::Test {
 protected:
  void SetUp() override {
    trajectory_ = (dir_.path() / "t.json").string();
    const auto r = RunCli({"plan", "--problem", kSeedProblem, "--seed", "3", "--out", trajectory_});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::string Out(const std::string& name) const { return (dir_.path() / name).string(); }

  testing::TempDir dir_;
  std::string trajectory_;
};

TEST_F(Export, WritesTheVerifiedProgramThatReadsBackAsTheTrajectory) {
  const std::string out = Out("p.script");
  const auto r = RunCli(
      {"export", "--scene", kSeedScene, trajectory_, "--out", out, "--problem", kSeedProblem});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["verified"].get<bool>());
  const std::string text = testing::ReadFile(out);
  EXPECT_EQ(text.rfind("def urplan_program():\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("# scene: seed_workspace.xml\n"));
  EXPECT_THAT(text, HasSubstr("# scene_identity: " + doc["scene_identity"].get<std::string>()));
  EXPECT_THAT(text, HasSubstr("# scene_file: "));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("# scene_sha256:")));
  EXPECT_THAT(text, HasSubstr("# planner: rrt-connect, seed 3\n"));
  EXPECT_THAT(text, HasSubstr("# min_clearance: "));
  EXPECT_THAT(text, HasSubstr("# movej: a=1 v=1 t=0 r=0; duration "));

  // Export -> parse: the trajectory's waypoints start -> goal, then back, bit for bit.
  const auto scene = Scene::Load(kSeedScene);
  const Path path = LoadTrajectory(trajectory_, *scene);
  const UrProgram program = LoadUrScript(out);
  const ScriptMotion motion = MotionOf(program, out);
  ASSERT_EQ(motion.path.size(), 2 * path.size() - 1);
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_EQ(motion.path[i], path[i]);
    EXPECT_EQ(motion.path[motion.path.size() - 1 - i], path[i]);
  }
  for (const MoveParameters& m : motion.moves) {
    EXPECT_EQ(m.a, 1.0);
    EXPECT_EQ(m.v, 1.0);
    EXPECT_EQ(m.t, 0.0);
    EXPECT_EQ(m.r, 0.0);
  }
  // The start guard first, then the movej and sleep lines.
  ASSERT_EQ(program.steps.size(), 2 * path.size() + 2);
  EXPECT_EQ(program.steps[0].kind, ScriptStep::Kind::kStartGuard);
  EXPECT_EQ(program.steps[0].q, path.front());
  EXPECT_EQ(program.steps[0].tolerance, 0.01);
  ASSERT_TRUE(motion.guard.has_value());
  EXPECT_EQ(motion.guard->start, path.front());
  EXPECT_EQ(program.steps[path.size() + 1].kind, ScriptStep::Kind::kSleep);
  EXPECT_EQ(program.steps[path.size() + 1].seconds, 2.0);
  EXPECT_EQ(program.steps.back().kind, ScriptStep::Kind::kSleep);

  // verify reads the program and verifies the motion it encodes.
  const auto v = RunCli({"verify", "--scene", kSeedScene, out, "--problem", kSeedProblem});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const auto report = nlohmann::json::parse(v.out);
  EXPECT_EQ(report["program"]["stamp"], "valid");
  EXPECT_EQ(report["program"]["scene_identity_matches"], true);
  EXPECT_EQ(report["min_clearance"].get<double>(), doc["min_clearance"].get<double>());
  EXPECT_EQ(report["segments"].get<int>(), static_cast<int>(2 * path.size() - 2));
  EXPECT_NEAR(report["duration_s"].get<double>(), doc["duration_s"].get<double>(), 1e-12);
}

TEST_F(Export, OptionsOneWayBareSleepAndParameters) {
  const std::string one = Out("one.script"), bare = Out("bare.script");
  auto r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", one, "--one-way",
                   "--sleep", "0.5", "--a", "0.8", "--v", "0.6", "--name", "pick_1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const UrProgram p = LoadUrScript(one);
  EXPECT_EQ(p.name, "pick_1");
  EXPECT_EQ(p.steps.back().kind, ScriptStep::Kind::kSleep);
  EXPECT_EQ(p.steps.back().seconds, 0.5);
  EXPECT_EQ(p.steps[0].kind, ScriptStep::Kind::kStartGuard);
  EXPECT_EQ(p.steps[1].move.a, 0.8);
  EXPECT_EQ(p.steps[1].move.v, 0.6);
  EXPECT_EQ(MotionOf(p, one).path.size(), p.steps.size() - 2);  // no return trip

  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", bare, "--bare"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("is bare (--bare): no start guard, header or stamp; its first "
                               "movej goes to the start from wherever the arm is, unchecked"));
  const std::string text = testing::ReadFile(bare);
  EXPECT_EQ(text.rfind("movej([", 0), 0u) << "the report's format starts with a movej";
  EXPECT_EQ(text.find('#'), std::string::npos);
  EXPECT_EQ(text.find("def "), std::string::npos);
  EXPECT_THAT(text, HasSubstr("], a=1, v=1, t=0, r=0)\nsleep(2.0)\nmovej(["));
  EXPECT_EQ(text.substr(text.size() - 11), "sleep(2.0)\n");
  // A bare program carries no stamp: send refuses it.
  r = RunCli({"send", bare, "--host", "127.0.0.1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not a def ... end program"));
}

// Replaces the first occurrence of `from` in `text` (which must hold it).
std::string Edited(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST_F(Export, TheStartGuardComesBeforeAnyMotionAndItsBoxIsCertified) {
  const std::string out = Out("p.script");
  auto r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = testing::ReadFile(out);
  const std::size_t guard = text.find("\n  urplan_start = [");
  const std::size_t actual = text.find("\n  urplan_actual = get_actual_joint_positions()\n");
  const std::size_t popup = text.find("error=True, blocking=True)\n      halt\n");
  ASSERT_NE(guard, std::string::npos);
  ASSERT_NE(actual, std::string::npos);
  ASSERT_NE(popup, std::string::npos);
  EXPECT_LT(guard, actual);
  EXPECT_LT(popup, text.find("movej(")) << "a motion command before the guard";
  EXPECT_THAT(text, HasSubstr("\n  urplan_tolerance = 0.01\n"));
  EXPECT_THAT(text, HasSubstr("popup(str_cat(str_cat(str_cat(\"urplan: the arm is not at the "
                              "verified start: joint \", urplan_joint + 1)"));
  EXPECT_THAT(text, HasSubstr("# start_guard: 0.01 rad: before any motion the program halts"));

  // verify parses the guard and certifies every configuration it lets the arm begin in.
  auto v = RunCli({"verify", "--scene", kSeedScene, out, "--problem", kSeedProblem});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  auto report = nlohmann::json::parse(v.out);
  EXPECT_EQ(report["program"]["start_guard"]["tolerance"].get<double>(), 0.01);
  EXPECT_EQ(report["start_guard"]["certified"], true);
  EXPECT_GT(report["start_guard"]["clearance_bound"].get<double>(), 0.0);
  EXPECT_LT(report["start_guard"]["clearance_bound"].get<double>(),
            report["start_guard"]["start_clearance"].get<double>());
  const double certifiable = report["start_guard"]["certifiable_tolerance"].get<double>();
  EXPECT_GT(certifiable, 0.01);

  // A wider tolerance than the start's clearance certifies is refused, naming what would do.
  const std::string wide = Out("wide.script");
  r = RunCli(
      {"export", "--scene", kSeedScene, trajectory_, "--out", wide, "--start-tolerance", "0.3"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("the start guard lets the arm begin up to 0.3 rad from the start"));
  EXPECT_THAT(r.err, HasSubstr("(export --start-tolerance)"));
  EXPECT_FALSE(std::filesystem::exists(wide));
  r = RunCli(
      {"export", "--scene", kSeedScene, trajectory_, "--out", wide, "--start-tolerance", "0.015"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(testing::ReadFile(wide), HasSubstr("\n  urplan_tolerance = 0.015\n"));
  v = RunCli({"verify", "--scene", kSeedScene, wide});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(nlohmann::json::parse(v.out)["start_guard"]["tolerance"].get<double>(), 0.015);

  // --no-start-guard: said in the header and on stderr, and verify notes it.
  const std::string none = Out("none.script");
  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", none, "--no-start-guard"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("has no start guard (--no-start-guard)"));
  const std::string none_text = testing::ReadFile(none);
  EXPECT_THAT(none_text, HasSubstr("# start_guard: none (export --no-start-guard)"));
  EXPECT_EQ(none_text.find("urplan_start"), std::string::npos);
  v = RunCli({"verify", "--scene", kSeedScene, none});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_THAT(v.err, HasSubstr("the program has no start guard"));
  EXPECT_TRUE(nlohmann::json::parse(v.out)["program"]["start_guard"].is_null());
  EXPECT_FALSE(nlohmann::json::parse(v.out).contains("start_guard"));
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--bare", "--no-start-guard"},
        std::vector<std::string>{"--bare", "--start-tolerance", "0.02"},
        std::vector<std::string>{"--no-start-guard", "--start-tolerance", "0.02"},
        std::vector<std::string>{"--start-tolerance", "0"},
        std::vector<std::string>{"--start-tolerance", "0.6"}}) {
    std::vector<std::string> args = {"export",    "--scene", kSeedScene,
                                     trajectory_, "--out",   Out("bad.script")};
    args.insert(args.end(), bad.begin(), bad.end());
    r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << bad[0] << " " << bad[1];
    EXPECT_FALSE(std::filesystem::exists(Out("bad.script")));
  }

  // Edited guards: the reader does not choke on them, and refuses each with its reason.
  const std::string start_line = text.substr(guard + 1, text.find('\n', guard + 1) - guard - 1);
  const std::string guard_block =
      text.substr(guard + 1, text.find("\n  end\n", guard) + 7 - guard - 1);
  const std::string first_movej = text.substr(
      text.find("  movej("), text.find('\n', text.find("  movej(")) + 1 - text.find("  movej("));
  struct Case {
    const char* name;
    std::string text;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"start", Edited(text, "urplan_start = [-2.6179938779914944", "urplan_start = [-2.6"),
       "the start guard's start is not the first movej's target"},
      {"tolerance line only",
       Edited(text, "urplan_tolerance = 0.01\n", "urplan_tolerance = 0.05\n"),
       "the start guard was edited: expected 'popup("},
      {"tolerance",
       Edited(Edited(text, "urplan_tolerance = 0.01\n", "urplan_tolerance = 0.05\n"),
              "(tolerance 0.01 rad)", "(tolerance 0.05 rad)"),
       "the start guard's tolerance 0.05 rad is not the 0.01 rad its header was exported with"},
      {"popup", Edited(text, "error=True, blocking=True", "error=False, blocking=True"),
       "the start guard was edited: expected 'popup("},
      {"halt", Edited(text, "      halt\n", ""), "the start guard was edited: expected 'halt'"},
      {"removed", Edited(text, guard_block, ""), "the guard was removed"},
      {"after a movej",
       Edited(Edited(text, guard_block, first_movej), first_movej + first_movej,
              first_movej + guard_block),
       "the start guard comes after a movej"},
      {"twice", Edited(text, guard_block, guard_block + guard_block), "a second start guard"},
      {"incomplete", text.substr(0, actual + 1), "the start guard is incomplete"},
      {"outside def", guard_block + first_movej, "a start guard outside 'def NAME():'"},
      {"two header lines",
       Edited(text, "  # start_guard: ", "  # start_guard: none\n  # start_guard: "),
       "the header has more than one start_guard line"},
  };
  for (const Case& c : cases) {
    const std::string path = dir_.Write(std::string("edited_") + c.name + ".script", c.text);
    v = RunCli({"verify", "--scene", kSeedScene, path});
    EXPECT_EQ(v.exit_code, 2) << c.name << ": " << v.err;
    EXPECT_THAT(v.err, HasSubstr(c.message)) << c.name;
  }
  (void)start_line;

  // The first movej, from anywhere in the box, is held to the speed and acceleration limits.
  const std::string fast = dir_.Write(
      "fast.script", Edited(text, first_movej, Edited(first_movej, "a=1, v=1,", "a=100, v=1,")));
  v = RunCli({"verify", "--scene", kSeedScene, fast});
  EXPECT_EQ(v.exit_code, 1) << v.err;
  EXPECT_THAT(v.out, HasSubstr("in the first movej from the start guard's tolerance"));
}

TEST_F(Export, RefusesWhatItCannotVerifyAndWritesNothing) {
  const std::string straight = dir_.Write(
      "straight.json",
      R"({"format": "urplan-trajectory", "version": 1, "points": [)"
      R"({"positions": [-2.6179938779914944, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802, -1.5707963267948966, 0]},)"
      R"({"positions": [-4.7996554429844061, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802, -1.5707963267948966, 0]}]})");
  const std::string out = Out("never.script");
  auto r = RunCli({"export", "--scene", kSeedScene, straight, "--out", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("obs_post"));
  EXPECT_THAT(r.err, HasSubstr("not verified; nothing written"));
  // More clearance than the path has, a speed above the limit, a blend too large: refused.
  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out, "--clearance", "0.05"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("required"));
  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out, "--a", "20"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("above the limit"));
  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out, "--r", "1.5"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("r = 0"));
  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out, "--name", "9lives"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--name '9lives'"));
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
    EXPECT_EQ(entry.path().extension(), ".json") << "left behind: " << entry.path();
  }
}

TEST_F(Export, BlendsAreExportedOnlyWhenCertified) {
  const std::string out = Out("blend.script");
  const auto r =
      RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out, "--r", "0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  const ScriptMotion m = MotionOf(LoadUrScript(out), out);
  int blended = 0;
  for (double b : m.blend) blended += b > 0;
  EXPECT_EQ(doc["blends_certified"].get<int>(), blended);
  EXPECT_EQ(m.blend.front(), 0.0);  // stops at the start, the goal and back at the start
  EXPECT_EQ(m.blend[(m.path.size() - 1) / 2], 0.0);
  EXPECT_EQ(m.blend.back(), 0.0);
}

TEST_F(Export, SendDeliversTheExactBytesAndRefusesAnEditedProgram) {
  const std::string out = Out("p.script");
  ASSERT_EQ(RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out}).exit_code, 0);
  const std::string text = testing::ReadFile(out);
  {
    testing::LoopbackListener controller;
    auto received = controller.Receive();
    const auto r =
        RunCli({"send", out, "--host", "127.0.0.1", "--port", std::to_string(controller.port()),
                "--scene", kSeedScene, "--no-pose-check", "--no-wait"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(received.get().value_or("<no connection>"), text);
    EXPECT_THAT(r.err, HasSubstr("--no-pose-check: the arm's pose, the controller's version and "
                                 "its TCP were not read; the program's start guard still checks "
                                 "the pose"));
    EXPECT_EQ(nlohmann::json::parse(r.out)["bytes"].get<std::size_t>(), text.size());
  }
  // One joint value changed by hand: the stamp no longer matches, nothing is sent.
  std::string edited = text;
  const std::size_t at = edited.find("movej([") + 7;
  ASSERT_EQ(edited.substr(at, 6), "-2.617");
  edited[at + 5] = '8';
  const std::string tampered = dir_.Write("tampered.script", edited);
  {
    testing::LoopbackListener controller;
    const auto r = RunCli({"send", tampered, "--host", "127.0.0.1", "--port",
                           std::to_string(controller.port()), "--timeout", "1"});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_THAT(r.err, HasSubstr("stamp does not match"));
    EXPECT_THAT(r.err, HasSubstr("nothing sent"));
  }
  // Another scene than the one the program was verified in.
  const auto other =
      RunCli({"send", out, "--host", "127.0.0.1", "--scene", SourcePath("mjcf/scenes/shelf.xml")});
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_THAT(other.err, HasSubstr("it was verified in another scene"));
  EXPECT_THAT(other.err, HasSubstr("nothing sent"));
}

TEST_F(Export, SendSaysWhenTheControllerCannotBeReached) {
  const std::string out = Out("p.script");
  ASSERT_EQ(RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out}).exit_code, 0);
  int port;
  {
    testing::LoopbackListener
        closed;  // a port that was free a moment ago, now with nobody listening
    port = closed.port();
  }
  auto r = RunCli({"send", out, "--host", "127.0.0.1", "--port", std::to_string(port),
                   "--no-pose-check", "--no-wait"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("cannot connect to 127.0.0.1:" + std::to_string(port)));
  r = RunCli({"send", out, "--host", "no-such-host.invalid"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("cannot resolve host 'no-such-host.invalid'"));
}

}  // namespace
}  // namespace urplan
