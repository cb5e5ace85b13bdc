// urplan bench ik: prints what BenchIk (src/app/bench_micro.h) measures, inverse kinematics per
// pose, the closed form (its raw branches, and every checked solution) and the numeric solver (per
// solution found), on poses of random configurations within the limits.
#include <cstdio>

#include "cli/cli.h"
#include "src/app/bench_micro.h"

namespace urplan::cli {
namespace {

struct BenchIkOptions {
  IkBenchRequest request;
  SceneFlags scene_flags;
  bool json = false;
};

int RunBenchIk(const BenchIkOptions& o) {
  IkBenchRequest request = o.request;
  request.scene_options = o.scene_flags.options();
  const IkBenchResult result = BenchIk(request);
  const nlohmann::ordered_json& out = result.figures;
  if (o.json) {
    PrintJson(out);
  } else {
    std::printf("urplan bench ik: %s, %s\n", out["scene"].get<std::string>().c_str(),
                out["site"].get<std::string>().c_str());
    if (out["closed_form"].get<bool>()) {
      std::printf(
          "  closed form: %.2f us per pose (raw branches %.2f us; with 2 pi copies %.2f us), "
          "%.2f solutions per pose (%.1f with copies), %zu poses\n",
          out["closed_form_us_per_pose"].get<double>(),
          out["closed_form_branches_us_per_pose"].get<double>(),
          out["closed_form_with_copies_us_per_pose"].get<double>(),
          out["solutions_per_pose"].get<double>(),
          out["solutions_with_copies_per_pose"].get<double>(), out["poses"].get<std::size_t>());
    } else {
      std::printf("  closed form: not this arm (%s)\n", result.structure_note.c_str());
    }
    std::printf(
        "  numeric: %.3f ms per solution, %.2f ms per pose, %.2f solutions per pose from %d "
        "starts, %.0f Newton steps per pose at %.2f us, %d poses\n",
        out["numeric_ms_per_solution"].get<double>(), out["numeric_ms_per_pose"].get<double>(),
        out["numeric_solutions_per_pose"].get<double>(), out["numeric_restarts"].get<int>() + 1,
        out["numeric_newton_steps_per_pose"].get<double>(),
        out["numeric_us_per_newton_step"].get<double>(), out["numeric_poses"].get<int>());
  }
  return kExitOk;
}

}  // namespace

void RegisterBenchIk(CLI::App& bench, Commands& commands) {
  auto o = std::make_shared<BenchIkOptions>();
  CLI::App* app = bench.add_subcommand(
      "ik",
      "Inverse kinematics: microseconds per pose (closed form), milliseconds per solution "
      "(numeric)");
  app->add_option("--scene", o->request.scene, "MJCF or URDF scene file")->required();
  app->add_option("--site", o->request.site, "The frame to place (default: --tcp)");
  app->add_option("--poses", o->request.poses, "Random poses for the closed form")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  app->add_option("--numeric-poses", o->request.numeric_poses,
                  "How many of them the numeric solver runs")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  app->add_option("--restarts", o->request.restarts,
                  "Numeric solver: random starts after the first")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app->add_option("--seed", o->request.seed, "Seed of the random configurations")
      ->capture_default_str();
  app->add_flag("--json", o->json, "Print the figures as JSON");
  o->scene_flags.Add(app);
  app->footer(
      "Examples:\n"
      "  urplan bench ik --scene mjcf/scenes/seed_workspace.xml\n"
      "  urplan bench ik --scene tests/data/offset_arm/offset_arm.xml   (numeric only)");
  commands.push_back({app, [o] { return RunBenchIk(*o); }});
}

}  // namespace urplan::cli
