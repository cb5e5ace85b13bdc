// RRT-Connect (Kuffner & LaValle 2000): trees from start and goal; each iteration extends one
// towards a uniform sample, then greedily connects the other to the new node, then swaps them.
// With several goals (a pose goal's solutions) the goal tree has a root at each.
// Edges are checked lazily (Bohlin & Kavraki's lazy evaluation): growing a tree checks only the
// new configurations; when the trees meet, the edges of that path are checked at the full edge
// resolution, and an invalid one is cut off with the branch beyond it, and the search goes on.
#pragma once

#include "planners/planner.h"
#include "planners/settings.h"

namespace urplan {

class RrtConnect : public SearchAlgorithm {
 public:
  explicit RrtConnect(const RrtConnectSettings& settings = {}) : settings_(settings) {}
  SearchOutcome Search(const SearchContext& context) override;
  // The goal tree has a root at every goal; the straight line is tried to each, in order.
  bool MultipleGoals() const override { return true; }

 private:
  RrtConnectSettings settings_;
};

// Its own settings (step), for the registry.
void DescribeRrtConnectSettings(RrtConnectSettings& settings, SettingsVisitor& visitor);

}  // namespace urplan
