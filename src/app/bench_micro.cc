// The micro benchmarks of src/app/bench_micro.h: the collision checker against MuJoCo's floor,
// verification of planned paths, and inverse kinematics.
#include "src/app/bench_micro.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>

#include "planners/planner.h"
#include "src/app/ik.h"
#include "src/certify/verifier.h"
#include "src/collision/collision_checker.h"
#include "src/core/types.h"
#include "src/kinematics/inverse_kinematics.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/problem.h"

namespace urplan {
namespace {

using Clock = std::chrono::steady_clock;

// Stores what the measured loops summed where the compiler must write it, so that it cannot drop
// their work (a local per call: callers on several threads share nothing).
void Keep(long sink) {
  volatile long kept = sink;
  (void)kept;
}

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
  Keep(sink);
  return rates;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double MicrosecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

}  // namespace

CheckerBenchResult BenchChecker(const CheckerBenchRequest& request) {
  if (request.configs < 1) throw InputError("bench checker: configs must be at least 1");
  if (!(request.seconds > 0) || !std::isfinite(request.seconds)) {
    throw InputError("bench checker: seconds must be a positive number");
  }
  return MeasureChecker(Scene::Load(request.scene, request.scene_options), request);
}

CheckerBenchResult MeasureChecker(const std::shared_ptr<const Scene>& scene,
                                  const CheckerBenchRequest& request) {
  std::mt19937_64 rng(request.seed);
  std::vector<JointVector> configs(request.configs), valid_configs;
  CollisionChecker checker(scene);
  for (auto& q : configs) {
    for (int i = 0; i < kArmJoints; ++i) {
      q[i] = std::uniform_real_distribution<double>(scene->lower()[i], scene->upper()[i])(rng);
    }
    if (checker.IsValid(q)) valid_configs.push_back(q);
  }
  // Random configurations (most end at the first colliding pair), then valid ones only (every
  // pair is looked at: the case that planners' edge checks mostly hit).
  const Rates all = request.valid_only && !valid_configs.empty()
                        ? Rates{}
                        : Measure(scene, configs, request.seconds);
  const Rates valid =
      valid_configs.empty() ? Rates{} : Measure(scene, valid_configs, request.seconds);
  CheckerBenchResult result;
  if (all.buffer_full || valid.buffer_full) {
    result.notes.push_back("the model's contact buffer (nconmax " +
                           std::to_string(scene->model()->nconmax) +
                           ") filled up: mj_collision missed contacts, so the floor is too fast");
  }
  auto ratio = [](const Rates& r) { return r.floor > 0 ? r.ours / r.floor : 0.0; };
  result.valid_configs = valid_configs.size();
  result.figures = {
      {"scene", scene->path()},
      {"configs", configs.size()},
      {"seed", request.seed},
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
  return result;
}

nlohmann::ordered_json BenchVerify(const VerifyBenchRequest& request) {
  if (request.runs < 1) throw InputError("bench verify: runs must be at least 1");
  const Problem problem = LoadProblem(request.problem);
  const auto scene = Scene::Load(problem.scene_path, problem.scene_options);
  std::vector<double> ms, checks;
  double worst = 0;
  int verified = 0;
  for (int run = 0; run < request.runs; ++run) {
    PlannerOptions po;
    po.seed = static_cast<std::uint64_t>(run + 1);
    const PlanResult plan = PlanPath("rrt-connect", scene, problem.start, problem.goal, po);
    if (plan.status != PlanStatus::kSolved) continue;
    const auto t0 = Clock::now();
    VerifyOptions vo;
    vo.move.r = request.r;
    const VerifyReport r = Verify(scene, plan.path, vo);
    const double elapsed = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    ms.push_back(elapsed);
    worst = std::max(worst, elapsed);
    checks.push_back(static_cast<double>(r.checks));
    verified += r.verified;
  }
  return {{"problem", request.problem},     {"r", request.r},          {"paths", ms.size()},
          {"verified", verified},           {"median_ms", Median(ms)}, {"max_ms", worst},
          {"median_checks", Median(checks)}};
}

IkBenchResult BenchIk(const IkBenchRequest& request) {
  if (request.poses < 1) throw InputError("bench ik: poses must be at least 1");
  if (request.numeric_poses < 0) throw InputError("bench ik: numeric poses must not be negative");
  if (request.restarts < 0) throw InputError("bench ik: restarts must not be negative");
  const auto scene = Scene::Load(request.scene, request.scene_options);
  const Tcp frame = TargetFrame(*scene, request.site);
  InverseKinematics ik(scene, frame);
  std::mt19937_64 rng(request.seed);
  std::vector<Pose> poses;
  for (int n = 0; n < request.poses; ++n) {
    poses.push_back(ik.Forward(SampleUniform(*scene, rng)));
  }
  IkBenchResult result;
  nlohmann::ordered_json& out = result.figures;
  out = {{"scene", scene->path()}, {"site", frame.name}, {"closed_form", ik.closed_form()}};
  long sink = 0;
  if (ik.closed_form()) {
    // Best of three passes each: the raw branches (each checked against the forward kinematics),
    // then Solve (every branch checked against the
    // forward kinematics, polished where needed), without and with the 2 pi copies.
    std::array<JointVector, 8> qs;
    std::array<int, 8> branches;
    std::array<bool, 8> reproduces;
    std::vector<std::string> singular;
    std::string message;
    double raw = 1e300, solve = 1e300, copies = 1e300;
    long solutions = 0, with_copies = 0;
    IkOptions plain;
    plain.copies = false;
    for (int pass = 0; pass < 3; ++pass) {
      auto t0 = Clock::now();
      for (const Pose& p : poses) {
        singular.clear();
        sink += ik.ClosedFormBranches(p, JointVector::Zero(), &qs, &branches, &reproduces,
                                      &singular, &message);
      }
      raw = std::min(raw, MicrosecondsSince(t0) / poses.size());
      t0 = Clock::now();
      solutions = 0;
      for (const Pose& p : poses) solutions += ik.Solve(p, plain).solutions.size();
      solve = std::min(solve, MicrosecondsSince(t0) / poses.size());
      t0 = Clock::now();
      with_copies = 0;
      for (const Pose& p : poses) with_copies += ik.Solve(p).solutions.size();
      copies = std::min(copies, MicrosecondsSince(t0) / poses.size());
    }
    out["poses"] = poses.size();
    out["closed_form_branches_us_per_pose"] = raw;
    out["closed_form_us_per_pose"] = solve;
    out["closed_form_with_copies_us_per_pose"] = copies;
    out["solutions_per_pose"] = static_cast<double>(solutions) / poses.size();
    out["solutions_with_copies_per_pose"] = static_cast<double>(with_copies) / poses.size();
  } else {
    result.structure_note = ik.structure_note();
  }
  // The numeric solver on the first poses.
  IkOptions numeric;
  numeric.force_numeric = true;
  numeric.copies = false;
  numeric.restarts = request.restarts;
  const int n = std::min<int>(request.numeric_poses, poses.size());
  long found = 0;
  std::int64_t iterations = 0;
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    const IkOutcome r = ik.Solve(poses[i], numeric);
    found += r.solutions.size();
    iterations += r.iterations;
  }
  const double us = MicrosecondsSince(t0);
  out["numeric_poses"] = n;
  out["numeric_restarts"] = request.restarts;
  out["numeric_ms_per_pose"] = us / 1000.0 / std::max(n, 1);
  out["numeric_solutions_per_pose"] = static_cast<double>(found) / std::max(n, 1);
  out["numeric_ms_per_solution"] = found > 0 ? us / 1000.0 / found : 0.0;
  out["numeric_newton_steps_per_pose"] = static_cast<double>(iterations) / std::max(n, 1);
  out["numeric_us_per_newton_step"] = iterations > 0 ? us / iterations : 0.0;
  Keep(sink);
  return result;
}

}  // namespace urplan
