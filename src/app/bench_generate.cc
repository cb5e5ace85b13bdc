// urplan bench generate's problems (src/app/bench_generate.h).
#include "src/app/bench_generate.h"

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "planners/planner.h"
#include "src/certify/motion_validator.h"
#include "src/collision/collision_checker.h"
#include "src/core/joint_input.h"
#include "src/edit/new_scene.h"
#include "src/io/trajectory_file.h"
#include "src/kinematics/kinematics.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(-1e9), hi = Eigen::Vector3d::Constant(1e9);
  bool Contains(const Eigen::Vector3d& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
};

Box ParseBox(const std::string& text, const std::string& what) {
  Box b;
  if (text.empty()) return b;
  const std::vector<double> v = ParseNumbers(text, what);
  if (v.size() != 6) throw InputError(what + " needs 6 numbers: x0,y0,z0,x1,y1,z1");
  b.lo = {std::min(v[0], v[3]), std::min(v[1], v[4]), std::min(v[2], v[5])};
  b.hi = {std::max(v[0], v[3]), std::max(v[1], v[4]), std::max(v[2], v[5])};
  return b;
}

}  // namespace

GeneratedProblem GenerateProblem(const GenerateOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  CreateFolder(o.out);
  const std::string name = "random_" + std::to_string(o.seed);
  std::string scene_path = o.scene;
  std::string scene_text;
  if (scene_path.empty()) {
    if (!fs::exists(o.robot)) {
      throw InputError("--robot " + o.robot +
                       " does not exist (the default is relative to the urplan folder: run from "
                       "there or give --robot)");
    }
    if (o.obstacles < 0 || o.obstacles > 1000) throw InputError("--obstacles must be 0..1000");
    // The table of the seed workspace, then K capsules in the arm's reach, clear of its base.
    std::vector<Capsule> capsules = {{"obs_table", {-0.6, 0, -0.49}, {0.6, 0, -0.49}, 0.5}};
    while (static_cast<int>(capsules.size()) < o.obstacles + 1) {
      const double r = 0.25 + 0.55 * unit(rng), a = 2 * kPi * unit(rng);
      const Eigen::Vector3d centre(r * std::cos(a), r * std::sin(a), 0.05 + 0.8 * unit(rng));
      Eigen::Vector3d axis(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
      axis.normalize();
      const double half = 0.05 + 0.2 * unit(rng);
      Capsule c{"obs_" + std::to_string(capsules.size()), centre - half * axis,
                centre + half * axis, 0.02 + 0.04 * unit(rng)};
      // Clear of the base and shoulder: the vertical line above the mount.
      const Eigen::Vector3d p = c.from, d = c.to - c.from;
      double closest = 1e9;
      for (int k = 0; k <= 20; ++k) {
        const Eigen::Vector3d q = p + d * (k / 20.0);
        if (q.z() < 0.6) closest = std::min(closest, std::hypot(q.x(), q.y()));
      }
      if (closest - c.radius < 0.2) continue;
      capsules.push_back(c);
    }
    scene_path = (fs::path(o.out) / (name + ".xml")).string();
    scene_text = NewScene(o.robot, scene_path, capsules, 0.0, Eigen::Vector3d::Zero());
    WriteFileAtomically(scene_path, scene_text);
  }
  const auto scene = Scene::Load(scene_path);
  CollisionChecker checker(scene);
  Kinematics kinematics(scene);
  MotionValidator line(checker, kPi / 180.0);
  const Box start_box = ParseBox(o.start_box, "--start-box"),
            goal_box = ParseBox(o.goal_box, "--goal-box");
  auto sample = [&](const Box& box) {
    for (int t = 0; t < o.tries; ++t) {
      const JointVector q = SampleUniform(*scene, rng);
      if (!box.Contains(kinematics.TcpPose(q).pos)) continue;
      if (checker.Clearance(q) >= o.clearance) return std::optional<JointVector>(q);
    }
    return std::optional<JointVector>();
  };
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const auto start = sample(start_box), goal = sample(goal_box);
    if (!start || !goal) break;
    if (line.Valid(*start, *goal)) continue;  // a free straight line is no problem
    if (o.solvable) {
      // Start and goal in one free region: RRT-Connect finds a path within kSolvableIterations
      // (a budget, not seconds: the same seed gives the same problem on any machine).
      PlannerOptions po;
      po.seed = o.seed;
      po.max_iterations = kSolvableIterations;
      po.time_limit = 3600;  // a safety net only
      if (PlanPath("rrt-connect", scene, *start, *goal, po).status != PlanStatus::kSolved) continue;
    }
    nlohmann::ordered_json problem = {
        {"scene", fs::relative(fs::absolute(scene_path), fs::absolute(o.out)).string()},
        {"start", JointsJson(*start)},
        {"goal", JointsJson(*goal)},
        {"generated", {{"seed", o.seed}, {"obstacles", o.obstacles}, {"clearance", o.clearance}}}};
    const std::string problem_path = (fs::path(o.out) / (name + ".json")).string();
    WriteFileAtomically(problem_path, problem.dump(2) + "\n");
    return {scene_path, problem_path};
  }
  if (!scene_text.empty()) fs::remove(scene_path);
  throw InputError("no valid start and goal found (clearance " + std::to_string(o.clearance) +
                   " m" + (o.start_box.empty() && o.goal_box.empty() ? "" : ", in the boxes") +
                   "); try another seed or fewer obstacles");
}

}  // namespace urplan
