// A search tree in joint space: nodes with parents, and nearest-neighbour lookup.
#pragma once

#include <vector>

#include "planners/nearest_neighbors.h"
#include "planners/planner.h"
#include "src/path.h"

namespace urplan {

class Tree {
 public:
  explicit Tree(const JointVector& root) { Add(root, -1); }

  int Add(const JointVector& q, int parent) {
    parents_.push_back(parent);
    return index_.Add(q);
  }
  int Nearest(const JointVector& q) const { return index_.Nearest(q); }
  const JointVector& q(int node) const { return index_.point(node); }
  int size() const { return index_.size(); }

  SearchTree Export() const {
    SearchTree out{Path(), parents_};
    for (int i = 0; i < size(); ++i) out.nodes.push_back(q(i));
    return out;
  }

  // The nodes from `node` back to the root.
  Path PathToRoot(int node) const {
    Path path;
    for (int n = node; n >= 0; n = parents_[n]) path.push_back(q(n));
    return path;
  }

 private:
  NearestNeighbors index_;
  std::vector<int> parents_;
};

// One step of at most `step` (Euclidean) from `from` towards `to`; `reached` says whether it got
// there.
inline JointVector StepTowards(const JointVector& from, const JointVector& to, double step,
                               bool* reached) {
  const JointVector delta = to - from;
  const double distance = delta.norm();
  *reached = distance <= step;
  return *reached ? to : JointVector(from + delta * (step / distance));
}

}  // namespace urplan
