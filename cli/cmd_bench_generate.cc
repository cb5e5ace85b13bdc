// urplan bench generate: a random benchmark problem: a scene of K random capsules around the
// robot (on the seed workspace's table), and a start and goal that are valid with clearance and
// not joined by a free straight line. Or, for a given scene, start and goal whose TCP lies in
// given boxes.
#include <cstdio>
#include <filesystem>
#include <random>

#include "cli/cli.h"
#include "planners/planner.h"
#include "src/certify/motion_validator.h"
#include "src/collision/collision_checker.h"
#include "src/core/joint_input.h"
#include "src/edit/new_scene.h"
#include "src/kinematics/kinematics.h"
#include "src/platform/atomic_file.h"

namespace urplan::cli {
namespace {

namespace fs = std::filesystem;

struct GenerateOptions {
  std::uint64_t seed = 1;
  int obstacles = 12;
  std::string out, scene, robot = "mjcf/ur5.xml", start_box, goal_box;
  double clearance = 0.01;
  int tries = 200000;
  bool solvable = true;
};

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

int RunGenerate(const GenerateOptions& o) {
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
      // Start and goal in one free region: RRT-Connect finds a path within a second.
      PlannerOptions po;
      po.seed = o.seed;
      po.time_limit = 1.0;
      if (PlanPath("rrt-connect", scene, *start, *goal, po).status != PlanStatus::kSolved) continue;
    }
    nlohmann::ordered_json problem = {
        {"scene", fs::relative(fs::absolute(scene_path), fs::absolute(o.out)).string()},
        {"start", JointsJson(*start)},
        {"goal", JointsJson(*goal)},
        {"generated", {{"seed", o.seed}, {"obstacles", o.obstacles}, {"clearance", o.clearance}}}};
    const std::string problem_path = (fs::path(o.out) / (name + ".json")).string();
    WriteFileAtomically(problem_path, problem.dump(2) + "\n");
    PrintJson({{"scene", scene_path}, {"problem", problem_path}});
    return kExitOk;
  }
  if (!scene_text.empty()) fs::remove(scene_path);
  throw InputError("no valid start and goal found (clearance " + std::to_string(o.clearance) +
                   " m" + (o.start_box.empty() && o.goal_box.empty() ? "" : ", in the boxes") +
                   "); try another seed or fewer obstacles");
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
  app->add_flag("!--any", o->solvable,
                "Accept start and goal without checking that RRT-Connect connects them in 1 s");
  app->footer(
      "Example:\n  urplan bench generate --seed 7 --obstacles 15 --out mjcf/problems/generated");
  commands.push_back({app, [o] { return RunGenerate(*o); }});
}

}  // namespace urplan::cli
