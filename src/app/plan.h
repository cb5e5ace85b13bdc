// Planning as the application does it: PlanPath, then the trajectory file of the result (timed
// as the controller will run it, with the planner, its statistics, the problem and the raw path
// recorded), and the statistics as JSON.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "planners/registry.h"
#include "src/io/trajectory_file.h"

namespace urplan {

// The planner's name, seed and options.
nlohmann::ordered_json PlannerJson(const std::string& name, const PlannerOptions& options);

// A planner's figures: those that depend on the seed alone, and with `times` the wall times
// (plan_ms, total_ms) too.
nlohmann::ordered_json ToJson(const PlannerStats& stats, bool times);
// The status and the seed-determined figures (no wall times), so that the same seed gives the
// same file: the trajectory file's "stats".
nlohmann::ordered_json ToJson(const PlanResult& result);

struct PlanRequest {
  std::string planner = "rrt-connect";
  PlannerOptions options;
  std::string problem_path;  // recorded in the file's "problem" when not empty
};

struct PlanOutcome {
  PlanResult result;
  // The solved path, timed with the report's movej parameters (a = v = 1, r = 0); only the
  // joint names otherwise.
  TrajectoryFile trajectory;
};

// Plans from start to goal and makes the trajectory file. Throws InputError for an unknown
// planner before any work; a start or goal that cannot be planned from is a status.
PlanOutcome Plan(const std::shared_ptr<const Scene>& scene, const JointVector& start,
                 const JointVector& goal, const PlanRequest& request);

}  // namespace urplan
