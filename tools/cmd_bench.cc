// urplan bench: benchmarks that print figures. `bench checker` measures validity checks per
// second of CollisionChecker::IsValid against the floor of bare mj_kinematics + mj_collision on
// the same random configurations.
#include <chrono>
#include <iostream>
#include <random>

#include "tools/cli.h"

namespace urplan::cli {
namespace {

struct BenchCheckerOptions {
  std::string scene;
  SceneFlags scene_flags;
  int configs = 20000;
  std::uint64_t seed = 1;
  double seconds = 1.0;
  bool json = false;
};

using Clock = std::chrono::steady_clock;

// Runs `pass` (one pass over all configurations) until `seconds` have gone by; passes per second.
template <typename Pass>
double PassesPerSecond(double seconds, Pass pass) {
  const auto start = Clock::now();
  int passes = 0;
  double elapsed = 0.0;
  do {
    pass();
    ++passes;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < seconds);
  return passes / elapsed;
}

int RunBenchChecker(const BenchCheckerOptions& options) {
  const auto scene = Scene::Load(options.scene, options.scene_flags.options());
  const mjModel* m = scene->model();
  std::mt19937_64 rng(options.seed);
  std::vector<JointVector> configs(options.configs);
  for (auto& q : configs) {
    for (int i = 0; i < kArmJoints; ++i) {
      q[i] = std::uniform_real_distribution<double>(scene->lower()[i], scene->upper()[i])(rng);
    }
  }

  CollisionChecker checker(scene);
  int valid = 0;
  for (const auto& q : configs) valid += checker.IsValid(q);

  mjData* d = mj_makeData(m);
  long floor_contacts = 0;
  bool buffer_full = false;
  auto floor_pass = [&] {
    for (const auto& q : configs) {
      scene->SetArmQpos(q, d->qpos);
      mj_kinematics(m, d);
      mj_collision(m, d);
      floor_contacts += d->ncon;
      buffer_full = buffer_full || d->ncon >= m->nconmax;
    }
  };
  int sink = 0;  // keeps the checks observable
  auto checker_pass = [&] {
    for (const auto& q : configs) sink += checker.IsValid(q);
  };
  // Alternate the two, best of three rounds each, so that both see the same machine state.
  double ours = 0.0, floor = 0.0;
  for (int round = 0; round < 3; ++round) {
    ours = std::max(ours, PassesPerSecond(options.seconds / 3, checker_pass));
    floor = std::max(floor, PassesPerSecond(options.seconds / 3, floor_pass));
  }
  mj_deleteData(d);
  if (sink < 0 || floor_contacts < 0) std::cerr << "";
  const double n = static_cast<double>(configs.size());
  nlohmann::ordered_json out = {
      {"scene", scene->path()},
      {"configs", configs.size()},
      {"seed", options.seed},
      {"valid_fraction", valid / n},
      {"pairs", scene->collision_pairs().size()},
      {"checks_per_s", ours * n},
      {"floor_checks_per_s", floor * n},
      {"ratio", ours / floor},
      {"us_per_check", 1e6 / (ours * n)},
      {"floor_us_per_check", 1e6 / (floor * n)},
  };
  if (buffer_full) {
    std::cerr << "urplan bench: the model's contact buffer (nconmax " << m->nconmax
              << ") filled up: mj_collision missed contacts, so the floor is too fast\n";
  }
  if (options.json) {
    PrintJson(out);
  } else {
    std::cout << "scene " << scene->path() << ": " << configs.size() << " random configurations, "
              << 100.0 * valid / n << " % valid, " << scene->collision_pairs().size()
              << " geom pairs\n"
              << "CollisionChecker::IsValid       " << ours * n << " checks/s ("
              << 1e6 / (ours * n) << " us)\n"
              << "mj_kinematics + mj_collision    " << floor * n << " checks/s ("
              << 1e6 / (floor * n) << " us)\n"
              << "ratio " << ours / floor << "\n";
  }
  return kExitOk;
}

}  // namespace

void RegisterBench(CLI::App& root, Commands& commands) {
  CLI::App* bench = root.add_subcommand("bench", "Benchmarks that print figures");
  bench->require_subcommand(1);
  auto options = std::make_shared<BenchCheckerOptions>();
  CLI::App* app = bench->add_subcommand(
      "checker", "Validity checks per second: CollisionChecker vs bare mj_kinematics+mj_collision");
  app->add_option("--scene", options->scene, "MJCF scene file")->required();
  options->scene_flags.Add(app);
  app->add_option("--configs", options->configs, "Random configurations per pass")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  app->add_option("--seed", options->seed, "Seed of the random configurations")
      ->capture_default_str();
  app->add_option("--seconds", options->seconds, "Measuring time in all")
      ->check(CLI::Range(0.01, 600.0))
      ->capture_default_str();
  app->add_flag("--json", options->json, "Print the figures as JSON");
  app->footer("Example:\n  urplan bench checker --scene mjcf/scenes/seed_workspace.xml --json");
  commands.push_back({app, [options] { return RunBenchChecker(*options); }});
}

}  // namespace urplan::cli
