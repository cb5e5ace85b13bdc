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

#include "planners/settings.h"
#include "src/certify/motion_validator.h"
#include "src/collision/collision_checker.h"
#include "src/core/path.h"
#include "src/core/stop_condition.h"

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

// What every planner takes (the settings its registry entry describes as shared, and the call's
// own: seed, time, trees), and each planner's own settings, of which a planner reads only its own.
struct PlannerOptions {
  std::uint64_t seed = 1;
  double time_limit = 5.0;  // seconds, for the whole call, post-processing included
  // Seconds of CPU time of the thread that calls (StopCondition::AfterThreadCpu), for the whole
  // call, beside the wall-clock time_limit: the same work is done on a busy machine. 0: none.
  double cpu_time_limit = 0.0;
  std::int64_t max_iterations = 1000000;
  double resolution = kPi / 180.0;  // edge resolution: radians of the fastest-moving joint
  double padding = 0.001;           // metres of clearance planned around every geom
  int shortcut_attempts = 100;      // post-processing
  bool smooth = true;
  bool keep_trees = false;  // return the search trees (for pictures of the search)
  // A caller's stop condition beside the time limit (src/core/stop_condition.h), polled by the
  // searches, the post-processing and the certification: a stopped call ends as kTimeout.
  StopCondition stop;
  RrtSettings rrt;
  RrtConnectSettings rrt_connect;
  PotentialFieldSettings pf;
  OmplSettings ompl;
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
  // The time limit and the caller's condition together.
  StopCondition stop;
  // Every acceptable goal, `goal` first (a pose goal's inverse-kinematics solutions); only
  // searches with SearchAlgorithm::MultipleGoals() look past the first.
  std::vector<JointVector> goals;
  bool TimeUp() const { return stop(); }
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

// The planning call (VAMP's solve): one algorithm, made with its settings (MakeSearchAlgorithm in
// planners/registry.h, the one place names are looked up), from start toward any of `goals` (not
// empty; the path ends exactly on the one reached, the first for searches without
// SearchAlgorithm::MultipleGoals()), drawing every random choice from `rng`. The scene gives the
// limits; options give the padding, the limits of the call and the post-processing. Every goal
// must be a valid endpoint.
PlanResult Solve(SearchAlgorithm& algorithm, const JointVector& start,
                 const std::vector<JointVector>& goals, const std::shared_ptr<const Scene>& scene,
                 const PlannerOptions& options, std::mt19937_64& rng);

// Solve with the named planner (made with options' settings for it) and a generator seeded with
// options.seed: the same seed, the same result.
PlanResult PlanPath(const std::string& planner, const std::shared_ptr<const Scene>& scene,
                    const JointVector& start, const JointVector& goal,
                    const PlannerOptions& options);

PlanResult PlanPath(const std::string& planner, const std::shared_ptr<const Scene>& scene,
                    const JointVector& start, const std::vector<JointVector>& goals,
                    const PlannerOptions& options);

// A uniformly random configuration within the scene's joint limits.
JointVector SampleUniform(const Scene& scene, std::mt19937_64& rng);

}  // namespace urplan
