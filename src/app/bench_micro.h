// The micro benchmarks behind `urplan bench checker`, `bench verify` and `bench ik`: what each
// measures, as a request and a function that returns the figures (the document the command
// prints with --json) and what its text output needs besides. Nothing here prints; the front end
// does (cli/cmd_bench.cc, cli/cmd_bench_verify.cc, cli/cmd_bench_ik.cc). `bench play`, which needs
// the renderer, is in src/app/bench_play.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/model/scene.h"

namespace urplan {

// bench checker: validity checks per second of CollisionChecker::IsValid against the floor of bare
// mj_kinematics + mj_collision on the same random configurations, and the certifier's distance
// queries (every pair's sound distance bound up to 0.2 m) against MuJoCo's narrow phase at that
// margin; on all the configurations, then on the valid ones only.
struct CheckerBenchRequest {
  std::string scene;           // MJCF or URDF file
  SceneOptions scene_options;  // as Scene::Load takes them
  int configs = 20000;         // random configurations per pass (>= 1)
  std::uint64_t seed = 1;      // of the random configurations
  double seconds = 1.0;        // measuring time in all (> 0), split over both sets
  // Only the valid configurations (the random ones too where none is valid): the figures of
  // all of them are then 0.
  bool valid_only = false;
};

struct CheckerBenchResult {
  // {"scene", "configs", "seed", "valid_fraction", "pairs", "checks_per_s", "floor_checks_per_s",
  //  "ratio", "valid_checks_per_s", "valid_floor_checks_per_s", "valid_ratio", "distance_cap",
  //  "distances_per_s", "margin_floor_per_s", "valid_distances_per_s",
  //  "valid_margin_floor_per_s"}: rates in checks (configurations) per second, the ratios ours
  //  over the floor (0 when the floor is 0); the valid_* figures are 0 when no configuration
  //  was valid.
  nlohmann::ordered_json figures;
  std::size_t valid_configs = 0;  // how many of the configurations were valid
  // Warnings for the user: the model's contact buffer filled up (the floor is then too fast).
  std::vector<std::string> notes;
};

// Loads the scene, draws the configurations and measures (best of three rounds each, the time
// split evenly). InputError for a scene that cannot be loaded or a bad request.
CheckerBenchResult BenchChecker(const CheckerBenchRequest& request);
// The same on a scene already loaded (request.scene and scene_options unused): `urplan bench`
// measures each problem's scene so.
CheckerBenchResult MeasureChecker(const std::shared_ptr<const Scene>& scene,
                                  const CheckerBenchRequest& request);

// bench verify: verification time and checks of post-processed rrt-connect paths, seeds 1..runs,
// of a problem.
struct VerifyBenchRequest {
  std::string problem = "mjcf/problems/seed.json";
  int runs = 50;   // paths (seeds 1..runs, >= 1)
  double r = 0.0;  // blend radius [m]: > 0 also certifies the blended corners
};

// {"problem", "r", "paths" (the runs solved), "verified" (of those), "median_ms", "max_ms",
//  "median_checks"}: the median is the upper one of an even count, 0 when no run was solved.
// InputError for a problem that cannot be loaded or a bad request.
nlohmann::ordered_json BenchVerify(const VerifyBenchRequest& request);

// bench ik: inverse kinematics per pose, the closed form (its raw branches, and every checked
// solution, without and with the 2 pi copies) and the numeric solver (per solution found), on
// poses of random configurations within the limits.
struct IkBenchRequest {
  std::string scene;           // MJCF or URDF file
  std::string site;            // the frame to place; empty: the scene's TCP
  SceneOptions scene_options;  // as Scene::Load takes them
  int poses = 10000;           // random poses for the closed form (>= 1)
  int numeric_poses = 200;     // how many of them (the first) the numeric solver runs (>= 0)
  int restarts = 48;           // numeric solver: random starts after the first (>= 0)
  std::uint64_t seed = 1;      // of the random configurations
};

struct IkBenchResult {
  // {"scene", "site", "closed_form", then where the arm has a closed form "poses",
  //  "closed_form_branches_us_per_pose", "closed_form_us_per_pose",
  //  "closed_form_with_copies_us_per_pose", "solutions_per_pose",
  //  "solutions_with_copies_per_pose", then "numeric_poses", "numeric_restarts",
  //  "numeric_ms_per_pose", "numeric_solutions_per_pose", "numeric_ms_per_solution" (0 when none
  //  was found), "numeric_newton_steps_per_pose", "numeric_us_per_newton_step" (0 without any)}.
  nlohmann::ordered_json figures;
  std::string structure_note;  // why the arm has no closed form; "" when it has one
};

// InputError for a scene that cannot be loaded, a site it lacks or a bad request.
IkBenchResult BenchIk(const IkBenchRequest& request);

}  // namespace urplan
