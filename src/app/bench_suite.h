// urplan bench (run by cli/cmd_bench_suite.cc): its options, and what it writes from the runs, a
// file per output: the OMPL benchmark logs (src/app/bench_suite_ompl_log.cc), report.md
// (src/app/bench_suite_report.cc) and the plots (src/app/bench_suite_plots.cc).
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/bench_runs.h"

namespace urplan {

struct SuiteOptions {
  std::vector<std::string> suites, problems, planners;
  int runs = 20, threads = 1;
  double time_limit = 5.0;
  std::string out;
  bool no_plots = false;
  // An earlier run's results.json: report.md compares with it (before -> after).
  std::string baseline;
  nlohmann::ordered_json baseline_results;  // its "results", read before any run
};

// What a whole bench run gives the front end to print: the summary ({"out", "problems",
// "planners", "runs", "seconds"}) and notes for the user (plots that could not be made).
struct SuiteOutcome {
  nlohmann::ordered_json summary;
  std::vector<std::string> notes;
};

// Runs every planner on every problem of o.suites and o.problems over seeds 1..o.runs on
// o.threads threads, verifies every solved path, and writes o.out/results.json, report.md,
// ompl/PROBLEM.log and plots/. `progress` (may be empty) is called after each run with (done,
// total, seconds so far). InputError for bad options, files or planner names, before any run.
SuiteOutcome RunBenchSuite(SuiteOptions o,
                           const std::function<void(int, int, double)>& progress = {});

// A problem's name in tables, plots and logs: its file name without the extension.
inline std::string ShortName(const std::string& problem) {
  return std::filesystem::path(problem).stem().string();
}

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
