// RRT as the report built it: 30 % goal bias, nearest node by joint-space distance, extension
// towards the sample in fixed steps (at most 10), each step's motion checked; stop when a node
// is within the goal tolerance, then connect to the goal exactly.
#pragma once

#include "planners/planner.h"
#include "planners/settings.h"

namespace urplan {

class Rrt : public SearchAlgorithm {
 public:
  explicit Rrt(const RrtSettings& settings = {}) : settings_(settings) {}
  SearchOutcome Search(const SearchContext& context) override;
  // Its edges are short (0.05 rad) and nearly all valid: 1-degree samples cost less than
  // certificates; the post-processed path is certified all the same.
  bool CertifiedEdges() const override { return false; }

 private:
  RrtSettings settings_;
};

// Its own settings (step, goal_tolerance, goal_bias, max_extend_steps), for the registry.
void DescribeRrtSettings(RrtSettings& settings, SettingsVisitor& visitor);

}  // namespace urplan
