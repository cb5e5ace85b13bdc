// urplan bench: benchmarks that print figures. `bench checker` measures validity checks per
// second of CollisionChecker::IsValid against the floor of bare mj_kinematics + mj_collision on
// the same random configurations, and the certifier's distance queries (every pair's sound
// distance bound up to 0.2 m) against MuJoCo's narrow phase at that margin.
#include <array>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>

#include "cli/cli.h"
#include "src/model/mujoco_ptr.h"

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

struct Rates {
  double ours = 0.0;   // CollisionChecker::IsValid, checks per second
  double floor = 0.0;  // mj_kinematics + mj_collision, checks per second
  // Distances of every pair up to kDistanceCap, as the certifier asks for them: urplan's sound
  // bounds, and MuJoCo's narrow phase at that margin (what urplan used before: not a distance
  // for most pair types, docs/PITFALLS.md), configurations per second.
  double distances = 0.0;
  double margin_floor = 0.0;
  bool buffer_full = false;
};

constexpr double kDistanceCap = 0.2;

// Measures both on the same configurations, alternating, best of three rounds each.
Rates Measure(const std::shared_ptr<const Scene>& scene, const std::vector<JointVector>& configs,
              double seconds) {
  const mjModel* m = scene->model();
  CollisionChecker checker(scene);
  const DataPtr data = MakeData(m);
  mjData* d = data.get();
  Rates rates;
  long sink = 0;  // keeps the results observable
  auto ours = [&] {
    for (const auto& q : configs) sink += checker.IsValid(q);
  };
  auto floor = [&] {
    for (const auto& q : configs) {
      scene->SetArmQpos(q, d->qpos);
      mj_kinematics(m, d);
      mj_collision(m, d);
      sink += d->ncon;
      rates.buffer_full = rates.buffer_full || d->ncon >= m->nconmax;
    }
  };
  std::vector<double> distances;
  auto measure = [&] {
    for (const auto& q : configs) {
      checker.PairDistances(q, kDistanceCap, &distances);
      sink += distances.empty() ? 0 : distances[0] > 0;
    }
  };
  std::array<mjContact, mjMAXCONPAIR> contacts;
  auto margin_floor = [&] {
    for (const auto& q : configs) {
      scene->SetArmQpos(q, d->qpos);
      mj_kinematics(m, d);
      for (const GeomPair& pair : scene->collision_pairs()) {
        sink += pair.collide(m, d, contacts.data(), pair.geom1, pair.geom2, kDistanceCap);
      }
    }
  };
  const double n = static_cast<double>(configs.size());
  for (int round = 0; round < 3; ++round) {
    rates.ours = std::max(rates.ours, n * PassesPerSecond(seconds / 12, ours));
    rates.floor = std::max(rates.floor, n * PassesPerSecond(seconds / 12, floor));
    rates.distances = std::max(rates.distances, n * PassesPerSecond(seconds / 12, measure));
    rates.margin_floor =
        std::max(rates.margin_floor, n * PassesPerSecond(seconds / 12, margin_floor));
  }
  if (sink < 0) std::cerr << "";
  return rates;
}

int RunBenchChecker(const BenchCheckerOptions& options) {
  const auto scene = Scene::Load(options.scene, options.scene_flags.options());
  std::mt19937_64 rng(options.seed);
  std::vector<JointVector> configs(options.configs), valid_configs;
  CollisionChecker checker(scene);
  for (auto& q : configs) {
    for (int i = 0; i < kArmJoints; ++i) {
      q[i] = std::uniform_real_distribution<double>(scene->lower()[i], scene->upper()[i])(rng);
    }
    if (checker.IsValid(q)) valid_configs.push_back(q);
  }
  // Random configurations (most end at the first colliding pair), then valid ones only (every
  // pair is looked at: the case that planners' edge checks mostly hit).
  const Rates all = Measure(scene, configs, options.seconds);
  const Rates valid =
      valid_configs.empty() ? Rates{} : Measure(scene, valid_configs, options.seconds);
  if (all.buffer_full || valid.buffer_full) {
    std::cerr << "urplan bench: the model's contact buffer (nconmax " << scene->model()->nconmax
              << ") filled up: mj_collision missed contacts, so the floor is too fast\n";
  }
  auto ratio = [](const Rates& r) { return r.floor > 0 ? r.ours / r.floor : 0.0; };
  nlohmann::ordered_json out = {
      {"scene", scene->path()},
      {"configs", configs.size()},
      {"seed", options.seed},
      {"valid_fraction", static_cast<double>(valid_configs.size()) / configs.size()},
      {"pairs", scene->collision_pairs().size()},
      {"checks_per_s", all.ours},
      {"floor_checks_per_s", all.floor},
      {"ratio", ratio(all)},
      {"valid_checks_per_s", valid.ours},
      {"valid_floor_checks_per_s", valid.floor},
      {"valid_ratio", ratio(valid)},
      {"distance_cap", kDistanceCap},
      {"distances_per_s", all.distances},
      {"margin_floor_per_s", all.margin_floor},
      {"valid_distances_per_s", valid.distances},
      {"valid_margin_floor_per_s", valid.margin_floor},
  };
  if (options.json) {
    PrintJson(out);
    return kExitOk;
  }
  auto line = [](const char* what, double rate) {
    std::printf("  %-32s %10.0f checks/s  %6.2f us/check\n", what, rate,
                rate > 0 ? 1e6 / rate : 0.0);
  };
  std::printf("scene %s: %zu geom pairs\n", scene->path().c_str(), scene->collision_pairs().size());
  std::printf("%zu random configurations (%.1f %% valid):\n", configs.size(),
              100.0 * valid_configs.size() / configs.size());
  line("CollisionChecker::IsValid", all.ours);
  line("mj_kinematics + mj_collision", all.floor);
  std::printf("  ratio %.2f\n", ratio(all));
  line("PairDistances (sound, 0.2 m cap)", all.distances);
  line("MuJoCo narrow phase, margin 0.2", all.margin_floor);
  std::printf("%zu valid configurations only:\n", valid_configs.size());
  line("CollisionChecker::IsValid", valid.ours);
  line("mj_kinematics + mj_collision", valid.floor);
  std::printf("  ratio %.2f\n", ratio(valid));
  line("PairDistances (sound, 0.2 m cap)", valid.distances);
  line("MuJoCo narrow phase, margin 0.2", valid.margin_floor);
  return kExitOk;
}

}  // namespace

void RegisterBench(CLI::App& root, Commands& commands) {
  CLI::App* bench = root.add_subcommand("bench", "Benchmarks that print figures");
  bench->require_subcommand(0, 1);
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
