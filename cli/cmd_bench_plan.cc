// urplan bench plan: each planner on each problem over many seeds: success rate, planning time
// (median, 90th percentile), checks, path length and waypoints before and after post-processing.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>

#include "cli/cli.h"
#include "planners/registry.h"
#include "src/app/bench_runs.h"

namespace urplan::cli {
namespace {

struct BenchPlanOptions {
  std::vector<std::string> problems;
  std::vector<std::string> planners;
  int runs = 50;
  double time_limit = 5.0;
  double cpu_time_limit = 0.0;
  CLI::Option* time_limit_option = nullptr;
  bool json = false;
};

int RunBenchPlan(BenchPlanOptions options) {
  if (options.problems.empty()) {
    options.problems = {"mjcf/problems/seed.json", "mjcf/problems/shelf.json",
                        "mjcf/problems/cluttered.json"};
  }
  if (options.planners.empty()) options.planners = DefaultPlannerNames();
  for (const auto& p : options.planners) MakeSearchAlgorithm(p);  // unknown names fail first
  RunLimits limits;
  limits.time_limit = options.time_limit;
  limits.cpu_time_limit = options.cpu_time_limit;
  // A CPU-time limit alone: no wall-clock limit, so that a busy machine gives the same answers.
  if (options.cpu_time_limit > 0 && options.time_limit_option->count() == 0) {
    limits.time_limit = std::numeric_limits<double>::infinity();
  }
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  if (!options.json) {
    std::printf("%-12s %-28s %5s %7s %9s %9s %9s %9s %9s %8s %8s %13s %9s\n", "planner", "problem",
                "runs", "success", "plan_ms", "smooth_ms", "cert_ms", "median_ms", "p90_ms",
                "checks", "queries", "length", "waypoints");
  }
  for (const auto& path : options.problems) {
    const Problem problem = LoadProblem(path);
    const auto scene = Scene::Load(problem.scene_path, problem.scene_options);
    for (const auto& planner : options.planners) {
      std::vector<BenchJob> jobs;
      for (int run = 0; run < options.runs; ++run) {
        jobs.push_back({planner, path, &problem, scene, static_cast<std::uint64_t>(run + 1)});
      }
      const std::vector<RunRecord> records = RunJobs(jobs, limits, 1, false, nullptr);
      // One problem asked for: an invalid start or goal is bad input (a suite counts it).
      for (const RunRecord& r : records) {
        if (!r.message.empty()) throw InputError(path + ": " + r.message);
      }
      std::vector<const RunRecord*> runs;
      for (const RunRecord& r : records) runs.push_back(&r);
      const auto r = Aggregate(runs, limits.time_limit, limits.cpu_time_limit);
      results.push_back(r);
      if (!options.json) {
        std::printf(
            "%-12s %-28s %5d %6.0f%% %9.2f %9.2f %9.2f %9.2f %9.2f %8.0f %8.0f %6.2f->%-6.2f "
            "%4.0f->%-4.0f\n",
            planner.c_str(), path.c_str(), options.runs, 100 * r["success_rate"].get<double>(),
            r["median_plan_ms"].get<double>(), r["phases"]["smoothing"]["median_ms"].get<double>(),
            r["phases"]["certification"]["median_ms"].get<double>(), r["median_ms"].get<double>(),
            r["p90_ms"].get<double>(), r["median_checks"].get<double>(),
            r["median_distance_queries"].get<double>(), r["median_raw_length"].get<double>(),
            r["median_length"].get<double>(), r["median_raw_waypoints"].get<double>(),
            r["median_waypoints"].get<double>());
        std::fflush(stdout);
      }
    }
  }
  if (options.json) PrintJson({{"results", results}});
  return kExitOk;
}

}  // namespace

void RegisterBenchPlan(CLI::App& bench, Commands& commands) {
  auto options = std::make_shared<BenchPlanOptions>();
  CLI::App* app = bench.add_subcommand(
      "plan", "Planners over many seeds: success rate, times, checks, length, waypoints");
  app->add_option("--problem", options->problems,
                  "Problem JSON (repeatable; default: seed, shelf, cluttered)");
  app->add_option("--planners", options->planners, "Comma-separated planners (default: all)")
      ->delimiter(',');
  app->add_option("--runs", options->runs, "Seeds 1..N per planner and problem")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  options->time_limit_option =
      app->add_option("--time-limit", options->time_limit,
                      "Wall-clock seconds per run (off when only --cpu-time-limit is given)")
          ->check(CLI::Range(0.001, kMaxTimeLimit))
          ->capture_default_str();
  app->add_option("--cpu-time-limit", options->cpu_time_limit,
                  "CPU seconds of the planning thread per run, beside the wall clock's: the same "
                  "answers on a busy machine")
      ->check(CLI::Range(0.001, kMaxTimeLimit));
  app->add_flag("--json", options->json, "Print the figures as JSON");
  app->footer(
      "Examples:\n"
      "  urplan bench plan\n"
      "  urplan bench plan --problem mjcf/problems/seed.json --planners rrt-connect --runs 50 "
      "--json");
  commands.push_back({app, [options] { return RunBenchPlan(*options); }});
}

}  // namespace urplan::cli
