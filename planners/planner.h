// The planner interface: a problem, a checker and options in; a status, a path and statistics
// out. Every planner shares the same frame (PlanPath): start and goal are checked before any
// search, the path found is post-processed, and every segment of the result is certified
// collision-free on the unpadded geometry. Planners never print.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "src/certify/motion_validator.h"
#include "src/collision/collision_checker.h"
#include "src/core/path.h"

namespace urplan {

enum class PlanStatus {
  kSolved,
  kTimeout,
  kMaxIterations,
  kInvalidStart,  // outside the limits or in collision (MoveIt: START_STATE_IN_COLLISION)
  kInvalidGoal,   // outside the limits or in collision (MoveIt: GOAL_IN_COLLISION)
  kUncertified,   // a path was found but a segment could not be certified collision-free
};
const char* ToString(PlanStatus status);

struct PlannerOptions {
  std::uint64_t seed = 1;
  double time_limit = 5.0;  // seconds, for the whole call, post-processing included
  std::int64_t max_iterations = 1000000;
  double step = 0.0;             // radians; 0: the planner's default (rrt 0.05, rrt-connect 0.3)
  double goal_tolerance = 0.05;  // radians (joint-space distance) at which RRT connects to the goal
  double resolution = kPi / 180.0;  // edge resolution: radians of the fastest-moving joint
  double padding = 0.001;           // metres of clearance planned around every geom
  double goal_bias = 0.3;           // RRT: probability that the sample is the goal
  int max_extend_steps = 10;        // RRT: steps per extension
  int shortcut_attempts = 100;      // post-processing
  bool smooth = true;
  bool keep_trees = false;  // return the search trees (for pictures of the search)
  // A caller's stop condition beside the time limit (like OMPL's PlannerTerminationCondition),
  // polled by the searches at every iteration: a stopped search ends as kTimeout. Must be
  // safe to call from the planning thread.
  std::function<bool()> stop;
  // Potential field (--planner pf).
  struct PotentialField {
    double zeta = 1.0;      // attractive gain
    double eta = 1e-5;      // repulsive gain
    double rho0 = 0.10;     // influence distance of obstacles [m]
    double d_star = 0.20;   // attraction: parabolic within, conic beyond [m]
    double step = 0.03;     // largest joint-space step [rad]
    int window = 40;        // steps without a drop in potential that mean a local minimum
    int walk_length = 25;   // random steps of an escape (longer when one does not help)
    double arrival = 0.03;  // workspace error [m] below which attraction moves to joint space
    double connect_radius =
        1.0;                     // joint-space distance [rad] from which the goal is tried directly
    double joint_weight = 0.05;  // share of joint-space attraction before arrival
  } pf;
};

// What one phase of a plan cost.
struct PhaseStats {
  double ms = 0;                      // wall time
  std::int64_t checks = 0;            // configurations placed and checked
  std::int64_t distance_queries = 0;  // geom-pair distances computed (not bounding-sphere tests)
};

struct PlannerStats {
  std::int64_t iterations = 0;
  std::int64_t nodes = 0;
  std::int64_t checks = 0;            // validity checks (configurations), certification included
  std::int64_t distance_queries = 0;  // geom-pair distances, every phase
  double plan_ms = 0;                 // search alone
  double total_ms = 0;                // the whole call
  // The phases: the search (its edge checks included; start and goal checks before it count
  // here too), the post-processing, the certification of the segments not certified before,
  // and the timing of the result (filled by whoever times it: Plan, the benchmark).
  PhaseStats search, smoothing, certification;
  double timing_ms = 0;
  double raw_length = 0;  // radians, joint-space
  double length = 0;
  int raw_waypoints = 0;
  int waypoints = 0;
  double min_clearance = 0;  // metres, over the certified result
  std::int64_t escapes = 0;  // potential field: random walks out of local minima
};

struct PlanResult {
  PlanStatus status = PlanStatus::kTimeout;
  std::string message;            // what went wrong, naming joints or geoms; empty when solved
  Path raw_path;                  // as the search found it
  Path path;                      // post-processed and certified (empty unless solved)
  std::vector<SearchTree> trees;  // the search trees, when options.keep_trees
  PlannerStats stats;
};

// What a search algorithm gets: the problem, the tools, and when to stop.
struct SearchContext {
  JointVector start, goal;
  const PlannerOptions& options;
  MotionValidator& motion;
  std::mt19937_64& rng;
  std::chrono::steady_clock::time_point deadline;
  // Every acceptable goal, `goal` first (a pose goal's inverse-kinematics solutions); only
  // searches with SearchAlgorithm::MultipleGoals() look past the first.
  std::vector<JointVector> goals;
  // Past the deadline, or the caller's stop condition holds.
  bool TimeUp() const {
    return std::chrono::steady_clock::now() > deadline || (options.stop && options.stop());
  }
};

struct SearchOutcome {
  PlanStatus status = PlanStatus::kTimeout;  // kSolved with a path, kTimeout or kMaxIterations
  Path path;
  std::int64_t iterations = 0;
  std::int64_t nodes = 0;
  std::int64_t escapes = 0;       // potential field: random walks out of local minima
  std::string message;            // where a failed search got stuck, when it can say
  std::vector<SearchTree> trees;  // when PlannerOptions::keep_trees (RRT: one, RRT-Connect: two)
};

class SearchAlgorithm {
 public:
  virtual ~SearchAlgorithm() = default;
  virtual SearchOutcome Search(const SearchContext& context) = 0;
  // An algorithm's own post-processing of the path its last Search found (OMPL's
  // simplifySolution), or nullopt for the shared one (Smooth). Called only when smoothing.
  // Whether the search's edges are certified segments (EdgeCertifier) rather than sampled at
  // the options' resolution (OMPL's planners, as their users run them, and the report's RRT).
  // The shared post-processing certifies its segments either way.
  virtual bool CertifiedEdges() const { return true; }
  // Whether the search grows toward every goal of SearchContext::goals at once and ends on
  // whichever it reaches (RRT-Connect: its goal tree has a root at each).
  virtual bool MultipleGoals() const { return false; }
  virtual std::optional<Path> PostProcess(const SearchContext& context) {
    (void)context;
    return std::nullopt;
  }
};

// Plans from start to goal. The checker's scene gives the limits; its padding is ignored in
// favour of options.padding.
PlanResult PlanPath(const std::string& planner, const std::shared_ptr<const Scene>& scene,
                    const JointVector& start, const JointVector& goal,
                    const PlannerOptions& options);

// The same toward any of `goals` (not empty; the path ends exactly on the one reached, the first
// for searches without SearchAlgorithm::MultipleGoals()). Every goal must be a valid endpoint.
PlanResult PlanPath(const std::string& planner, const std::shared_ptr<const Scene>& scene,
                    const JointVector& start, const std::vector<JointVector>& goals,
                    const PlannerOptions& options);

// A uniformly random configuration within the scene's joint limits.
JointVector SampleUniform(const Scene& scene, std::mt19937_64& rng);

}  // namespace urplan
