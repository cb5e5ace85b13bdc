// The planners, one entry each: name, what it is, its factory and its settings. Adding a planner
// touches its own files and one line of kPlanners in registry.cc (OMPL's come from
// ompl_planner.cc). Every front end (the CLI's flags and help, the Python keywords, the bench's
// default list) reads this list.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "planners/planner.h"
#include "planners/settings.h"

namespace urplan {

struct PlannerEntry {
  std::string name;
  std::string summary;  // one line, for help texts
  bool in_default_set;  // compared by default (bench plan, bench)
  // Makes the algorithm with its own settings (its struct in PlannerOptions).
  std::function<std::unique_ptr<SearchAlgorithm>(const PlannerOptions&)> make;
  // Describes the planner's own settings (the shared ones are DescribeSharedSettings').
  std::function<void(PlannerOptions&, SettingsVisitor&)> describe;
};

// Every planner's name; those compared by default.
std::vector<std::string> PlannerNames();
std::vector<std::string> DefaultPlannerNames();
// The named algorithm, made with its settings from `options`. Throws InputError for an unknown
// name, listing the known ones.
std::unique_ptr<SearchAlgorithm> MakeSearchAlgorithm(const std::string& name,
                                                     const PlannerOptions& options = {});

// Every planner of this build, ours first, then OMPL's.
const std::vector<PlannerEntry>& Planners();
// nullptr when there is none of that name.
const PlannerEntry* FindPlanner(const std::string& name);

// The settings every planner takes: the iteration limit, padding, post-processing attempts.
void DescribeSharedSettings(PlannerOptions& options, SettingsVisitor& visitor);
// Settings that several planners take, described once (one flag, one help, one range): the
// extension step (rrt, rrt-connect, ompl:RRTConnect) and the goal bias (rrt, ompl:RRT).
// Each planner describes its own field.
void DescribeStepSetting(double& step, SettingsVisitor& visitor);
void DescribeGoalBiasSetting(double& goal_bias, SettingsVisitor& visitor);

// Shared and own settings of one planner (InputError for an unknown planner).
void DescribePlannerSettings(const std::string& planner, PlannerOptions& options,
                             SettingsVisitor& visitor);
// Every setting of every planner once (for the CLI's flags; a flag shared by several planners,
// such as --step, is listed once).
void DescribeAllSettings(PlannerOptions& options, SettingsVisitor& visitor);

// Sets a setting of `planner` by key, checking its range. InputError for a key the planner does
// not take (listing those it takes) or a value out of range or not a whole number for a count.
void SetPlannerSetting(const std::string& planner, PlannerOptions& options, const std::string& key,
                       double value);

}  // namespace urplan
