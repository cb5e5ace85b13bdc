// Nearest neighbour in joint space (Euclidean) over a growing set of configurations: a dynamic
// k-d tree (nanoflann), so that trees of 10^5 nodes stay fast.
#pragma once

#include <memory>
#include <vector>

#include "src/core/types.h"

namespace urplan {

class NearestNeighbors {
 public:
  NearestNeighbors();
  ~NearestNeighbors();
  NearestNeighbors(const NearestNeighbors&) = delete;
  NearestNeighbors& operator=(const NearestNeighbors&) = delete;

  // Adds a configuration; its index is the number of points added before it.
  int Add(const JointVector& q);
  // Takes a point out of the search (its index stays taken).
  void Remove(int index);
  // The index of the point nearest to q among those not removed (there must be one).
  int Nearest(const JointVector& q) const;
  const JointVector& point(int index) const { return points_[index]; }
  int size() const { return static_cast<int>(points_.size()); }

 private:
  struct Index;
  std::vector<JointVector> points_;
  std::unique_ptr<Index> index_;
};

// The same answer by a linear scan, for tests.
int NearestByScan(const std::vector<JointVector>& points, const JointVector& q);

}  // namespace urplan
