// Certifies that a straight joint-space segment is collision-free everywhere, not only at
// samples: from each configuration, MuJoCo's pair distances and each pair's motion bound
// (Scene's GeomPair::motion_weight) give a stretch of the segment that no geom can cross; the
// walk advances by such stretches until it reaches the end or finds a pair closer than required.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "src/collision/collision_checker.h"
#include "src/core/stop_condition.h"

namespace urplan {

// Certificates measure pairs exactly up to this far beyond the required clearance (metres);
// farther pairs get a lower bound (PairDistance) of at least that.
inline constexpr double kMeasureBeyond = 0.2;

struct SegmentCertificate {
  bool certified = false;
  // Why not: a configuration closer than required (or in collision) at parameter s, or the
  // walk stalled (clearance too close to the requirement to advance), or time ran out.
  enum class Failure { kNone, kTooClose, kStalled, kTimeUp } failure = Failure::kNone;
  double s = 0.0;                // where the walk stopped (1 when certified)
  double min_clearance = 0.0;    // smallest pair distance seen at the visited configurations
  double min_clearance_s = 0.0;  // where
  int geom1 = -1, geom2 = -1;    // the closest pair there
  std::int64_t checks = 0;       // configurations queried
};

// Certifies a joint-space box: every configuration within `half_width` of `centre` on every joint
// keeps the required clearance, so any motion that stays in the box (a movej from anywhere in
// it to the centre, say) is collision-free. From a configuration c of a box with half widths h,
// no pair's distance can fall below d_p(c) - motion_weight_p . h; a box whose bound falls short
// is halved along the joint that weighs most in the bound of its closest pair, and its halves
// are certified in turn, within `max_checks` configurations.
struct BoxCertificate {
  bool certified = false;
  double half_width = 0.0;
  double centre_clearance = 0.0;  // the smallest pair distance at the centre
  // The largest half width the centre's distances certify alone (no halving); >= half_width
  // when the box is certified without halving.
  double certifiable_half_width = 0.0;
  double clearance_bound = 0.0;  // certified: a lower bound on the clearance over the box
  int geom1 = -1, geom2 = -1;    // the pair that bounds certifiable_half_width
  std::int64_t checks = 0;
  bool too_close =
      false;  // a configuration in the box is closer than required (not only the bound)
};
BoxCertificate CertifyBox(CollisionChecker& checker, const JointVector& centre, double half_width,
                          double required, std::int64_t max_checks = 4096);
// The same with a half width per joint (`half_width` is then the largest).
BoxCertificate CertifyBox(CollisionChecker& checker, const JointVector& centre,
                          const JointVector& half_widths, double required,
                          std::int64_t max_checks = 4096);

// Certifies a tube around a straight joint-space segment: every configuration within `radius`
// on every joint of a point of a -> b keeps the required clearance (what `send --follow` lets
// the arm sweep, src/certify/follow_tube.h). It walks the segment as Certifier does, with each
// stretch widened by the radius: from a point c with pair distances d_p, the box of half widths
// radius + sigma |b - a| around c is clear when d_p - motion_weight_p . (radius + sigma |b - a|)
// >= required for every pair. Where the radius alone leaves no such stretch, the next piece of
// the tube is certified as boxes (CertifyBox, halving, 512 checks a try), shortened until one
// holds; a point of the segment closer than required, a piece too short to go on, or the check
// budget spent ends it (too_close only for a point of the segment itself).
struct TubeCertificate {
  bool certified = false;
  double s = 0.0;  // how far along the segment the tube was certified (1 when certified)
  double radius = 0.0;
  bool too_close = false;        // a point of the segment itself (not only a bound) is too close
  int geom1 = -1, geom2 = -1;    // the pair that stopped it (or bounds it most, certified)
  double clearance_bound = 0.0;  // certified: a lower bound on the clearance over the tube
  std::int64_t checks = 0;
};
TubeCertificate CertifyTube(CollisionChecker& checker, const JointVector& a, const JointVector& b,
                            double radius, double required, std::int64_t max_checks = 1 << 16);

class Certifier {
 public:
  // `required`: the clearance every configuration of the segment must keep (metres, >= 0).
  explicit Certifier(CollisionChecker& checker, double required = 0.0);

  // Stops (Failure::kTimeUp) when `stop` holds.
  SegmentCertificate Certify(const JointVector& a, const JointVector& b,
                             const StopCondition& stop = StopCondition::Never());

 private:
  CollisionChecker& checker_;
  double required_;
  std::vector<double> distances_;
};

}  // namespace urplan
