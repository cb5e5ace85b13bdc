// urplan bench --moveit (issue 36): a MotionBenchMaker-style folder (tests/data/moveit_bench/)
// counted solved / valid / total per scenario, each scene compiled once, the same seeds the same
// results; --cpu-time-limit's plumbing and StopCondition::AfterThreadCpu; Ctrl-C keeping what
// finished. No verdict depends on a clock: the CPU-time checks assert only bounds that hold
// whenever the stop happened, and the interrupt is sent after the first progress line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "planners/planner.h"
#include "src/core/stop_condition.h"
#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

// The option reaches results.json and the report (bench) and bench plan's records; alone, it
// turns the wall-clock limit off.
TEST(ThreadCpuLimit, BenchRecordsIt) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "b").string();
  const auto r =
      RunCli({"bench", "--problem", SourcePath("mjcf/problems/seed.json"), "--planners",
              "rrt-connect", "--runs", "1", "--cpu-time-limit", "900", "--no-plots", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(testing::ReadFile(out + "/results.json"));
  EXPECT_EQ(doc["cpu_time_limit_s"].get<double>(), 900.0);
  EXPECT_TRUE(doc["time_limit_s"].is_null());
  EXPECT_EQ(doc["results"][0]["cpu_time_limit_s"].get<double>(), 900.0);
  EXPECT_THAT(testing::ReadFile(out + "/report.md"),
              HasSubstr("CPU time limit 900 s of the planning thread (no wall-clock limit)"));
  const auto both = RunCli({"bench", "plan", "--problem", SourcePath("mjcf/problems/seed.json"),
                            "--planners", "rrt-connect", "--runs", "1", "--time-limit", "900",
                            "--cpu-time-limit", "800", "--json"});
  ASSERT_EQ(both.exit_code, 0) << both.err;
  const auto plan = nlohmann::json::parse(both.out);
  EXPECT_EQ(plan["results"][0]["time_limit_s"].get<double>(), 900.0);
  EXPECT_EQ(plan["results"][0]["cpu_time_limit_s"].get<double>(), 800.0);
  EXPECT_EQ(RunCli({"bench", "plan", "--cpu-time-limit", "0", "--runs", "1"}).exit_code, 2);
}

// --- bench --moveit ------------------------------------------------------------------------------

const std::string kFolder = SourcePath("tests/data/moveit_bench");
const std::string kRobot = SourcePath("mjcf/ur5.xml");

nlohmann::json RunMoveItBench(const std::string& out, const std::string& folder = kFolder) {
  const auto r =
      RunCli({"bench", "--moveit", folder, "--robot", kRobot, "--planners", "rrt-connect", "--runs",
              "2", "--time-limit", "900", "--no-plots", "--out", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(testing::ReadFile(out + "/results.json"));
}

// scenario -> planner -> the scenario's row.
std::map<std::string, std::map<std::string, nlohmann::json>> ByScenario(const nlohmann::json& doc) {
  std::map<std::string, std::map<std::string, nlohmann::json>> out;
  for (const auto& row : doc["scenarios"]) out[row["scenario"]][row["planner"]] = row;
  return out;
}

// Every run's seed-determined figures (no wall or CPU times), in order.
nlohmann::json SeedFigures(nlohmann::json doc) {
  nlohmann::json kept = nlohmann::json::array();
  for (auto& rec : doc["results"]) {
    for (auto& d : rec["runs_detail"]) {
      d.erase("plan_ms");
      d.erase("total_ms");
      for (auto& [name, phase] : d["phases"].items()) phase.erase("ms");
      kept.push_back({rec["planner"], rec["problem"], d});
    }
  }
  return kept;
}

TEST(BenchMoveIt, CountsSolvedValidTotalPerScenarioAndCompilesEachSceneOnce) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "mbm").string();
  const auto doc = RunMoveItBench(out);
  EXPECT_FALSE(doc["interrupted"].get<bool>());
  auto by = ByScenario(doc);
  ASSERT_EQ(by.size(), 2u);
  for (const std::string planner : {"rrt-connect"}) {
    // cell: 3 problems x 2 seeds; 0003's start is in collision.
    const auto& cell = by["cell"][planner];
    EXPECT_EQ(cell["problems"], 3);
    EXPECT_EQ(cell["total"], 6);
    EXPECT_EQ(cell["valid"], 4);
    EXPECT_EQ(cell["solved"], 4) << planner;
    EXPECT_EQ(cell["verified"], 4);
    EXPECT_EQ(cell["unreadable"], 0);
    // shelf: 0002's scene cannot be read.
    const auto& shelf = by["shelf"][planner];
    EXPECT_EQ(shelf["total"], 6);
    EXPECT_EQ(shelf["valid"], 4);
    EXPECT_EQ(shelf["solved"], 4) << planner;
    EXPECT_EQ(shelf["unreadable"], 2);
    EXPECT_GT(cell["call_ms"]["p95"].get<double>(), 0.0);
    EXPECT_GE(cell["call_ms"]["p95"].get<double>(), cell["call_ms"]["median"].get<double>());
    EXPECT_GT(cell["length"]["median"].get<double>(), 0.0);
    EXPECT_GE(cell["waypoints"]["median"].get<double>(), 2.0);
  }
  // Each readable problem's scene: written once, compiled once for its seeds.
  EXPECT_EQ(doc["moveit"]["scenes_compiled"], 5);
  for (const char* scene : {"cell/scene0001.xml", "cell/scene0002.xml", "cell/scene0003.xml",
                            "shelf/scene0001.xml", "shelf/scene0003.xml"}) {
    EXPECT_TRUE(fs::is_regular_file(out + "/scenes/" + scene)) << scene;
  }
  EXPECT_FALSE(fs::exists(out + "/scenes/shelf/scene0002.xml"));
  const std::string report = testing::ReadFile(out + "/report.md");
  EXPECT_THAT(report, HasSubstr("## Per scenario"));
  EXPECT_THAT(report, HasSubstr("| cell | rrt-connect | 4 / 4 / 6 |"));
  EXPECT_THAT(report, HasSubstr("| shelf | rrt-connect | 4 / 4 / 6 |"));
  EXPECT_THAT(report, HasSubstr("## Invalid problems"));
  EXPECT_THAT(report, HasSubstr("cell/request0003: start"));
  EXPECT_THAT(report, HasSubstr("shelf/request0002: "));
  EXPECT_THAT(report, HasSubstr("scene0002.yaml"));
  EXPECT_TRUE(fs::is_regular_file(out + "/ompl/cell_request0001.log"));
  // The same seeds, the same runs.
  const auto again = RunMoveItBench((dir.path() / "again").string());
  EXPECT_EQ(SeedFigures(doc), SeedFigures(again));
}

TEST(BenchMoveIt, OneScenarioFolderIsABenchmarkToo) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "cell").string();
  const auto doc = RunMoveItBench(out, kFolder + "/cell");
  auto by = ByScenario(doc);
  ASSERT_EQ(by.size(), 1u);
  EXPECT_EQ(by["cell"]["rrt-connect"]["total"], 6);
  EXPECT_EQ(by["cell"]["rrt-connect"]["solved"], 4);
}

TEST(BenchMoveIt, BadInputIsExitTwoBeforeAnyRun) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "none").string();
  auto r = RunCli(
      {"bench", "--moveit", (dir.path() / "missing").string(), "--robot", kRobot, "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing: not a folder"));
  r = RunCli({"bench", "--moveit", dir.path().string(), "--robot", kRobot, "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("holds no problem"));
  r = RunCli({"bench", "--moveit", kFolder, "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("needs --robot"));
  const std::string not_a_robot = dir.Write("robot.xml", "<robot name='x'><link/></robot");
  r = RunCli({"bench", "--moveit", kFolder, "--robot", not_a_robot, "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("robot.xml"));
  r = RunCli(
      {"bench", "--moveit", kFolder, "--robot", (dir.path() / "nope.xml").string(), "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("nope.xml: no such file"));
  EXPECT_FALSE(fs::exists(out));
}

// --- Ctrl-C --------------------------------------------------------------------------------------

// SIGINT once the first run has finished (its progress line printed): the runs stop, what
// finished is written as complete JSON marked interrupted, exit 130.
TEST(BenchMoveIt, SigintKeepsWhatFinished) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "int").string();
  // More runs than could finish before the signal.
  testing::CliProcess bench({"bench", "--moveit", kFolder + "/cell", "--robot", kRobot,
                             "--planners", "rrt-connect", "--runs", "100000", "--time-limit", "900",
                             "--no-plots", "--out", out});
  // Waits for the first progress line (the wait decides nothing: the verdict is the output's).
  for (int i = 0;
       i < 60000 && !bench.Exited() && bench.Stderr().find(" runs, ") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_THAT(bench.Stderr(), HasSubstr(" runs, "));
  bench.Signal(SIGINT);
  const auto r = bench.Wait();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_THAT(r.err, HasSubstr("interrupted"));
  const auto doc = nlohmann::json::parse(testing::ReadFile(out + "/results.json"));
  EXPECT_TRUE(doc["interrupted"].get<bool>());
  EXPECT_GE(doc["runs_finished"].get<int>(), 1);
  EXPECT_LT(doc["runs_finished"].get<int>(), doc["runs_planned"].get<int>());
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_THAT(testing::ReadFile(out + "/report.md"), HasSubstr("**Interrupted** (SIGINT)"));
}

}  // namespace
}  // namespace urplan
