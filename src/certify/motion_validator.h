// Checks straight joint-space motions. Sampled (the default): a segment is valid when its end and
// every sample, spaced at most `resolution` radians apart on the fastest-moving joint, are valid.
// Certified (with an EdgeCertifier): a segment is valid when it is certified to keep the
// certifier's clearance everywhere; with quick rejection on, samples at a coarse resolution are
// tried first, so that a blocked segment is usually refused after a few cheap checks.
#pragma once

#include <cstdint>
#include <vector>

#include "src/certify/edge_certifier.h"
#include "src/collision/collision_checker.h"

namespace urplan {

class MotionValidator {
 public:
  MotionValidator(CollisionChecker& checker, double resolution, EdgeCertifier* certifier = nullptr);

  // The motion from a (assumed valid) to b. Samples are checked end first, then by bisection,
  // so that a blocked segment is usually rejected after few checks.
  bool Valid(const JointVector& a, const JointVector& b);
  // The same when b is known to be valid too (a tree node, a path waypoint): b is not checked
  // again.
  bool ValidBetweenValid(const JointVector& a, const JointVector& b);

  // Part part_a-part_b of segment a-b (a valid or known segment): certified when a-b is (it lies
  // on it), otherwise checked like ValidBetweenValid (part_b sampled too when `check_end`).
  bool ValidPart(const JointVector& a, const JointVector& b, const JointVector& part_a,
                 const JointVector& part_b, bool check_end);

  // Certified mode: before certifying a segment, try samples `coarse` times the resolution
  // apart (0: none).
  void set_quick_reject(double coarse) { quick_reject_ = coarse; }
  EdgeCertifier* certifier() { return certifier_; }
  // Certified from now on (nullptr: sampled).
  void set_certifier(EdgeCertifier* certifier) { certifier_ = certifier; }

  CollisionChecker& checker() { return checker_; }
  double resolution() const { return resolution_; }
  std::int64_t motions() const { return motions_; }

 private:
  CollisionChecker& checker_;
  double resolution_;
  std::int64_t motions_ = 0;
  EdgeCertifier* certifier_;
  double quick_reject_ = 0.0;
  std::vector<std::pair<int, int>> intervals_;

  bool ValidInterior(const JointVector& a, const JointVector& b);
  // Sampled test of the samples strictly between a and b, `resolution` apart.
  bool SamplesValid(const JointVector& a, const JointVector& b, double resolution);
};

// The number of equal pieces a segment needs for samples `resolution` apart on every joint.
int SegmentPieces(const JointVector& a, const JointVector& b, double resolution);

}  // namespace urplan
