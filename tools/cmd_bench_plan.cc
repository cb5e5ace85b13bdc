// urplan bench plan: each planner on each problem over many seeds: success rate, planning time
// (median, 90th percentile), checks, path length and waypoints before and after post-processing.
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "planners/planner.h"
#include "tools/cli.h"

namespace urplan::cli {
namespace {

struct BenchPlanOptions {
  std::vector<std::string> problems;
  std::vector<std::string> planners;
  int runs = 50;
  double time_limit = 5.0;
  bool json = false;
};

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double at = q * (values.size() - 1);
  const auto lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (at - lo) * (values[hi] - values[lo]);
}

nlohmann::ordered_json BenchOne(const std::string& planner, const Problem& problem,
                                const std::shared_ptr<const Scene>& scene,
                                const BenchPlanOptions& options) {
  std::vector<double> plan_ms, total_ms, checks, length, waypoints, raw_length, raw_waypoints;
  std::vector<double> iterations, escapes;
  std::vector<double> all_ms;  // every run, solved or not
  int solved = 0;
  for (int run = 0; run < options.runs; ++run) {
    PlannerOptions po;
    po.seed = static_cast<std::uint64_t>(run + 1);
    po.time_limit = options.time_limit;
    const PlanResult r = PlanPath(planner, scene, problem.start, problem.goal, po);
    if (r.status == PlanStatus::kInvalidStart || r.status == PlanStatus::kInvalidGoal) {
      throw InputError(problem.path + ": " + r.message);
    }
    all_ms.push_back(r.stats.total_ms);
    if (r.status != PlanStatus::kSolved) continue;
    ++solved;
    plan_ms.push_back(r.stats.plan_ms);
    total_ms.push_back(r.stats.total_ms);
    checks.push_back(static_cast<double>(r.stats.checks));
    length.push_back(r.stats.length);
    waypoints.push_back(r.stats.waypoints);
    raw_length.push_back(r.stats.raw_length);
    raw_waypoints.push_back(r.stats.raw_waypoints);
    iterations.push_back(static_cast<double>(r.stats.iterations));
    escapes.push_back(static_cast<double>(r.stats.escapes));
  }
  return {
      {"planner", planner},
      {"problem", problem.path},
      {"runs", options.runs},
      {"success_rate", static_cast<double>(solved) / options.runs},
      {"median_plan_ms", Quantile(plan_ms, 0.5)},
      {"median_ms", Quantile(total_ms, 0.5)},
      {"p90_ms", Quantile(total_ms, 0.9)},
      {"p90_all_runs_ms", Quantile(all_ms, 0.9)},
      {"median_checks", Quantile(checks, 0.5)},
      {"median_raw_length", Quantile(raw_length, 0.5)},
      {"median_length", Quantile(length, 0.5)},
      {"median_raw_waypoints", Quantile(raw_waypoints, 0.5)},
      {"median_waypoints", Quantile(waypoints, 0.5)},
      {"max_waypoints",
       waypoints.empty() ? 0.0 : *std::max_element(waypoints.begin(), waypoints.end())},
      {"median_iterations", Quantile(iterations, 0.5)},
      {"median_escapes", Quantile(escapes, 0.5)},
      {"max_escapes", escapes.empty() ? 0.0 : *std::max_element(escapes.begin(), escapes.end())},
      {"time_limit_s", options.time_limit}};
}

int RunBenchPlan(BenchPlanOptions options) {
  if (options.problems.empty()) {
    options.problems = {"mjcf/problems/seed.json", "mjcf/problems/shelf.json",
                        "mjcf/problems/cluttered.json"};
  }
  if (options.planners.empty()) options.planners = PlannerNames();
  for (const auto& p : options.planners) MakeSearchAlgorithm(p);  // unknown names fail first
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  if (!options.json) {
    std::printf("%-12s %-28s %5s %7s %9s %9s %9s %8s %13s %9s\n", "planner", "problem", "runs",
                "success", "plan_ms", "median_ms", "p90_ms", "checks", "length", "waypoints");
  }
  for (const auto& path : options.problems) {
    const Problem problem = LoadProblem(path);
    const auto scene = Scene::Load(problem.scene_path, problem.scene_options);
    for (const auto& planner : options.planners) {
      const auto r = BenchOne(planner, problem, scene, options);
      results.push_back(r);
      if (!options.json) {
        std::printf("%-12s %-28s %5d %6.0f%% %9.2f %9.2f %9.2f %8.0f %6.2f->%-6.2f %4.0f->%-4.0f\n",
                    planner.c_str(), path.c_str(), options.runs,
                    100 * r["success_rate"].get<double>(), r["median_plan_ms"].get<double>(),
                    r["median_ms"].get<double>(), r["p90_ms"].get<double>(),
                    r["median_checks"].get<double>(), r["median_raw_length"].get<double>(),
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
  app->add_option("--time-limit", options->time_limit, "Seconds per run")
      ->check(CLI::Range(0.001, 3600.0))
      ->capture_default_str();
  app->add_flag("--json", options->json, "Print the figures as JSON");
  app->footer(
      "Examples:\n"
      "  urplan bench plan\n"
      "  urplan bench plan --problem mjcf/problems/seed.json --planners rrt-connect --runs 50 "
      "--json");
  commands.push_back({app, [options] { return RunBenchPlan(*options); }});
}

}  // namespace urplan::cli
