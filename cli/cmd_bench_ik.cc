// urplan bench ik: inverse kinematics per pose, the closed form (its raw branches, and every
// checked solution) and the numeric solver (per solution found), on poses of random
// configurations within the limits.
#include <chrono>
#include <cstdio>
#include <random>

#include "cli/cli.h"
#include "src/app/ik.h"
#include "src/kinematics/inverse_kinematics.h"

namespace urplan::cli {
namespace {

struct BenchIkOptions {
  std::string scene;
  std::string site;
  SceneFlags scene_flags;
  int poses = 10000;
  int numeric_poses = 200;
  int restarts = 48;
  std::uint64_t seed = 1;
  bool json = false;
};

using Clock = std::chrono::steady_clock;

double MicrosecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

int RunBenchIk(const BenchIkOptions& o) {
  const auto scene = Scene::Load(o.scene, o.scene_flags.options());
  const Tcp frame = TargetFrame(*scene, o.site);
  InverseKinematics ik(scene, frame);
  std::mt19937_64 rng(o.seed);
  std::vector<Pose> poses;
  for (int n = 0; n < o.poses; ++n) {
    poses.push_back(ik.Forward(SampleUniform(*scene, rng)));
  }
  nlohmann::ordered_json out = {
      {"scene", scene->path()}, {"site", frame.name}, {"closed_form", ik.closed_form()}};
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
  }
  // The numeric solver on the first poses.
  IkOptions numeric;
  numeric.force_numeric = true;
  numeric.copies = false;
  numeric.restarts = o.restarts;
  const int n = std::min<int>(o.numeric_poses, poses.size());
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
  out["numeric_restarts"] = o.restarts;
  out["numeric_ms_per_pose"] = us / 1000.0 / std::max(n, 1);
  out["numeric_solutions_per_pose"] = static_cast<double>(found) / std::max(n, 1);
  out["numeric_ms_per_solution"] = found > 0 ? us / 1000.0 / found : 0.0;
  out["numeric_newton_steps_per_pose"] = static_cast<double>(iterations) / std::max(n, 1);
  out["numeric_us_per_newton_step"] = iterations > 0 ? us / iterations : 0.0;
  if (sink == -1) std::puts("");
  if (o.json) {
    PrintJson(out);
  } else {
    std::printf("urplan bench ik: %s, %s\n", scene->path().c_str(), frame.name.c_str());
    if (ik.closed_form()) {
      std::printf(
          "  closed form: %.2f us per pose (raw branches %.2f us; with 2 pi copies %.2f us), "
          "%.2f solutions per pose (%.1f with copies), %zu poses\n",
          out["closed_form_us_per_pose"].get<double>(),
          out["closed_form_branches_us_per_pose"].get<double>(),
          out["closed_form_with_copies_us_per_pose"].get<double>(),
          out["solutions_per_pose"].get<double>(),
          out["solutions_with_copies_per_pose"].get<double>(), poses.size());
    } else {
      std::printf("  closed form: not this arm (%s)\n", ik.structure_note().c_str());
    }
    std::printf(
        "  numeric: %.3f ms per solution, %.2f ms per pose, %.2f solutions per pose from %d "
        "starts, %.0f Newton steps per pose at %.2f us, %d poses\n",
        out["numeric_ms_per_solution"].get<double>(), out["numeric_ms_per_pose"].get<double>(),
        out["numeric_solutions_per_pose"].get<double>(), o.restarts + 1,
        out["numeric_newton_steps_per_pose"].get<double>(),
        out["numeric_us_per_newton_step"].get<double>(), n);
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
  app->add_option("--scene", o->scene, "MJCF or URDF scene file")->required();
  app->add_option("--site", o->site, "The frame to place (default: --tcp)");
  app->add_option("--poses", o->poses, "Random poses for the closed form")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  app->add_option("--numeric-poses", o->numeric_poses, "How many of them the numeric solver runs")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  app->add_option("--restarts", o->restarts, "Numeric solver: random starts after the first")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app->add_option("--seed", o->seed, "Seed of the random configurations")->capture_default_str();
  app->add_flag("--json", o->json, "Print the figures as JSON");
  o->scene_flags.Add(app);
  app->footer(
      "Examples:\n"
      "  urplan bench ik --scene mjcf/scenes/seed_workspace.xml\n"
      "  urplan bench ik --scene tests/data/offset_arm/offset_arm.xml   (numeric only)");
  commands.push_back({app, [o] { return RunBenchIk(*o); }});
}

}  // namespace urplan::cli
