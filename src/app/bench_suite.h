// urplan bench (run by cli/cmd_bench_suite.cc): its options, and what it writes from the runs, a
// file per output: the OMPL benchmark logs (src/app/bench_suite_ompl_log.cc), report.md
// (src/app/bench_suite_report.cc) and the plots (src/app/bench_suite_plots.cc).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/app/bench_moveit.h"
#include "src/app/bench_runs.h"
#include "src/edit/urdf_import.h"

namespace urplan {

struct SuiteOptions {
  std::vector<std::string> suites, problems, planners;
  int runs = 20, threads = 1;
  double time_limit = 5.0;      // wall-clock seconds per run (infinity: none)
  double cpu_time_limit = 0.0;  // CPU seconds of the thread that plans, per run (0: none)
  std::string out;
  bool no_plots = false;
  // An earlier run's results.json: report.md compares with it (before -> after).
  std::string baseline;
  nlohmann::ordered_json baseline_results;  // its "results", read before any run
  // A benchmark folder as MotionBenchMaker writes it (src/app/bench_moveit.h), on `robot` (MJCF
  // or URDF, with `urdf`'s SRDF and package folders).
  std::string moveit, robot;
  UrdfImportOptions urdf;
  // Told, before the first run, how many runs there are and how long their searches can take
  // (each run's limit, over the threads): "1200 runs (15 problems x 4 planners x 20 seeds) on 2
  // threads; a run's search stops at 5 s, so at most 50 min of searching if every run goes to
  // its limit; Ctrl-C keeps the runs that finished".
  std::function<void(const std::string&)> announce;
};

// The announcement's text (SuiteOptions::announce) for these counts and limits.
std::string SuiteAnnouncement(int problems, int planners, int runs, int threads, double time_limit,
                              double cpu_time_limit);

// What a whole bench run gives the front end to print: the summary ({"out", "problems",
// "invalid_problems", "planners", "runs", "seconds", "interrupted"}) and notes for the user
// (plots that could not be made). `signal`: the signal (SIGINT, SIGTERM, SIGHUP) that stopped the
// runs, or 0 when every run finished.
struct SuiteOutcome {
  nlohmann::ordered_json summary;
  std::vector<std::string> notes;
  int signal = 0;
};

// One problem of a sweep: a problem file's, loaded before any run, or a MoveIt benchmark's,
// loaded when its turn comes (its scene written and compiled) and released after its runs.
struct SuiteProblem {
  std::string path;  // the problem file, or the MoveIt request
  std::string scenario;
  std::optional<MoveItBenchProblem> moveit;
  Problem problem;
  std::shared_ptr<const Scene> scene;
};

// A sweep before any run (PrepareSuite): its problems in order, its planners (the defaults
// filled in), and the run count, problems x planners x o.runs.
struct SuiteSweep {
  std::vector<SuiteProblem> problems;
  std::vector<std::string> problem_paths, scenario_of, planners;
  int total = 0;
};

// What a sweep's runs gave, however they ran (RunBenchSuite's threads, or Dask's workers through
// urplan.distributed): the finished runs, the problems that could not be read (why), MoveIt
// notes, checker costs per problem (CheckerCosts), scenes compiled, the signal that stopped the
// runs (0: none), their seconds, and when they started (UTC, "%Y-%m-%dT%H:%M:%S").
struct SuiteGathered {
  std::vector<RunRecord> records;
  std::map<std::string, std::string> unreadable;
  std::map<std::string, std::vector<std::string>> problem_notes;
  std::map<std::string, nlohmann::ordered_json> checker_costs;
  int scenes_compiled = 0;
  int signal = 0;
  double seconds = 0.0;
  std::string started;
  // What else stopped the runs before they all finished ("the scheduler went away"): the results
  // are marked interrupted with it, as with a signal.
  std::string stop_reason;
};

// The sweep of o: checks the options, reads every problem file and compiles its scene, finds the
// MoveIt problems, checks the planners' names, makes o.out. InputError before any run.
SuiteSweep PrepareSuite(SuiteOptions& o);

// Writes o.out/results.json, report.md, ompl/*.log and plots/ from the gathered runs, in the
// sweep's order (problems, planners, seeds) whatever order they came in: the one report of
// `urplan bench` and of urplan.distributed.bench.
SuiteOutcome WriteSuite(const SuiteOptions& o, const SuiteSweep& sweep, SuiteGathered gathered);

// The time now, UTC, as SuiteGathered::started has it.
std::string UtcNow();

// Runs every planner on every problem of o.suites, o.problems and o.moveit over seeds 1..o.runs
// on o.threads threads, verifies every solved path, and writes o.out/results.json, report.md,
// ompl/PROBLEM.log, plots/ and, for o.moveit, scenes/SCENARIO/sceneNNNN.xml. A problem whose
// start or goal is invalid, or (o.moveit) whose scene or request cannot be read, is counted
// invalid and the runs go on. `progress` (may be empty) is called after each run with (done,
// total, seconds so far). InputError for bad options, files, a bad robot or planner names, before
// any run. SIGINT, SIGTERM or SIGHUP stop the runs in progress and start no more; what finished
// is written, marked "interrupted" (SuiteOutcome::signal).
SuiteOutcome RunBenchSuite(SuiteOptions o,
                           const std::function<void(int, int, double)>& progress = {});

// A problem's name in tables, plots and logs: its file name without the extension; for a MoveIt
// request (.yaml), SCENARIO/requestNNNN (its folder's name too: every scenario has a
// request0001).
inline std::string ShortName(const std::string& problem) {
  const std::filesystem::path path(problem);
  if (path.extension() == ".yaml") {
    return path.parent_path().filename().string() + "/" + path.stem().string();
  }
  return path.stem().string();
}

// The figures per scenario and planner (a scenario's problems: those of `scenario_of` with its
// name, given in the problems' order): "scenario", "planner", "problems", "total" runs, "valid"
// (start, goal, scene and request fine), "solved", "verified", "unreadable"; over the solved runs
// the median and p95 of the whole call, search, smoothing and certification ("call_ms",
// "search_ms", "smoothing_ms", "certification_ms": {"median", "p95"}), "length" and
// "waypoints" ({"median", "p95"}).
nlohmann::ordered_json ScenarioResults(const std::vector<RunRecord>& records,
                                       const std::vector<std::string>& problems,
                                       const std::vector<std::string>& scenario_of,
                                       const std::vector<std::string>& planners);

// report.md's table of ScenarioResults: solved / valid / total per scenario and planner.
std::string ScenarioReport(const nlohmann::ordered_json& scenarios);

// What a scene's checker costs, measured as `bench checker` does on 200 random configurations
// (seed 1) in 0.1 s: {"pairs", "valid_fraction", "check_us" (IsValid per configuration),
// "floor_us" (mj_kinematics + mj_collision), "times_floor" (floor_us / check_us),
// "distances_us" (every pair's bound up to 0.2 m), "margin_floor_us" (MuJoCo's narrow phase at
// that margin)}, on the valid configurations (all of them where none is valid).
nlohmann::ordered_json CheckerCosts(const std::shared_ptr<const Scene>& scene);

// report.md's table of the problems' CheckerCosts (keyed by ShortName); "" when there are none.
std::string CheckerReport(const nlohmann::ordered_json& checker);

// ompl/PROBLEM.log: the runs of one problem in the .log format of ompl::tools::Benchmark (which
// ompl_benchmark_statistics.py and Planner Arena read); `seconds` the time all runs took,
// `started` when they started (UTC).
std::string OmplLog(const std::string& problem, const std::vector<std::string>& planners,
                    const std::vector<RunRecord>& records, const SuiteOptions& o, double seconds,
                    const std::string& started);

// The "results" of a results.json given as --baseline; InputError naming the file when it is not
// one.
nlohmann::ordered_json ReadBaseline(const std::string& path);

// Tables per problem and a comparison drawn from the numbers (and the baseline's, when given).
std::string Report(const nlohmann::ordered_json& results, const std::vector<std::string>& problems,
                   const std::vector<std::string>& planners, const SuiteOptions& o);

// plots/: the data (success.tsv, length.tsv, times.tsv) and plots.gp, and the PNGs through
// gnuplot where it is installed. Returns a note for the user when the PNGs could not be made
// (gnuplot missing or failing), else "".
std::string Plots(const std::string& out, const std::vector<RunRecord>& records,
                  const nlohmann::ordered_json& results, const std::vector<std::string>& problems,
                  const std::vector<std::string>& planners);

}  // namespace urplan
