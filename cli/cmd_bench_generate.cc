// urplan bench generate: a random benchmark problem (src/app/bench_generate.h decides; this
// prints).
#include "cli/cli.h"
#include "src/app/bench_generate.h"

namespace urplan::cli {
namespace {

int RunGenerate(const GenerateOptions& o) {
  const GeneratedProblem g = GenerateProblem(o);
  PrintJson({{"scene", g.scene}, {"problem", g.problem}});
  return kExitOk;
}

}  // namespace

void RegisterBenchGenerate(CLI::App& bench, Commands& commands) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* app = bench.add_subcommand(
      "generate", "A random problem: K capsules around the robot, a valid start and goal");
  app->add_option("--seed", o->seed, "Seed")->capture_default_str();
  app->add_option("--obstacles", o->obstacles, "Capsules besides the table")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app->add_option("--out", o->out, "Folder for random_SEED.xml and random_SEED.json")->required();
  app->add_option("--robot", o->robot, "Robot MJCF")->capture_default_str();
  app->add_option("--scene", o->scene, "Use this scene; only pick start and goal");
  app->add_option("--start-box", o->start_box, "TCP box for the start: x0,y0,z0,x1,y1,z1");
  app->add_option("--goal-box", o->goal_box, "TCP box for the goal: x0,y0,z0,x1,y1,z1");
  app->add_option("--clearance", o->clearance, "Clearance of start and goal [m]")
      ->capture_default_str();
  app->add_flag(
      "!--any", o->solvable,
      "Accept start and goal without checking that RRT-Connect connects them (within 20000 "
      "iterations)");
  app->footer(
      "Example:\n  urplan bench generate --seed 7 --obstacles 15 --out mjcf/problems/generated");
  commands.push_back({app, [o] { return RunGenerate(*o); }});
}

}  // namespace urplan::cli
