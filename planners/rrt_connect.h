// RRT-Connect (Kuffner & LaValle 2000): trees from start and goal; each iteration extends one
// towards a uniform sample, then greedily connects the other to the new node, then swaps them.
#pragma once

#include "planners/planner.h"

namespace urplan {

class RrtConnect : public SearchAlgorithm {
 public:
  static constexpr double kDefaultStep = 0.3;
  SearchOutcome Search(const SearchContext& context) override;
};

}  // namespace urplan
