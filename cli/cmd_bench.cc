// urplan bench: benchmarks that print figures, and the registration of all its subcommands.
// `bench checker` prints what BenchChecker (src/app/bench_micro.h) measures: validity checks per
// second of CollisionChecker::IsValid against the floor of bare mj_kinematics + mj_collision on
// the same random configurations, and the certifier's distance queries (every pair's sound
// distance bound up to 0.2 m) against MuJoCo's narrow phase at that margin.
#include <cstdio>
#include <iostream>

#include "cli/cli.h"
#include "src/app/bench_micro.h"

namespace urplan::cli {
namespace {

struct BenchCheckerOptions {
  CheckerBenchRequest request;
  SceneFlags scene_flags;
  bool json = false;
};

int RunBenchChecker(const BenchCheckerOptions& options) {
  CheckerBenchRequest request = options.request;
  request.scene_options = options.scene_flags.options();
  const CheckerBenchResult result = BenchChecker(request);
  for (const std::string& note : result.notes) std::cerr << "urplan bench: " << note << "\n";
  const nlohmann::ordered_json& out = result.figures;
  if (options.json) {
    PrintJson(out);
    return kExitOk;
  }
  auto line = [&out](const char* what, const char* key) {
    const double rate = out[key].get<double>();
    std::printf("  %-32s %10.0f checks/s  %6.2f us/check\n", what, rate,
                rate > 0 ? 1e6 / rate : 0.0);
  };
  const auto configs = out["configs"].get<std::size_t>();
  std::printf("scene %s: %zu geom pairs\n", out["scene"].get<std::string>().c_str(),
              out["pairs"].get<std::size_t>());
  std::printf("%zu random configurations (%.1f %% valid):\n", configs,
              100.0 * result.valid_configs / configs);
  line("CollisionChecker::IsValid", "checks_per_s");
  line("mj_kinematics + mj_collision", "floor_checks_per_s");
  std::printf("  ratio %.2f\n", out["ratio"].get<double>());
  line("PairDistances (sound, 0.2 m cap)", "distances_per_s");
  line("MuJoCo narrow phase, margin 0.2", "margin_floor_per_s");
  std::printf("%zu valid configurations only:\n", result.valid_configs);
  line("CollisionChecker::IsValid", "valid_checks_per_s");
  line("mj_kinematics + mj_collision", "valid_floor_checks_per_s");
  std::printf("  ratio %.2f\n", out["valid_ratio"].get<double>());
  line("PairDistances (sound, 0.2 m cap)", "valid_distances_per_s");
  line("MuJoCo narrow phase, margin 0.2", "valid_margin_floor_per_s");
  return kExitOk;
}

}  // namespace

void RegisterBench(CLI::App& root, Commands& commands) {
  CLI::App* bench = root.add_subcommand("bench", "Benchmarks that print figures");
  bench->require_subcommand(0, 1);
  auto options = std::make_shared<BenchCheckerOptions>();
  CLI::App* app = bench->add_subcommand(
      "checker", "Validity checks per second: CollisionChecker vs bare mj_kinematics+mj_collision");
  app->add_option("--scene", options->request.scene, "MJCF scene file")->required();
  options->scene_flags.Add(app);
  app->add_option("--configs", options->request.configs, "Random configurations per pass")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  app->add_option("--seed", options->request.seed, "Seed of the random configurations")
      ->capture_default_str();
  app->add_option("--seconds", options->request.seconds, "Measuring time in all")
      ->check(CLI::Range(0.01, 600.0))
      ->capture_default_str();
  app->add_flag("--json", options->json, "Print the figures as JSON");
  app->footer("Example:\n  urplan bench checker --scene mjcf/scenes/seed_workspace.xml --json");
  commands.push_back({app, [options] { return RunBenchChecker(*options); }});
  RegisterBenchPlan(*bench, commands);
  RegisterBenchVerify(*bench, commands);
  RegisterBenchIk(*bench, commands);
  RegisterBenchGenerate(*bench, commands);
#ifdef URPLAN_HAVE_RENDER
  RegisterBenchPlay(*bench, commands);
#endif
  RegisterBenchSuite(*bench, commands);  // last: it runs when no subcommand was given
}

}  // namespace urplan::cli
