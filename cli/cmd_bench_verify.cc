// urplan bench verify: prints what BenchVerify (src/app/bench_micro.h) measures, the verification
// time and checks for post-processed paths (rrt-connect, seeds 1..N) of a problem.
#include <cstdio>

#include "cli/cli.h"
#include "src/app/bench_micro.h"

namespace urplan::cli {
namespace {

struct BenchVerifyOptions {
  VerifyBenchRequest request;
  bool json = false;
};

int RunBenchVerify(const BenchVerifyOptions& options) {
  const nlohmann::ordered_json out = BenchVerify(options.request);
  if (options.json) {
    PrintJson(out);
  } else {
    std::printf(
        "%s (r = %g m): %zu paths, %d verified, verification median %.2f ms (max %.2f), %.0f "
        "checks\n",
        out["problem"].get<std::string>().c_str(), out["r"].get<double>(),
        out["paths"].get<std::size_t>(), out["verified"].get<int>(), out["median_ms"].get<double>(),
        out["max_ms"].get<double>(), out["median_checks"].get<double>());
  }
  return kExitOk;
}

}  // namespace

void RegisterBenchVerify(CLI::App& bench, Commands& commands) {
  auto options = std::make_shared<BenchVerifyOptions>();
  CLI::App* app = bench.add_subcommand(
      "verify", "Verification time and checks for planned paths (rrt-connect, seeds 1..N)");
  app->add_option("--problem", options->request.problem, "Problem JSON")->capture_default_str();
  app->add_option("--runs", options->request.runs, "Paths (seeds 1..N)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app->add_option("--r", options->request.r, "Blend radius [m]: also certify the blended corners")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  app->add_flag("--json", options->json, "Print the figures as JSON");
  app->footer(
      "Examples:\n  urplan bench verify --problem mjcf/problems/seed.json --runs 50\n"
      "  urplan bench verify --problem mjcf/problems/shelf.json --r 0.02");
  commands.push_back({app, [options] { return RunBenchVerify(*options); }});
}

}  // namespace urplan::cli
