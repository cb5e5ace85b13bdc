#include "src/certify/motion_validator.h"

#include <cmath>

namespace urplan {

int SegmentPieces(const JointVector& a, const JointVector& b, double resolution) {
  const double longest = (b - a).cwiseAbs().maxCoeff();
  return std::max(1, static_cast<int>(std::ceil(longest / resolution - 1e-12)));
}

MotionValidator::MotionValidator(CollisionChecker& checker, double resolution,
                                 EdgeCertifier* certifier)
    : checker_(checker), resolution_(resolution), certifier_(certifier) {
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

bool MotionValidator::ValidPart(const JointVector& a, const JointVector& b,
                                const JointVector& part_a, const JointVector& part_b,
                                bool check_end) {
  if (certifier_ && certifier_->Inherit(a, b, part_a, part_b)) {
    ++motions_;
    return true;
  }
  return check_end ? Valid(part_a, part_b) : ValidBetweenValid(part_a, part_b);
}

bool MotionValidator::ValidInterior(const JointVector& a, const JointVector& b) {
  if (!certifier_) return SamplesValid(a, b, resolution_);
  if (const auto known = certifier_->Known(a, b)) return known->certified;
  if (quick_reject_ > 0 && !SamplesValid(a, b, resolution_ * quick_reject_)) return false;
  return certifier_->Certify(a, b).certified;
}

bool MotionValidator::SamplesValid(const JointVector& a, const JointVector& b, double resolution) {
  const int n = SegmentPieces(a, b, resolution);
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
