// urplan bench verify: verification time and checks for post-processed paths (rrt-connect,
// seeds 1..N) of a problem.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "cli/cli.h"
#include "planners/planner.h"
#include "src/certify/verifier.h"

namespace urplan::cli {
namespace {

struct BenchVerifyOptions {
  std::string problem = "mjcf/problems/seed.json";
  int runs = 50;
  double r = 0.0;  // blend radius: > 0 also certifies the blended corners
  bool json = false;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

int RunBenchVerify(const BenchVerifyOptions& options) {
  const Problem problem = LoadProblem(options.problem);
  const auto scene = Scene::Load(problem.scene_path, problem.scene_options);
  std::vector<double> ms, checks;
  double worst = 0;
  int verified = 0;
  for (int run = 0; run < options.runs; ++run) {
    PlannerOptions po;
    po.seed = static_cast<std::uint64_t>(run + 1);
    const PlanResult plan = PlanPath("rrt-connect", scene, problem.start, problem.goal, po);
    if (plan.status != PlanStatus::kSolved) continue;
    const auto t0 = std::chrono::steady_clock::now();
    VerifyOptions vo;
    vo.move.r = options.r;
    const VerifyReport r = Verify(scene, plan.path, vo);
    const double elapsed =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ms.push_back(elapsed);
    worst = std::max(worst, elapsed);
    checks.push_back(static_cast<double>(r.checks));
    verified += r.verified;
  }
  const nlohmann::ordered_json out = {
      {"problem", options.problem},     {"r", options.r},          {"paths", ms.size()},
      {"verified", verified},           {"median_ms", Median(ms)}, {"max_ms", worst},
      {"median_checks", Median(checks)}};
  if (options.json) {
    PrintJson(out);
  } else {
    std::printf(
        "%s (r = %g m): %zu paths, %d verified, verification median %.2f ms (max %.2f), %.0f "
        "checks\n",
        options.problem.c_str(), options.r, ms.size(), verified, Median(ms), worst, Median(checks));
  }
  return kExitOk;
}

}  // namespace

void RegisterBenchVerify(CLI::App& bench, Commands& commands) {
  auto options = std::make_shared<BenchVerifyOptions>();
  CLI::App* app = bench.add_subcommand(
      "verify", "Verification time and checks for planned paths (rrt-connect, seeds 1..N)");
  app->add_option("--problem", options->problem, "Problem JSON")->capture_default_str();
  app->add_option("--runs", options->runs, "Paths (seeds 1..N)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app->add_option("--r", options->r, "Blend radius [m]: also certify the blended corners")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  app->add_flag("--json", options->json, "Print the figures as JSON");
  app->footer(
      "Examples:\n  urplan bench verify --problem mjcf/problems/seed.json --runs 50\n"
      "  urplan bench verify --problem mjcf/problems/shelf.json --r 0.02");
  commands.push_back({app, [options] { return RunBenchVerify(*options); }});
}

}  // namespace urplan::cli
