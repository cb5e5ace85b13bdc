#include "src/certify/motion_validator.h"

#include <cmath>

namespace urplan {

int SegmentPieces(const JointVector& a, const JointVector& b, double resolution) {
  const double longest = (b - a).cwiseAbs().maxCoeff();
  return std::max(1, static_cast<int>(std::ceil(longest / resolution - 1e-12)));
}

MotionValidator::MotionValidator(CollisionChecker& checker, double resolution)
    : checker_(checker), resolution_(resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw InputError("edge resolution must be a positive angle");
  }
}

bool MotionValidator::Valid(const JointVector& a, const JointVector& b) {
  ++motions_;
  return checker_.IsValid(b) && ValidInterior(a, b);
}

bool MotionValidator::ValidBetweenValid(const JointVector& a, const JointVector& b) {
  ++motions_;
  return ValidInterior(a, b);
}

bool MotionValidator::ValidInterior(const JointVector& a, const JointVector& b) {
  const int n = SegmentPieces(a, b, resolution_);
  if (n == 1) return true;
  const JointVector delta = (b - a) / n;
  // Breadth-first bisection of the sample indices 1 .. n-1.
  intervals_.clear();
  intervals_.push_back({0, n});
  for (std::size_t head = 0; head < intervals_.size(); ++head) {
    const auto [lo, hi] = intervals_[head];
    if (hi - lo < 2) continue;
    const int mid = (lo + hi) / 2;
    if (!checker_.IsValid(a + delta * mid)) return false;
    intervals_.push_back({lo, mid});
    intervals_.push_back({mid, hi});
  }
  return true;
}

}  // namespace urplan
