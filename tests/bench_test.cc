// urplan bench: the suite runner's outputs (results.json, report, OMPL logs read back with the
// format's rules), thread-count independence, and the problem generator.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/app/bench_runs.h"
#include "src/app/bench_suite.h"
#include "src/collision/collision_checker.h"
#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

// Reads an OMPL benchmark log by the rules of its format (as ompl_benchmark_statistics.py
// does); fails the test on any deviation. Returns planner name -> number of runs; `statuses`
// receives each planner's runs' values of the "status ENUM" property.
std::map<std::string, int> ParseOmplLog(
    const std::string& text, std::map<std::string, std::vector<int>>* statuses = nullptr) {
  std::istringstream in(text);
  std::string line;
  auto next = [&] {
    EXPECT_TRUE(static_cast<bool>(std::getline(in, line))) << "log ends early";
    return line;
  };
  auto number_before = [&](const std::string& l, const std::string& suffix) {
    EXPECT_THAT(l, ::testing::EndsWith(suffix)) << l;
    return std::stod(l.substr(0, l.size() - suffix.size()));
  };
  EXPECT_EQ(next().rfind("OMPL version", 0), 0u);
  EXPECT_EQ(next().rfind("Experiment ", 0), 0u);
  const int experiment_properties =
      static_cast<int>(number_before(next(), " experiment properties"));
  for (int i = 0; i < experiment_properties; ++i) EXPECT_THAT(next(), HasSubstr(" = "));
  EXPECT_EQ(next().rfind("Running on ", 0), 0u);
  EXPECT_EQ(next().rfind("Starting at ", 0), 0u);
  for (int block = 0; block < 2; ++block) {  // setup and CPU info
    EXPECT_EQ(next(), "<<<|");
    while (next() != "|>>>") {
    }
  }
  number_before(next(), " is the random seed");
  EXPECT_GT(number_before(next(), " seconds per run"), 0);
  number_before(next(), " MB per run");
  const int runs_per_planner = static_cast<int>(number_before(next(), " runs per planner"));
  number_before(next(), " seconds spent to collect the data");
  const int enums = static_cast<int>(number_before(next(), " enum type"));
  for (int i = 0; i < enums; ++i) EXPECT_THAT(next(), HasSubstr("|"));
  const int planners = static_cast<int>(number_before(next(), " planners"));
  std::map<std::string, int> out;
  for (int p = 0; p < planners; ++p) {
    const std::string name = next();
    const int common = static_cast<int>(number_before(next(), " common properties"));
    for (int i = 0; i < common; ++i) EXPECT_THAT(next(), HasSubstr(" = "));
    const int properties = static_cast<int>(number_before(next(), " properties for each run"));
    int status_index = -1;
    for (int i = 0; i < properties; ++i) {
      const std::string prop = next();
      if (prop == "status ENUM") status_index = i;
      const std::string type = prop.substr(prop.rfind(' ') + 1);
      EXPECT_TRUE(type == "REAL" || type == "INTEGER" || type == "BOOLEAN" || type == "ENUM")
          << prop;
    }
    const int runs = static_cast<int>(number_before(next(), " runs"));
    EXPECT_EQ(runs, runs_per_planner);
    for (int r = 0; r < runs; ++r) {
      const std::string values = next();
      EXPECT_EQ(static_cast<int>(std::count(values.begin(), values.end(), ';')), properties)
          << values;
      if (statuses && status_index >= 0) {
        std::istringstream fields(values);
        std::string field;
        for (int i = 0; i <= status_index; ++i) std::getline(fields, field, ';');
        (*statuses)[name].push_back(std::stoi(field));
      }
    }
    EXPECT_EQ(next(), ".");
    out[name] = runs;
  }
  return out;
}

// The benchmark through the application layer (src/app/bench_runs.h, bench_suite.h): runs on two
// threads come back in the jobs' order, verified, aggregated, and as an OMPL log.
TEST(Bench, TheApplicationLayerRunsAggregatesAndLogs) {
  const std::string path = SourcePath("mjcf/problems/seed.json");
  const Problem problem = LoadProblem(path);
  const auto scene = Scene::Load(problem.scene_path, problem.scene_options);
  std::vector<BenchJob> jobs;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    jobs.push_back({"rrt-connect", path, &problem, scene, seed});
  }
  int progress = 0;
  const std::vector<RunRecord> records = RunJobs(
      jobs, RunLimits{testing::kSafetyNetSeconds, 0.0, {}}, 2, true, [&](int done, int total) {
        EXPECT_EQ(total, 4);
        progress = std::max(progress, done);
      });
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(progress, 4);
  std::vector<const RunRecord*> runs;
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i].seed, i + 1);
    EXPECT_EQ(records[i].status, PlanStatus::kSolved);
    EXPECT_TRUE(records[i].verified);
    runs.push_back(&records[i]);
  }
  const auto aggregate = Aggregate(runs, testing::kSafetyNetSeconds);
  EXPECT_EQ(aggregate["success_rate"].get<double>(), 1.0);
  EXPECT_EQ(aggregate["verified_rate"].get<double>(), 1.0);
  SuiteOptions options;
  options.runs = 4;
  std::map<std::string, std::vector<int>> statuses;
  const auto planners = ParseOmplLog(
      OmplLog(path, {"rrt-connect"}, records, options, 1.0, "2026-12-18 00:00:00"), &statuses);
  EXPECT_EQ(planners.at("rrt-connect"), 4);
  EXPECT_EQ(statuses["rrt-connect"], (std::vector<int>{6, 6, 6, 6}));
}

TEST(Bench, SuiteWritesEveryPlannerAndProblemAndReadableLogs) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "bench").string();
  const auto r =
      RunCli({"bench", "--problem", SourcePath("mjcf/problems/seed.json"), "--problem",
              SourcePath("mjcf/problems/seed_moved.json"), "--planners", "rrt-connect,pf", "--runs",
              "3", "--time-limit", "900", "--out", out, "--no-plots"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("12/12 runs"));
  // Said before the first run: the count and the longest the searches can take.
  EXPECT_THAT(r.err, HasSubstr("urplan bench: 12 runs (2 problems x 2 planners x 3 seeds) on 1 "
                               "thread; a run's search stops at 15 min, so at most 3 h 0 min"));
  EXPECT_LT(r.err.find("12 runs ("), r.err.find("/12 runs"));
  std::ifstream in(out + "/results.json");
  const auto doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["results"].size(), 4u);
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& rec : doc["results"]) {
    seen.insert({rec["planner"], std::filesystem::path(rec["problem"].get<std::string>()).stem()});
    EXPECT_EQ(rec["runs"].get<int>(), 3);
    EXPECT_EQ(rec["runs_detail"].size(), 3u);
    EXPECT_EQ(rec["success_rate"].get<double>(), 1.0);
    EXPECT_EQ(rec["verified_rate"].get<double>(), 1.0);
  }
  EXPECT_EQ(seen.size(), 4u);
  // Each problem's checker beside MuJoCo's floor, measured in the same run.
  ASSERT_EQ(doc["checker"].size(), 2u);
  for (const char* name : {"seed", "seed_moved"}) {
    const auto& c = doc["checker"][name];
    EXPECT_EQ(c["pairs"].get<int>(), 94) << name;
    EXPECT_GT(c["valid_fraction"].get<double>(), 0.05) << name;
    for (const char* key : {"check_us", "floor_us", "times_floor", "distances_us"}) {
      EXPECT_GT(c[key].get<double>(), 0.0) << name << " " << key;
    }
  }
  const std::string report = testing::ReadFile(out + "/report.md");
  EXPECT_THAT(report, HasSubstr("## Checker per problem"));
  EXPECT_THAT(report, HasSubstr("## seed_moved"));
  EXPECT_THAT(report, HasSubstr("## Comparison"));
  std::map<std::string, std::vector<int>> statuses;
  const auto planners = ParseOmplLog(testing::ReadFile(out + "/ompl/seed.log"), &statuses);
  EXPECT_EQ(planners.size(), 2u);
  EXPECT_EQ(planners.at("rrt-connect"), 3);
  // Every run solved: OMPL's PlannerStatus::EXACT_SOLUTION, the 7th name of the enum line
  // (index 6), not APPROXIMATE_SOLUTION (5).
  ASSERT_EQ(statuses["rrt-connect"].size(), 3u);
  for (const int s : statuses["rrt-connect"]) EXPECT_EQ(s, 6);
  const std::string log = testing::ReadFile(out + "/ompl/seed.log");
  EXPECT_THAT(log, HasSubstr("status|Unknown status|Invalid start|Invalid goal|Unrecognized goal "
                             "type|Timeout|Approximate solution|Exact solution|Crash|Abort"));
}

TEST(Bench, TwoThreadsGiveTheSamePerSeedResultsAsOne) {
  testing::TempDir dir;
  // Four seeds a planner and problem; two in sanitizer builds (tools/sanitize.sh tsan runs it too).
  const int runs_each = testing::CaseCount("URPLAN_BENCH_RUNS", 4, 2);
  const std::string runs = std::to_string(runs_each);
  auto run = [&](const std::string& threads) {
    const std::string out = (dir.path() / ("t" + threads)).string();
    const auto r = RunCli({"bench", "--problem", SourcePath("mjcf/problems/seed.json"), "--problem",
                           SourcePath("mjcf/problems/shelf.json"), "--problem",
                           SourcePath("mjcf/problems/cluttered.json"), "--planners",
                           "rrt-connect,pf", "--runs", runs, "--time-limit", "900", "--threads",
                           threads, "--out", out, "--no-plots"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(out + "/results.json");
    auto doc = nlohmann::json::parse(in);
    // Everything but wall times.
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
  };
  const auto one = run("1"), two = run("2");
  ASSERT_EQ(one.size(), static_cast<std::size_t>(3 * 2 * runs_each));  // problems x planners
  for (std::size_t i = 0; i < one.size(); ++i) {
    // A timeout depends on the clock, not on the seed.
    if (one[i][2]["status"] == "timeout" || two[i][2]["status"] == "timeout") continue;
    EXPECT_EQ(one[i], two[i]) << i;
  }
}

TEST(Bench, GeneratedProblemsHaveValidStartAndGoal) {
  testing::TempDir dir;
  for (const std::string seed : {"11", "12"}) {
    const auto r = RunCli({"bench", "generate", "--seed", seed, "--obstacles", "20", "--robot",
                           SourcePath("mjcf/ur5.xml"), "--out", dir.path().string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Problem p = LoadProblem((dir.path() / ("random_" + seed + ".json")).string());
    const auto scene = Scene::Load(p.scene_path);
    CollisionChecker checker(scene);
    EXPECT_TRUE(checker.IsValid(p.start));
    EXPECT_TRUE(checker.IsValid(p.goal));
    EXPECT_GE(checker.Clearance(p.start), 0.01);
    int capsules = 0;
    for (int g = 0; g < scene->model()->ngeom; ++g) {
      capsules += scene->geom_role(g) == GeomRole::kEnvironment &&
                  scene->model()->geom_type[g] == mjGEOM_CAPSULE;
    }
    EXPECT_EQ(capsules, 21);  // the table and 20
  }
  // The same seed gives the same files.
  const std::string again = (dir.path() / "again").string();
  ASSERT_EQ(RunCli({"bench", "generate", "--seed", "11", "--obstacles", "20", "--robot",
                    SourcePath("mjcf/ur5.xml"), "--out", again})
                .exit_code,
            0);
  EXPECT_EQ(testing::ReadFile(again + "/random_11.json"),
            testing::ReadFile((dir.path() / "random_11.json").string()));
}

TEST(Bench, SuiteHasEightProblemsWithValidEnds) {
  int problems = 0;
  std::set<std::string> scenes;
  for (const auto& e : std::filesystem::recursive_directory_iterator(SourcePath("mjcf/problems"))) {
    if (e.path().extension() != ".json") continue;
    ++problems;
    const Problem p = LoadProblem(e.path().string());
    scenes.insert(p.scene_path);
    const auto scene = Scene::Load(p.scene_path);
    CollisionChecker checker(scene);
    EXPECT_TRUE(checker.IsValid(p.start)) << e.path();
    EXPECT_TRUE(checker.IsValid(p.goal)) << e.path();
  }
  EXPECT_GE(problems, 8);
  EXPECT_GE(scenes.size(), 4u);
}

TEST(Bench, ReportComparesWithABaselineAndRefusesABadOne) {
  testing::TempDir dir;
  auto bench = [&](const std::string& out, const std::string& baseline) {
    std::vector<std::string> args = {
        "bench",      "--problem",   SourcePath("mjcf/problems/seed.json"),
        "--planners", "rrt-connect", "--runs",
        "2",          "--out",       out,
        "--no-plots"};
    if (!baseline.empty()) {
      args.push_back("--baseline");
      args.push_back(baseline);
    }
    return RunCli(args);
  };
  const std::string before = (dir.path() / "before").string();
  ASSERT_EQ(bench(before, "").exit_code, 0);
  const std::string after = (dir.path() / "after").string();
  const auto r = bench(after, before + "/results.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string report = testing::ReadFile(after + "/report.md");
  EXPECT_THAT(report, HasSubstr("### Before → after"));
  EXPECT_THAT(report, HasSubstr("| seed | rrt-connect | "));
  // Same seeds, same planner: the same checks before and after.
  const auto doc = nlohmann::json::parse(testing::ReadFile(after + "/results.json"));
  const std::string checks = std::to_string(doc["results"][0]["median_checks"].get<int>());
  EXPECT_THAT(report, HasSubstr(checks + " → " + checks));
  // Not a results.json: exit 2, naming it, and nothing written.
  const std::string bad = (dir.path() / "bad.json").string();
  { std::ofstream(bad) << "{\"results\": 3}"; }
  const std::string none = (dir.path() / "none").string();
  const auto b = bench(none, bad);
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_THAT(b.err, HasSubstr("bad.json: not a results.json of urplan bench"));
  EXPECT_FALSE(std::filesystem::exists(none));
}

TEST(Bench, BadInput) {
  testing::TempDir dir;
  auto r = RunCli({"bench", "--suite", SourcePath("mjcf/problems")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("needs --out DIR"));
  r = RunCli({"bench", "--planners", "nope", "--problem", SourcePath("mjcf/problems/seed.json"),
              "--out", dir.path().string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown planner 'nope'"));
  r = RunCli({"bench", "--suite", dir.path().string(), "--out", dir.path().string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("holds no problem"));
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

// A suite goes on past a problem whose start is in collision (issue 36): counted as invalid in
// results.json, named in the report, and the other problems planned.
TEST(Bench, ASuiteCountsAnInvalidProblemAndGoesOn) {
  testing::TempDir dir;
  const std::string scene = SourcePath("mjcf/scenes/seed_workspace.xml");
  dir.Write("suite/seed.json", "{\"scene\": \"" + scene +
                                   "\", \"start_deg\": [-150, -80, 75, -85, -90, 0], "
                                   "\"goal_deg\": [-275, -80, 75, -85, -90, 0]}");
  // The upper arm straight down into the table.
  dir.Write("suite/into_table.json", "{\"scene\": \"" + scene +
                                         "\", \"start_deg\": [0, 90, 0, 0, 0, 0], "
                                         "\"goal_deg\": [-275, -80, 75, -85, -90, 0]}");
  const std::string out = (dir.path() / "out").string();
  const auto r = RunCli({"bench", "--suite", (dir.path() / "suite").string(), "--planners",
                         "rrt-connect", "--runs", "2", "--no-plots", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["problems"], 2);
  EXPECT_EQ(summary["invalid_problems"], 1);
  const auto results = nlohmann::json::parse(testing::ReadFile(out + "/results.json"));
  int invalid = 0, solved_valid = 0;
  for (const auto& row : results["results"]) {
    if (row["problem"].get<std::string>().find("into_table") != std::string::npos) {
      invalid += row["invalid_runs"].get<int>();
      EXPECT_EQ(row["success_rate"].get<double>(), 0.0);
    } else {
      EXPECT_EQ(row["invalid_runs"], 0);
      solved_valid += row["success_rate"].get<double>() == 1.0;
    }
  }
  EXPECT_EQ(invalid, 2);
  EXPECT_EQ(solved_valid, 1);
  EXPECT_THAT(testing::ReadFile(out + "/report.md"), HasSubstr("## Invalid problems"));
  EXPECT_THAT(testing::ReadFile(out + "/report.md"), HasSubstr("into_table"));
  // One problem asked of `bench plan` stays bad input.
  const auto one =
      RunCli({"bench", "plan", "--problem", (dir.path() / "suite/into_table.json").string(),
              "--planners", "rrt-connect", "--runs", "1"});
  EXPECT_EQ(one.exit_code, 2);
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

TEST(Bench, TheAnnouncementCountsTheRunsAndBoundsTheirSearches) {
  EXPECT_EQ(SuiteAnnouncement(15, 4, 20, 2, 5.0, 0.0),
            "1200 runs (15 problems x 4 planners x 20 seeds) on 2 threads; a run's search stops "
            "at 5 s, so at most 50 min of searching if every run goes to its limit; Ctrl-C keeps "
            "the runs that finished");
  EXPECT_THAT(SuiteAnnouncement(1, 1, 1, 1, std::numeric_limits<double>::infinity(), 2.0),
              HasSubstr("1 run (1 problem x 1 planner x 1 seed) on 1 thread; a run's search stops "
                        "at 2 s of CPU time, so about 2 s"));
  EXPECT_THAT(SuiteAnnouncement(700, 4, 10, 2, 5.0, 0.0), HasSubstr("at most 19 h 27 min"));
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

// times.png: a column per problem and planner, each label upright under its own column and the
// bottom margin as tall as the longest label, so that none is cut off at the right.
TEST(Bench, TimesPlotLabelsEveryColumnUprightWithRoomForTheLongest) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "bench").string();
  const auto r = RunCli({"bench", "--problem", SourcePath("mjcf/problems/seed.json"), "--problem",
                         SourcePath("mjcf/problems/seed_moved.json"), "--planners",
                         "rrt-connect,pf", "--runs", "1", "--time-limit", "900", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string gp = testing::ReadFile(out + "/plots/plots.gp");
  EXPECT_THAT(
      gp, HasSubstr("\"seed_moved / rrt-connect\" 3, \"seed_moved / pf\" 4) rotate by 90 right"));
  EXPECT_THAT(gp, HasSubstr("set xrange [0.5:4.5]"));
  // "seed_moved / rrt-connect" is 24 characters: 3 + 0.6 * 24 lines of margin.
  EXPECT_THAT(gp, HasSubstr("set bmargin 17\n"));
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(std::filesystem::exists(out + "/plots/times.png")) << r.err;
  }
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

// A run made in another process comes back exactly: JSON and back gives the same JSON, every
// double to the bit; a record missing a field is refused naming it.
TEST(Bench, ARunRecordRoundTripsThroughJsonExactly) {
  RunLimits limits;
  limits.time_limit = 900;
  const RunRecord r =
      RunProblemFile(SourcePath("mjcf/problems/seed.json"), "rrt-connect", 3, limits);
  ASSERT_TRUE(r.finished);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_TRUE(r.verified);
  const nlohmann::ordered_json j = RunRecordJson(r);
  const RunRecord back = RunRecordFromJson(nlohmann::json::parse(j.dump()));
  EXPECT_EQ(RunRecordJson(back).dump(), j.dump());
  EXPECT_EQ(back.stats.length, r.stats.length);
  EXPECT_EQ(back.stats.min_clearance, r.stats.min_clearance);
  // The same run again in this process (its scene kept): the same record but for the clock.
  const RunRecord again =
      RunProblemFile(SourcePath("mjcf/problems/seed.json"), "rrt-connect", 3, limits);
  EXPECT_EQ(again.stats.checks, r.stats.checks);
  EXPECT_EQ(again.stats.length, r.stats.length);
  // A problem that cannot be read: a record of it, counted invalid, not an exception.
  const RunRecord missing = RunProblemFile("/nonexistent/p.json", "rrt-connect", 1, limits);
  EXPECT_TRUE(missing.unreadable);
  EXPECT_THAT(missing.message, HasSubstr("/nonexistent/p.json"));
  nlohmann::json bad = nlohmann::json::parse(j.dump());
  bad["stats"].erase("length");
  try {
    RunRecordFromJson(bad);
    ADD_FAILURE() << "a record without stats.length was taken";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("field 'length' is missing"));
  }
}

}  // namespace
}  // namespace urplan
