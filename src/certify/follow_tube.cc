#include "src/certify/follow_tube.h"

#include <algorithm>
#include <cmath>

#include "src/certify/verifier.h"
#include "src/core/timing.h"

namespace urplan {

std::string FollowTubeProblem(const FollowTube& t) {
  auto finite = [](double x) { return std::isfinite(x); };
  if (!finite(t.tube) || t.tube < kMinFollowTube) {
    return "the follow tube must be at least 0.0001 rad (the servo's tracking error at rest is "
           "about 1e-5 rad, and a tube below it stops a healthy run)";
  }
  if (!finite(t.silence) || t.silence < 0.008 || t.silence > 10.0) {
    return "the follow silence must be in [0.008, 10] s (at least one 125 Hz RTDE sample period)";
  }
  if (!finite(t.stop_deadline) || t.stop_deadline <= 0 || t.stop_deadline > 1.0) {
    return "the stop deadline must be in (0, 1] s";
  }
  if (!finite(t.decel) || t.decel <= 0 || t.decel > 40.0) {
    return "the stop deceleration must be in (0, 40] rad/s^2";
  }
  return "";
}

FollowRadii FollowTubeRadii(const ProgramMotion& motion, const FollowTube& tube) {
  FollowRadii out;
  const Timing timing = TimePath(motion.path, motion.moves);
  // A stop decided on a part may be carried out on the next (the program goes on during the
  // reaction): each part's speed is the faster of its own and the next part's.
  std::vector<double> own;
  for (const MoveProfile& m : timing.moves) own.push_back(m.peak_speed.maxCoeff());
  for (std::size_t k = 0; k < own.size(); ++k) {
    const double v = std::max(own[k], k + 1 < own.size() ? own[k + 1] : 0.0);
    out.speed.push_back(v);
    out.radius.push_back(tube.tube + tube.StopTravel(v));
  }
  if (motion.guard && !motion.path.empty()) {
    const double far = motion.guard->tolerance + kStartGuardMargin;
    const JointVector corner = motion.path.front() + JointVector::Constant(far);
    const Timing approach = TimePath(Path{corner, motion.path.front()}, motion.first_move);
    out.start_speed = std::max(approach.peak_speed.maxCoeff(), own.empty() ? 0.0 : own.front());
    out.start_radius = tube.tube + tube.StopTravel(out.start_speed);
  }
  return out;
}

}  // namespace urplan
