#include "src/certify/certifier.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace urplan {
namespace {

// The walk gives up when one stretch would be shorter than this fraction of the segment.
constexpr double kMinStretch = 1e-7;
// Then it looks this far ahead (a fraction of the segment) for the contact it creeps towards.
constexpr double kProbeAhead = 1e-4;

}  // namespace

Certifier::Certifier(CollisionChecker& checker, double required)
    : checker_(checker), required_(required) {
  if (!(required_ >= 0.0)) throw InputError("required clearance must be >= 0 m");
}

SegmentCertificate Certifier::Certify(const JointVector& a, const JointVector& b,
                                      const StopCondition& stop) {
  const auto& pairs = checker_.scene().collision_pairs();
  const JointVector delta = b - a, abs_delta = delta.cwiseAbs();
  SegmentCertificate out;
  out.min_clearance = std::numeric_limits<double>::infinity();
  double s = 0.0;
  while (true) {
    const JointVector q = a + s * delta;
    checker_.PairDistances(q, required_ + kMeasureBeyond, &distances_);
    ++out.checks;
    // The stretch of the segment (in s) that no pair can close: (distance - required) / speed.
    double stretch = std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const double d = distances_[p];
      if (d < out.min_clearance) {
        out.min_clearance = d;
        out.min_clearance_s = s;
        out.geom1 = pairs[p].geom1;
        out.geom2 = pairs[p].geom2;
      }
      const double speed = pairs[p].motion_weight.dot(abs_delta);
      if (!(d >= required_)) {  // NaN never certifies
        out.s = s;
        out.failure = SegmentCertificate::Failure::kTooClose;
        out.geom1 = pairs[p].geom1;
        out.geom2 = pairs[p].geom2;
        out.min_clearance = d;
        out.min_clearance_s = s;
        return out;
      }
      if (speed > 0) stretch = std::min(stretch, (d - required_) / speed);
    }
    if (s >= 1.0) break;
    if (stretch < kMinStretch) {
      // The walk creeps towards a contact without reaching it: look just ahead for it.
      const double ahead = std::min(1.0, s + kProbeAhead);
      checker_.PairDistances(a + ahead * delta, required_ + kMeasureBeyond, &distances_);
      ++out.checks;
      out.s = s;
      out.failure = SegmentCertificate::Failure::kStalled;
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        if (distances_[p] < required_ && distances_[p] < out.min_clearance) {
          out.failure = SegmentCertificate::Failure::kTooClose;
          out.s = ahead;
          out.min_clearance = distances_[p];
          out.min_clearance_s = ahead;
          out.geom1 = pairs[p].geom1;
          out.geom2 = pairs[p].geom2;
        }
      }
      return out;
    }
    if (stop()) {
      out.s = s;
      out.failure = SegmentCertificate::Failure::kTimeUp;
      return out;
    }
    s = std::min(1.0, s + stretch);
  }
  out.s = 1.0;
  out.certified = true;
  return out;
}

BoxCertificate CertifyBox(CollisionChecker& checker, const JointVector& centre, double half_width,
                          double required, std::int64_t max_checks) {
  if (!(half_width >= 0.0)) throw InputError("a box's half width must be >= 0 rad");
  return CertifyBox(checker, centre, JointVector::Constant(half_width), required, max_checks);
}

BoxCertificate CertifyBox(CollisionChecker& checker, const JointVector& centre,
                          const JointVector& half_widths, double required,
                          std::int64_t max_checks) {
  if (!(half_widths.minCoeff() >= 0.0)) throw InputError("a box's half widths must be >= 0 rad");
  const double half_width = half_widths.maxCoeff();
  if (!(required >= 0.0)) throw InputError("required clearance must be >= 0 m");
  const auto& pairs = checker.scene().collision_pairs();
  std::vector<double> distances;
  BoxCertificate out;
  out.half_width = half_width;
  out.clearance_bound = std::numeric_limits<double>::infinity();
  // Boxes still to certify: centre and half widths.
  std::vector<std::pair<JointVector, JointVector>> boxes{{centre, half_widths}};
  bool first = true;
  while (!boxes.empty()) {
    if (out.checks >= max_checks) return out;  // not certified within the budget
    const auto [c, h] = boxes.back();
    boxes.pop_back();
    checker.PairDistances(c, required + kMeasureBeyond, &distances);
    ++out.checks;
    double worst = std::numeric_limits<double>::infinity();
    std::size_t worst_pair = 0;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const double d = distances[p];
      if (!(d >= required)) {  // NaN never certifies
        out.too_close = true;
        out.geom1 = pairs[p].geom1;
        out.geom2 = pairs[p].geom2;
        if (first) out.centre_clearance = d;
        return out;
      }
      const double bound = d - pairs[p].motion_weight.dot(h);
      if (bound < worst) {
        worst = bound;
        worst_pair = p;
      }
    }
    if (first) {
      first = false;
      out.centre_clearance = std::numeric_limits<double>::infinity();
      out.certifiable_half_width = std::numeric_limits<double>::infinity();
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        out.centre_clearance = std::min(out.centre_clearance, distances[p]);
        const double weight = pairs[p].motion_weight.sum();
        if (weight > 0 && (distances[p] - required) / weight < out.certifiable_half_width) {
          out.certifiable_half_width = (distances[p] - required) / weight;
          out.geom1 = pairs[p].geom1;
          out.geom2 = pairs[p].geom2;
        }
      }
    }
    if (worst >= required) {
      out.clearance_bound = std::min(out.clearance_bound, worst);
      continue;
    }
    // Halve the box along the joint that weighs most in its closest pair's bound.
    int axis = 0;
    (pairs[worst_pair].motion_weight.array() * h.array()).maxCoeff(&axis);
    JointVector half = h;
    half[axis] /= 2;
    JointVector lo = c, hi = c;
    lo[axis] -= half[axis];
    hi[axis] += half[axis];
    boxes.push_back({lo, half});
    boxes.push_back({hi, half});
  }
  out.certified = true;
  if (pairs.empty()) out.clearance_bound = std::numeric_limits<double>::infinity();
  return out;
}

TubeCertificate CertifyTube(CollisionChecker& checker, const JointVector& a, const JointVector& b,
                            double radius, double required, std::int64_t max_checks) {
  if (!(radius >= 0.0)) throw InputError("a tube's radius must be >= 0 rad");
  if (!(required >= 0.0)) throw InputError("required clearance must be >= 0 m");
  const auto& pairs = checker.scene().collision_pairs();
  const JointVector delta = b - a, abs_delta = delta.cwiseAbs();
  TubeCertificate out;
  out.radius = radius;
  out.clearance_bound = std::numeric_limits<double>::infinity();
  std::vector<double> distances;
  // Below this stretch (a fraction of the segment) the walk certifies the tube as boxes.
  constexpr double kWalkStretch = 1e-3, kFirstPiece = 1.0 / 16, kLeastPiece = 1e-6;
  constexpr std::int64_t kPieceBudget = 512;
  double s = 0.0;
  while (true) {
    if (out.checks >= max_checks) return out;
    const JointVector c = a + s * delta;
    checker.PairDistances(c, required + kMeasureBeyond, &distances);
    ++out.checks;
    double stretch = std::numeric_limits<double>::infinity();
    bool radius_holds = true;
    double least_slack = std::numeric_limits<double>::infinity();
    int tight1 = -1, tight2 = -1;  // the pair with the least slack here
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const double d = distances[p];
      if (!(d >= required)) {  // a point of the segment itself: NaN never certifies
        out.too_close = true;
        out.s = s;
        out.geom1 = pairs[p].geom1;
        out.geom2 = pairs[p].geom2;
        return out;
      }
      const double slack = d - required - radius * pairs[p].motion_weight.sum();
      const double speed = pairs[p].motion_weight.dot(abs_delta);
      if (slack < least_slack) {
        least_slack = slack;
        tight1 = pairs[p].geom1;
        tight2 = pairs[p].geom2;
      }
      if (slack < 0) {
        radius_holds = false;
      } else if (speed > 0) {
        stretch = std::min(stretch, slack / speed);
      }
    }
    // A hair short of the stretch, so that rounding cannot leave its edge's bound below the
    // requirement.
    stretch *= 1.0 - 1e-9;
    if (radius_holds && (stretch >= kWalkStretch || s + stretch >= 1.0)) {
      const double step = std::min(stretch, 1.0 - s);
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        const double bound = distances[p] - pairs[p].motion_weight.dot(
                                                JointVector::Constant(radius) + step * abs_delta);
        if (bound < out.clearance_bound) {
          out.clearance_bound = bound;
          out.geom1 = pairs[p].geom1;
          out.geom2 = pairs[p].geom2;
        }
      }
      if (s + stretch >= 1.0) break;
      s += stretch;
      continue;
    }
    // The next piece [s, s + piece] of the tube as one box, halved until it holds.
    for (double piece = std::min(kFirstPiece, 1.0 - s);; piece /= 2) {
      if (piece < kLeastPiece || out.checks >= max_checks) {
        out.s = s;
        out.geom1 = tight1;
        out.geom2 = tight2;
        return out;
      }
      // Each try on a budget of its own, so that a shorter piece is tried when one fails. A
      // box's too-close configuration may lie outside the tube (the box bounds a diagonal
      // piece): a shorter piece is tried then too.
      const BoxCertificate box =
          CertifyBox(checker, a + (s + piece / 2) * delta,
                     JointVector::Constant(radius) + (piece / 2) * abs_delta, required,
                     std::min<std::int64_t>(kPieceBudget, max_checks - out.checks));
      out.checks += box.checks;
      if (box.too_close) {
        tight1 = box.geom1;
        tight2 = box.geom2;
      }
      if (box.certified) {
        out.clearance_bound = std::min(out.clearance_bound, box.clearance_bound);
        s += piece;
        break;
      }
    }
    if (s >= 1.0) break;
  }
  out.s = 1.0;
  out.certified = true;
  return out;
}

}  // namespace urplan
