// urplan send against a fake controller that plays the program (tests/fake_controller.h): what
// the controller did decides the exit status; --follow stops a program that leaves its certified
// tube at the first sample beyond it; the version and TCP checks refuse before anything is sent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "src/app/send.h"
#include "src/core/pose.h"
#include "src/io/task_program.h"
#include "src/io/urscript.h"
#include "src/kinematics/kinematics.h"
#include "src/model/scene.h"
#include "src/platform/atomic_file.h"
#include "tests/fake_controller.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::FakeController;
using testing::FakeControllerOptions;
using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;
using Fault = FakeControllerOptions::Fault;

// The arm alone, on a short move at 0.05 rad/s: room around it for the follow tube the tests
// certify (a 1 s silence and 0.5 s stop deadlines, so that a busy machine is never taken for a
// lost sight nor a slow dashboard for a dead one, sweep 0.1 rad at that speed).
const std::string kScene = SourcePath("mjcf/ur5.xml");

class SendFollow : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    const std::string t = (dir_->path() / "t.json").string();
    auto r = RunCli({"plan", "--scene", kScene, "--start", "-150,-80,75,-85,-90,0", "--goal",
                     "-170,-80,75,-85,-90,0", "--deg", "--seed", "3", "--out", t});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    program_ = (dir_->path() / "p.script").string();
    r = RunCli({"export", "--scene", kScene, t, "--out", program_, "--v", "0.05", "--follow-tube",
                "0.01", "--follow-silence", "1", "--stop-deadline", "0.5"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }

  // A controller at the program's start with the model's TCP there.
  FakeControllerOptions AtStart() const {
    FakeControllerOptions o;
    const ScriptMotion m = MotionOf(LoadUrScript(program_), program_);
    o.q = m.path.front();
    const auto scene = Scene::Load(kScene);
    Kinematics kinematics(scene);
    o.tcp = ToPendant(scene->base_pose().Inverse() * kinematics.FramePose(o.q, scene->tcp()));
    return o;
  }
  testing::CliResult Send(const FakeController& c, std::vector<std::string> extra = {},
                          const std::string& silence = "1") {
    std::vector<std::string> args = {"send", program_, "--host", "127.0.0.1", "--port",
                                     std::to_string(c.secondary_port()), "--rtde-port",
                                     std::to_string(c.rtde_port()), "--dashboard-port",
                                     std::to_string(c.dashboard_port()),
                                     // Room for a busy machine: every time below is the fake's.
                                     "--timeout", "20", "--follow-silence", silence};
    if (c.robot_api_port() > 0) {
      args.insert(args.end(), {"--robot-api-port", std::to_string(c.robot_api_port())});
    }
    args.insert(args.end(), extra.begin(), extra.end());
    return RunCli(args);
  }
  static std::string Log() { return (dir_->path() / "run.json").string(); }

  static testing::TempDir* dir_;
  static std::string program_;
};
testing::TempDir* SendFollow::dir_ = nullptr;
std::string SendFollow::program_;

TEST_F(SendFollow, ARunToItsEndIsExitZeroWithItsStatesAndLog) {
  FakeController c(AtStart());
  std::filesystem::remove(Log());
  const auto r = Send(c, {"--scene", kScene, "--follow", "--log", Log()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["run"]["completed"], true);
  EXPECT_TRUE(doc["run"]["failure"].is_null());
  // Stopped, playing, stopped: the states seen, with their controller times.
  std::vector<std::string> states;
  for (const auto& s : doc["run"]["states"]) states.push_back(s["runtime_state"]);
  EXPECT_EQ(states, (std::vector<std::string>{"stopped", "playing", "stopped"}));
  // The fake plays the planned timing: the run lasts as long as the program's plan says.
  EXPECT_NEAR(doc["run"]["duration_s"].get<double>(),
              doc["run"]["planned_duration_s"].get<double>(), 0.05);
  EXPECT_LT(doc["run"]["follow"]["max_distance"].get<double>(), 1e-9);
  EXPECT_GT(doc["run"]["follow"]["samples"].get<int>(), 2000);  // 125 Hz over ~18 s
  EXPECT_TRUE(doc["tcp_check"]["position_offset_m"].get<double>() < 1e-9);
  EXPECT_EQ(doc["remote_control"], "true");
  EXPECT_EQ(c.programs().size(), 1u);
  EXPECT_EQ(c.dashboard_commands(), (std::vector<std::string>{"is in remote control"}));
  // The log reads back: samples in time order, the arm on the path throughout.
  const RunLog run = LoadRunLog(Log());
  EXPECT_TRUE(run.completed);
  EXPECT_EQ(run.tube, 0.01);
  const std::vector<RunSample>& log = run.samples;
  EXPECT_EQ(log.size(), doc["run"]["follow"]["samples"].get<std::size_t>());
  for (const RunSample& s : log) EXPECT_LE(s.distance, 1e-9);
  const auto raw = nlohmann::json::parse(std::ifstream(Log()));
  EXPECT_EQ(raw["format"], "urplan-run-log");
  EXPECT_EQ(raw["completed"], true);
}

TEST_F(SendFollow, WhatTheControllerDidIsExitOneWithItsText) {
  struct Case {
    const char* name;
    Fault fault;
    int line;
    double at;
    std::string message;
  };
  const ScriptMotion m = MotionOf(LoadUrScript(program_), program_);
  const int third = m.lines.at(2);
  const std::vector<Case> cases = {
      {"compile error", Fault::kCompileError, 0, 0,
       "the controller could not compile the program: compile error at line 3, column 5: "
       "compile_error_name_not_found:movej"},
      {"runtime exception", Fault::kRuntimeException, third, 0,
       "the program stopped on a runtime exception: runtime exception at line " +
           std::to_string(third) + ", column 3"},
      // Its message comes after RTDE reports the program stopped: still named.
      {"late exception", Fault::kLateException, third, 0,
       "the program stopped on a runtime exception: runtime exception at line " +
           std::to_string(third) + ", column 3"},
      {"protective stop", Fault::kProtectiveStop, 0, 1.0, "the robot entered protective stop"},
      {"never starts", Fault::kNeverStarts, 0, 0, "the program did not start within 2 s"},
  };
  for (const Case& k : cases) {
    FakeControllerOptions o = AtStart();
    o.fault = k.fault;
    o.line = k.line;
    o.at = k.at;
    FakeController c(o);
    std::filesystem::remove(Log());
    const auto r = Send(c, {"--start-timeout", "2", "--follow", "--log", Log()});
    EXPECT_EQ(r.exit_code, 1) << k.name << ": " << r.err;
    // The log holds the failed run: what stopped it, and the samples up to then (none when it
    // failed before the first, as a compile error may).
    const RunLog log = LoadRunLog(Log());
    EXPECT_FALSE(log.completed) << k.name;
    EXPECT_THAT(log.failure, HasSubstr(k.message)) << k.name;
    EXPECT_THAT(r.err, HasSubstr(k.message)) << k.name;
    const auto doc = nlohmann::json::parse(r.out);
    EXPECT_EQ(doc["run"]["completed"], false) << k.name;
    EXPECT_THAT(doc["run"]["failure"].get<std::string>(), HasSubstr(k.message)) << k.name;
    // One program. A program the controller stopped itself gets no stop command; one that may
    // still run (a protective stop pauses it; one that has not started may start) is stopped,
    // and the stop confirmed.
    EXPECT_EQ(c.programs().size(), 1u) << k.name;
    const bool stopped = k.fault == Fault::kProtectiveStop || k.fault == Fault::kNeverStarts;
    EXPECT_EQ(c.dashboard_commands().size(), stopped ? 2u : 1u) << k.name;
    if (stopped) {
      EXPECT_EQ(c.dashboard_commands().back(), "stop") << k.name;
      EXPECT_THAT(r.err, HasSubstr("stopped by dashboard stop, confirmed")) << k.name;
      EXPECT_EQ(doc["run"]["follow"]["stop_confirmed"], true) << k.name;
    }
  }
}

// "is in remote control" came with 5.6: before it, "could not understand" is no answer (a note,
// and the program is sent); from it, an answer other than true or false is a refusal.
TEST_F(SendFollow, TheRemoteControlAnswerIsJudgedByTheSoftware) {
  for (const bool old : {true, false}) {
    FakeControllerOptions o = AtStart();
    o.version = old ? std::array<std::uint32_t, 4>{5, 4, 3, 1} : o.version;
    o.remote_reply = "could not understand: 'is in remote control'";
    FakeController c(o);
    const auto r = Send(
        c, old ? std::vector<std::string>{"--allow-old-controller"} : std::vector<std::string>{});
    if (old) {
      EXPECT_EQ(r.exit_code, 0) << r.err;
      EXPECT_THAT(r.err, HasSubstr("software 5.4.3 cannot say whether the robot is in remote "
                                   "control"));
      EXPECT_EQ(c.programs().size(), 1u);
    } else {
      EXPECT_EQ(r.exit_code, 1) << r.err;
      EXPECT_THAT(r.err, HasSubstr("neither true nor false (software 5.11.3 has the command): "
                                   "remote control unknown; nothing sent"));
      EXPECT_TRUE(c.programs().empty());
    }
  }
}

// Losing sight of the run is a stop: RTDE silent or malformed, a fault report. The stop is
// confirmed over RTDE (exit 1), or said loudly not to be (exit 4). A developer-level report is
// logged, not a fault.
TEST_F(SendFollow, LosingSightIsAStopThatIsConfirmedOrSaidNotToBe) {
  struct Case {
    const char* name;
    std::function<void(FakeControllerOptions&)> set;
    int exit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"silent", [](FakeControllerOptions& o) { o.fault = Fault::kSilent; }, 4,
       "lost sight of the run: no reply from 127.0.0.1:"},
      {"malformed", [](FakeControllerOptions& o) { o.fault = Fault::kMalformed; }, 1,
       "stopped by dashboard stop, confirmed"},
      {"fault report", [](FakeControllerOptions& o) { o.fault = Fault::kFaultReport; }, 1,
       "the controller reported error C209A0 (fault): a reported condition; stopped by dashboard "
       "stop, confirmed"},
      {"a stop that does not stop",
       [](FakeControllerOptions& o) {
         o.fault = Fault::kDrift;
         o.ignore_stop = true;
       },
       4, "stopped by dashboard stop, NOT CONFIRMED (the program is playing, the arm moves at"},
  };
  for (const Case& k : cases) {
    FakeControllerOptions o = AtStart();
    o.at = 1.0;
    k.set(o);
    FakeController c(o);
    const auto r = Send(c, {"--follow"}, "0.3");
    EXPECT_EQ(r.exit_code, k.exit) << k.name << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(k.message)) << k.name;
    if (k.exit == 4) {
      EXPECT_THAT(r.err, HasSubstr("NOT CONFIRMED (")) << k.name;
      EXPECT_THAT(r.err, HasSubstr("THE STOP WAS NOT CONFIRMED")) << k.name;
    }
    if (o.fault == Fault::kSilent) {
      EXPECT_THAT(r.err, HasSubstr("within 0.3 s (--follow-silence), waiting for a data package"))
          << k.name;
    }
    ASSERT_FALSE(c.dashboard_commands().empty()) << k.name;
    EXPECT_EQ(c.dashboard_commands().back(), "stop") << k.name;
  }
  // A developer-level warning (130) is logged and the run goes on to its end.
  FakeControllerOptions o = AtStart();
  o.fault = Fault::kFaultReport;
  o.level = 130;
  o.at = 1.0;
  FakeController c(o);
  const auto r = Send(c, {"--follow"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_THAT(doc["run"]["messages"].dump(),
              HasSubstr("(developer warning): a reported condition"));
  EXPECT_EQ(c.dashboard_commands(), (std::vector<std::string>{"is in remote control"}));
}

TEST_F(SendFollow, ADriftIsStoppedAtTheFirstSampleOutsideTheTube) {
  for (const bool dashboard : {true, false}) {
    FakeControllerOptions o = AtStart();
    o.fault = Fault::kDrift;
    o.at = 2.0;
    o.joint = 1;
    o.rate = 0.2;  // rad/s: 1.6 mrad a sample at 125 Hz
    o.dashboard = dashboard;
    FakeController c(o);
    std::filesystem::remove(Log());
    const auto r = Send(c, {"--follow", "--log", Log()});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("the arm left the certified path: joint 2 (shoulder) is "));
    EXPECT_THAT(r.err, HasSubstr("the tube is 0.01 rad; stopped by " +
                                 std::string(dashboard ? "dashboard stop" : "stopj program")));
    // Stopped at the first sample beyond the tube: every sample before it is inside (the
    // samples read after the stop, until the arm stood still, follow it, marked).
    std::vector<RunSample> log = LoadRunLog(Log()).samples;
    ASSERT_FALSE(log.empty());
    EXPECT_TRUE(log.back().stopping);
    while (!log.empty() && log.back().stopping) log.pop_back();
    ASSERT_GE(log.size(), 2u);
    EXPECT_GT(log.back().distance, 0.01);
    EXPECT_LE(log[log.size() - 2].distance, 0.01);
    EXPECT_EQ(log.back().joint, 1);
    EXPECT_NEAR(log.back().t - log[log.size() - 2].t, 1.0 / 125, 1e-9);
    if (dashboard) {
      EXPECT_EQ(c.dashboard_commands().back(), "stop");
      EXPECT_EQ(c.programs().size(), 1u);  // nothing more on the secondary interface
    } else {
      ASSERT_EQ(c.programs().size(), 2u);
      EXPECT_THAT(c.programs()[1], HasSubstr("stopj(4)"));
    }
  }
}

TEST_F(SendFollow, OldSoftwareAnotherTcpAndNoRemoteControlAreRefusedBeforeSending) {
  struct Case {
    const char* name;
    std::function<void(FakeControllerOptions&)> set;
    std::vector<std::string> extra;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"old e-Series",
       [](FakeControllerOptions& o) {
         o.version = {5, 8, 0, 1};
       },
       {},
       "the controller runs software 5.8.0.1: the start guard's str_cat, norm(float) and "
       "popup(..., blocking=True) are confirmed on CB3 >= 3.14.3, e-Series >= 5.9.4 and "
       "PolyScope X >= 10.7, not on it"},
      {"old CB3",
       [](FakeControllerOptions& o) {
         o.version = {3, 14, 2, 9};
       },
       {},
       "software 3.14.2.9"},
      {"another TCP",
       [](FakeControllerOptions& o) { o.tcp[2] += 0.005; },
       {"--scene", kScene},
       "the robot's TCP is not the model's TCP 'tcp': at the arm's joints they differ in position "
       "by 5.00 mm (tolerance 2.00 mm)"},
      {"another TCP orientation",
       [](FakeControllerOptions& o) { o.tcp[3] += 0.05; },
       {"--scene", kScene},
       "orientation by 0.0"},
      {"not in remote control",
       [](FakeControllerOptions& o) { o.remote_control = false; },
       {},
       "the robot is not in remote control"},
  };
  for (const Case& k : cases) {
    FakeControllerOptions o = AtStart();
    k.set(o);
    FakeController c(o);
    const auto r = Send(c, k.extra);
    EXPECT_EQ(r.exit_code, 1) << k.name << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(k.message)) << k.name;
    EXPECT_THAT(r.err, HasSubstr("nothing sent")) << k.name;
    EXPECT_TRUE(c.programs().empty()) << k.name;
  }
  // Old software with --allow-old-controller: sent and run, saying so.
  FakeControllerOptions o = AtStart();
  o.version = {3, 10, 0, 1};
  FakeController c(o);
  const auto r = Send(c, {"--allow-old-controller"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("(--allow-old-controller: sent anyway)"));
  // CB3 has no remote control mode: the dashboard is not asked.
  EXPECT_TRUE(c.dashboard_commands().empty());
  // A wider TCP tolerance lets another TCP through.
  FakeControllerOptions off = AtStart();
  off.tcp[2] += 0.005;
  FakeController wide(off);
  EXPECT_EQ(Send(wide, {"--scene", kScene, "--tcp-tolerance", "0.01"}).exit_code, 0);
}

// status: the modes and, with a scene, the TCP check (a report, not a refusal).
TEST_F(SendFollow, StatusSaysTheModesAndComparesTheTcp) {
  FakeControllerOptions o = AtStart();
  FakeController same(o);
  auto r = RunCli({"status", "--host", "127.0.0.1", "--port", std::to_string(same.rtde_port()),
                   "--scene", kScene, "--timeout", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["runtime_state"], "stopped");
  EXPECT_EQ(doc["robot_mode"], "running");
  EXPECT_EQ(doc["safety_mode"], "normal");
  EXPECT_EQ(doc["program_running"], false);
  EXPECT_EQ(doc["tcp_check"]["matches"], true);
  o.tcp[0] += 0.003;
  FakeController other(o);
  r = RunCli({"status", "--host", "127.0.0.1", "--port", std::to_string(other.rtde_port()),
              "--scene", kScene, "--timeout", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["tcp_check"]["matches"], false);
  EXPECT_NEAR(doc["tcp_check"]["position_offset_m"].get<double>(), 0.003, 1e-9);
}

// A stop's sweep: the fake decelerates the arm as stopj does (the leading axis at a), the
// client records the samples until it stands still and measures how far it went from the
// segment it executed, against the radius the program's follow tube certified there.
TEST_F(SendFollow, AStopDeceleratesAndItsSweepIsMeasuredAgainstTheCertifiedRadius) {
  for (const bool dashboard : {true, false}) {
    FakeControllerOptions o = AtStart();
    o.fault = Fault::kDrift;
    o.at = 2.0;
    o.joint = 1;
    o.rate = 0.04;  // rad/s: slower than the program's 0.05, inside what the certificate assumes
    o.dashboard = dashboard;
    // At the controller's pace, so that the stop finds the arm moving: a fake that streams
    // ahead could reach the program's end before the stop arrives (seen under a loaded ctest).
    o.paced = true;
    FakeController c(o);
    std::filesystem::remove(Log());
    const auto r = Send(c, {"--follow", "--log", Log()});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(", confirmed")) << r.err;
    // The fake's stop: from the speed it had, at stopj's 4 rad/s^2, v^2 / (2 a) and v / a (to
    // the sample period it steps in).
    const std::vector<testing::FakeStop> stops = c.stops();
    ASSERT_EQ(stops.size(), 1u);
    EXPECT_EQ(stops[0].by, dashboard ? "dashboard" : "stopj");
    EXPECT_EQ(stops[0].decel, 4.0);
    EXPECT_GE(stops[0].speed, 0.04 - 1e-9);  // the drift, and the base where it still moves
    EXPECT_LE(stops[0].speed, 0.05 + 1e-9);
    EXPECT_NEAR(stops[0].travel, stops[0].speed * stops[0].speed / 8, 1e-9);
    EXPECT_NEAR(stops[0].duration, stops[0].speed / 4, 1.0 / 125);
    // The samples after the stop are in the log, marked, the last standing still.
    const auto doc = nlohmann::json::parse(r.out);
    const auto& stop = doc["run"]["follow"]["stop"];
    EXPECT_EQ(stop["confirmed"], true);
    EXPECT_NEAR(stop["certified_radius"].get<double>(), 0.01 + 0.05 * 2.0 + 0.05 * 0.05 / 8, 1e-12);
    EXPECT_EQ(doc["run"]["follow"]["follow_tube"]["silence"], 1.0);
    const std::vector<RunSample> log = LoadRunLog(Log()).samples;
    ASSERT_GE(log.size(), 3u);
    EXPECT_TRUE(log.back().stopping);
    EXPECT_LE((log.back().actual_q - log[log.size() - 2].actual_q).cwiseAbs().maxCoeff(),
              kStoppedSpeed / 125);
    double farthest = 0.0;
    for (const RunSample& s : log) farthest = std::max(farthest, s.distance);
    EXPECT_DOUBLE_EQ(stop["travel"].get<double>(), farthest);
    EXPECT_GT(farthest, 0.01);
  }
}

// The same against a fake that keeps the controller's own pace (a sample every 8 ms of wall
// time), so that the client's reaction is a real one: what the stop swept beyond the tube is
// printed (the figures the closing note reports); the verdicts are the confirmation and the
// fake's deceleration, neither of which depends on how fast this machine is.
TEST_F(SendFollow, AStopAtTheControllersPaceIsConfirmedAndItsSweepReported) {
  FakeControllerOptions o = AtStart();
  o.fault = Fault::kDrift;
  o.at = 1.0;
  o.joint = 1;
  o.rate = 0.04;
  o.paced = true;
  FakeController c(o);
  const auto r = Send(c, {"--follow"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  const auto& stop = doc["run"]["follow"]["stop"];
  EXPECT_EQ(stop["confirmed"], true);
  ASSERT_EQ(c.stops().size(), 1u);
  const testing::FakeStop s = c.stops()[0];  // a copy: stops() returns a new vector
  EXPECT_NEAR(s.travel, s.speed * s.speed / 8, 1e-9);
  std::printf(
      "paced stop: command %.4f s, swept %.5f rad from the segment (tube 0.01, "
      "certified %.5f), the fake's deceleration %.6f rad over %.3f s from %.4f rad/s\n",
      stop["command_s"].get<double>(), stop["travel"].get<double>(),
      stop["certified_radius"].get<double>(), s.travel, s.duration, s.speed);
}

// --follow needs a program whose stop is certified, and a run within what it certified.
TEST_F(SendFollow, AFollowOutsideTheCertifiedTubeIsExitTwo) {
  FakeController c(AtStart());
  const std::string t = (dir_->path() / "t.json").string();
  const std::string plain = (dir_->path() / "plain.script").string();
  ASSERT_EQ(RunCli({"export", "--scene", kScene, t, "--out", plain, "--v", "0.05"}).exit_code, 0);
  auto r = RunCli({"send", plain, "--host", "127.0.0.1", "--follow"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--follow needs a program whose stop is certified: export it with "
                               "--follow-tube"));
  r = Send(c, {"--follow", "--tube", "0.02"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--tube 0.02 rad is more than"));
  EXPECT_THAT(r.err, HasSubstr("was certified with (0.01 rad)"));
  r = Send(c, {"--follow"}, "3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--follow-silence 3 s is more than"));
  r = Send(c, {"--follow", "--stop-deadline", "0.8"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--stop-deadline 0.8 s is more than"));
  r = Send(c, {"--follow", "--tube", "0.00005"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("at least 0.0001 rad (the servo's tracking error at rest"));
  EXPECT_TRUE(c.programs().empty());
  // An edited follow_tube line breaks the stamp: refused as any edit is.
  std::string text = ReadFileBytes(program_);
  const std::size_t at = text.find("silence=1 ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "silence=9 ");
  const std::string edited = dir_->Write("edited.script", text);
  r = RunCli({"send", edited, "--host", "127.0.0.1", "--follow"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("was edited after export"));
}

// A task program sets its payload with set_target_payload (e-Series 5.10 on): refused before
// sending to older software, sent to 5.10.
TEST_F(SendFollow, ATaskProgramsPayloadNeedsSoftwareThatSetsIt) {
  const std::string result = (dir_->path() / "task.json").string();
  const std::string task = (dir_->path() / "task.script").string();
  ASSERT_EQ(
      RunCli({"task", "plan", SourcePath("mjcf/tasks/pick_place.json"), "--out", result}).exit_code,
      0);
  ASSERT_EQ(RunCli({"task", "export", result, "--out", task}).exit_code, 0);
  FakeControllerOptions o;
  double tolerance = 0;
  o.q = TaskMotionOf(LoadUrScript(task), task, &tolerance).start;  // the arm at its start
  for (const auto& [version, sent] : std::vector<std::pair<std::array<std::uint32_t, 4>, bool>>{
           {{5, 9, 4, 1}, false}, {{5, 10, 0, 1}, true}}) {
    o.version = version;
    FakeController c(o);
    const auto r =
        RunCli({"send", task, "--host", "127.0.0.1", "--port", std::to_string(c.secondary_port()),
                "--rtde-port", std::to_string(c.rtde_port()), "--dashboard-port",
                std::to_string(c.dashboard_port()), "--no-wait"});
    if (sent) {
      EXPECT_EQ(r.exit_code, 0) << r.err;
      ASSERT_EQ(c.programs().size(), 1u);
      EXPECT_THAT(c.programs()[0], HasSubstr("set_target_payload(urplan_tool_mass + ("));
    } else {
      EXPECT_EQ(r.exit_code, 1) << r.err;
      EXPECT_THAT(r.err, HasSubstr("which came with e-Series 5.10, and the controller runs "
                                   "software 5.9.4.1; nothing sent"));
      EXPECT_TRUE(c.programs().empty());
    }
  }
}

// PolyScope X has no dashboard server: remote control and the stop go through its Robot API
// where the software has them (the control mode from 10.12, the stop from 10.11); before, the
// remote control is not checked (a note) and only a stopj program stops a followed run.
TEST_F(SendFollow, PolyScopeXIsAskedAndStoppedThroughItsRobotApi) {
  struct Case {
    std::array<std::uint32_t, 4> version;
    std::string mode;
    int exit;
    std::string said, stopped_by;
  };
  const std::vector<Case> cases = {
      {{10, 12, 0, 1}, "REMOTE", 1, "", "Robot API stop"},
      {{10, 12, 0, 1},
       "LOCAL",
       1,
       "the robot is not in remote control (PolyScope X's Robot API says 'LOCAL')",
       ""},
      {{10, 11, 0, 1},
       "REMOTE",
       1,
       "PolyScope X 10.11.0 cannot say whether the robot is in remote control",
       "Robot API stop"},
      {{10, 8, 0, 1},
       "REMOTE",
       1,
       "has no dashboard server and no Robot API stop (from 10.11): only a stopj program",
       "stopj program (PolyScope X 10.8 has no Robot API stop"},
  };
  for (const Case& k : cases) {
    FakeControllerOptions o = AtStart();
    o.version = k.version;
    o.robot_api = true;
    o.control_mode = k.mode;
    o.fault = Fault::kDrift;
    o.at = 1.0;
    FakeController c(o);
    const auto r = Send(c, {"--follow"});
    const std::string name = std::to_string(k.version[1]) + " " + k.mode;
    EXPECT_EQ(r.exit_code, k.exit) << name << ": " << r.err;
    if (!k.said.empty()) {
      EXPECT_THAT(r.err, HasSubstr(k.said)) << name;
    }
    if (k.stopped_by.empty()) {
      EXPECT_TRUE(c.programs().empty()) << name;  // refused before sending
      continue;
    }
    EXPECT_THAT(r.err, HasSubstr("the arm left the certified path")) << name;
    EXPECT_THAT(r.err, HasSubstr("stopped by " + k.stopped_by)) << name;
    EXPECT_THAT(r.err, HasSubstr(", confirmed")) << name;
    const std::vector<std::string> commands = c.dashboard_commands();
    const bool asks = k.version[1] >= 12, stops = k.version[1] >= 11;
    EXPECT_EQ(std::count(commands.begin(), commands.end(), "GET /system/v1/controlmode"),
              asks ? 1 : 0)
        << name;
    EXPECT_EQ(std::count(commands.begin(), commands.end(),
                         "PUT /program/v1/state {\"action\": \"stop\"}"),
              stops ? 1 : 0)
        << name;
    EXPECT_EQ(c.programs().size(), stops ? 1u : 2u) << name;  // the stopj program otherwise
  }
}

TEST_F(SendFollow, BadInputIsExitTwo) {
  FakeController c(AtStart());
  const std::string bare = (dir_->path() / "bare.script").string();
  const std::string t = (dir_->path() / "t.json").string();
  ASSERT_EQ(RunCli({"export", "--scene", kScene, t, "--out", bare, "--bare"}).exit_code, 0);
  auto r = RunCli({"send", bare, "--host", "127.0.0.1", "--follow"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not a def ... end program"));
  for (const char* bad : {"nan", "-1", "0", "inf"}) {
    r = Send(c, {"--tcp-tolerance", bad});
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_THAT(r.err, HasSubstr("--tcp-tolerance")) << bad;
  }
  r = Send(c, {"--no-wait", "--log", Log()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--log records a followed run"));
  r = Send(c, {"--no-wait", "--follow"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--follow watches the run: drop --no-wait"));
  // A log that is not a urplan run log.
  const std::string other = dir_->Write("other.json", "{\"format\": \"urplan-trajectory\"}");
  EXPECT_THROW(
      {
        try {
          LoadRunLog(other);
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("not a urplan run log"));
          throw;
        }
      },
      InputError);
  EXPECT_TRUE(c.programs().empty());
}

}  // namespace
}  // namespace urplan
