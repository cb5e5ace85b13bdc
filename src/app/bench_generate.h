// A random benchmark problem (urplan bench generate): a scene of K random capsules around the
// robot (on the seed workspace's table), and a start and goal that are valid with clearance and
// not joined by a free straight line, that RRT-Connect connects within a budget of iterations.
// Or, for a given scene, start and goal whose TCP lies in given boxes.
#pragma once

#include <cstdint>
#include <string>

namespace urplan {

// RRT-Connect's iterations for a problem to count as solvable.
inline constexpr std::int64_t kSolvableIterations = 20000;

struct GenerateOptions {
  std::uint64_t seed = 1;
  int obstacles = 12;
  std::string out, scene, robot = "mjcf/ur5.xml", start_box, goal_box;
  double clearance = 0.01;
  int tries = 200000;
  bool solvable = true;
};

struct GeneratedProblem {
  std::string scene;    // the scene written (or the one given)
  std::string problem;  // the problem JSON written
};

// Writes OUT/random_SEED.xml (unless a scene is given) and OUT/random_SEED.json. InputError when
// the options are bad or no start and goal are found (the scene written is removed then).
GeneratedProblem GenerateProblem(const GenerateOptions& o);

}  // namespace urplan
