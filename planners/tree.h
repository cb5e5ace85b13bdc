// A search tree in joint space: nodes with parents, and nearest-neighbour lookup.
#pragma once

#include <vector>

#include "planners/nearest_neighbors.h"
#include "planners/planner.h"
#include "src/core/path.h"

namespace urplan {

class Tree {
 public:
  explicit Tree(const JointVector& root) { Add(root, -1); }
  // A tree with several roots (a goal tree toward any of several goals).
  explicit Tree(const std::vector<JointVector>& roots) {
    for (const JointVector& r : roots) Add(r, -1);
  }

  int Add(const JointVector& q, int parent) {
    parents_.push_back(parent);
    children_.emplace_back();
    checked_.push_back(false);
    removed_.push_back(false);
    if (parent >= 0) children_[parent].push_back(static_cast<int>(parents_.size()) - 1);
    return index_.Add(q);
  }
  int parent(int node) const { return parents_[node]; }
  // Lazy edge checking: whether the edge from the node's parent has been checked.
  bool edge_checked(int node) const { return checked_[node]; }
  void set_edge_checked(int node) { checked_[node] = true; }
  // Removes a node and everything grown from it (not the root).
  void RemoveSubtree(int node) {
    std::vector<int> stack = {node};
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      if (removed_[n]) continue;
      removed_[n] = true;
      index_.Remove(n);
      for (const int c : children_[n]) stack.push_back(c);
    }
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
  std::vector<std::vector<int>> children_;
  std::vector<bool> checked_, removed_;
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
