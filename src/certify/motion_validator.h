// Checks straight joint-space motions by sampling: a segment is valid when its end and every
// sample, spaced at most `resolution` radians apart on the fastest-moving joint, are valid.
#pragma once

#include <cstdint>
#include <vector>

#include "src/collision/collision_checker.h"

namespace urplan {

class MotionValidator {
 public:
  MotionValidator(CollisionChecker& checker, double resolution);

  // The motion from a (assumed valid) to b. Samples are checked end first, then by bisection,
  // so that a blocked segment is usually rejected after few checks.
  bool Valid(const JointVector& a, const JointVector& b);
  // The same when b is known to be valid too (a tree node, a path waypoint): b is not checked
  // again.
  bool ValidBetweenValid(const JointVector& a, const JointVector& b);

  CollisionChecker& checker() { return checker_; }
  double resolution() const { return resolution_; }
  std::int64_t motions() const { return motions_; }

 private:
  CollisionChecker& checker_;
  double resolution_;
  std::int64_t motions_ = 0;
  std::vector<std::pair<int, int>> intervals_;

  bool ValidInterior(const JointVector& a, const JointVector& b);
};

// The number of equal pieces a segment needs for samples `resolution` apart on every joint.
int SegmentPieces(const JointVector& a, const JointVector& b, double resolution);

}  // namespace urplan
