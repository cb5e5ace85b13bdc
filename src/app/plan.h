// Planning as the application does it: PlanPath, then the trajectory file of the result (timed
// as the controller will run it, with the planner, its statistics, the problem and the raw path
// recorded), and the statistics as JSON.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "planners/registry.h"
#include "src/core/pose.h"
#include "src/io/trajectory_file.h"

namespace urplan {

// The planner's name, seed, time limit, every setting it takes (its registry entry's keys) and
// whether the path was post-processed.
nlohmann::ordered_json PlannerJson(const std::string& name, const PlannerOptions& options);

// A planner's figures: those that depend on the seed alone, and with `times` the wall times
// (plan_ms, total_ms) too.
nlohmann::ordered_json ToJson(const PlannerStats& stats, bool times);
// The status and the seed-determined figures (no wall times), so that the same seed gives the
// same file: the trajectory file's "stats".
nlohmann::ordered_json ToJson(const PlanResult& result);

// A goal given as a pose of the TCP (or another frame) instead of joint values.
struct GoalPoseRequest {
  PoseTarget target;
  // "nearest": plan to the collision-free inverse-kinematics solution nearest the start (joint
  // space); "any": toward every collision-free branch at once (its copy nearest the start), for
  // searches that can (RRT-Connect), ending on whichever is reached.
  std::string branch = "nearest";
};

struct PlanRequest {
  std::string planner = "rrt-connect";
  PlannerOptions options;
  std::string problem_path;                  // recorded in the file's "problem" when not empty
  std::optional<GoalPoseRequest> goal_pose;  // when set, Plan's `goal` is not used
  // Goals besides Plan's `goal` (a MoveIt request's other goal sets), alternatives: a planner
  // that grows toward several goals (SearchAlgorithm::MultipleGoals) takes every valid one, the
  // others the first valid one.
  std::vector<JointVector> more_goals;
};

struct PlanOutcome {
  PlanResult result;
  // The solved path, timed with the report's movej parameters (a = v = 1, r = 0); only the
  // joint names otherwise.
  TrajectoryFile trajectory;
};

// Plans from start to goal (or to request.goal_pose) and makes the trajectory file. Throws
// InputError for an unknown planner, an unknown goal site or branch, before any work; a start or
// goal that cannot be planned from (a pose without a collision-free solution) is a status.
PlanOutcome Plan(const std::shared_ptr<const Scene>& scene, const JointVector& start,
                 const JointVector& goal, const PlanRequest& request);

}  // namespace urplan
