// A path: joint configurations (radians) from start to goal, joined by straight joint-space
// segments.
#pragma once

#include <vector>

#include "src/core/types.h"

namespace urplan {

using Path = std::vector<JointVector>;

// A search tree as the planner grew it: nodes and each node's parent (-1 for the root).
struct SearchTree {
  Path nodes;
  std::vector<int> parents;
};

// Sum of the segments' Euclidean joint-space lengths (radians).
double PathLength(const Path& path);

}  // namespace urplan
