#include "src/core/timing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "src/core/types.h"

namespace urplan {

MoveProfile ProfileMove(const JointVector& from, const JointVector& to, const MoveParameters& p) {
  if (!(p.a > 0) || !(p.v > 0) || !(p.t >= 0) || !std::isfinite(p.a) || !std::isfinite(p.v) ||
      !std::isfinite(p.t)) {
    throw InputError("movej needs a > 0, v > 0 and t >= 0");
  }
  MoveProfile m;
  const JointVector delta = (to - from).cwiseAbs();
  const double d = delta.maxCoeff();
  m.lead_distance = d;
  if (d <= 0) return m;
  if (p.t > 0) {
    // The duration is given: the leading axis accelerates at a to the speed that ends the move
    // in t, or, when a is too small for that, at the acceleration a triangle in t needs.
    m.duration = p.t;
    const double disc = p.a * p.a * p.t * p.t - 4.0 * p.a * d;
    if (disc >= 0) {
      m.lead_accel = p.a;
      m.lead_speed = (p.a * p.t - std::sqrt(disc)) / 2.0;
    } else {
      m.lead_accel = 4.0 * d / (p.t * p.t);
      m.lead_speed = m.lead_accel * p.t / 2.0;
    }
  } else if (d >= p.v * p.v / p.a) {
    m.lead_accel = p.a;
    m.lead_speed = p.v;
    m.duration = d / p.v + p.v / p.a;  // trapezoid
  } else {
    m.lead_accel = p.a;
    m.lead_speed = std::sqrt(p.a * d);
    m.duration = 2.0 * std::sqrt(d / p.a);  // triangle: v is never reached
  }
  m.accel_time = m.lead_speed / m.lead_accel;
  m.peak_speed = delta * (m.lead_speed / d);
  m.peak_accel = delta * (m.lead_accel / d);
  return m;
}

double MoveFraction(const MoveProfile& m, double tau) {
  if (m.lead_distance <= 0 || tau >= m.duration) return 1.0;
  if (tau <= 0) return 0.0;
  const double ta = m.accel_time, a = m.lead_accel, v = m.lead_speed;
  double s;
  if (tau < ta) {
    s = 0.5 * a * tau * tau;
  } else if (tau <= m.duration - ta) {
    s = 0.5 * a * ta * ta + v * (tau - ta);
  } else {
    const double left = m.duration - tau;
    s = m.lead_distance - 0.5 * a * left * left;
  }
  return std::clamp(s / m.lead_distance, 0.0, 1.0);
}

double MoveFractionRate(const MoveProfile& m, double tau) {
  if (m.lead_distance <= 0 || tau <= 0 || tau >= m.duration) return 0.0;
  const double ta = m.accel_time, a = m.lead_accel, v = m.lead_speed;
  double speed;
  if (tau < ta) {
    speed = a * tau;
  } else if (tau <= m.duration - ta) {
    speed = v;
  } else {
    speed = a * (m.duration - tau);
  }
  return speed / m.lead_distance;
}

PathSamples SamplePath(const Path& path, const MoveParameters& p, double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError("dt must be a positive number of seconds");
  PathSamples out;
  if (path.empty()) return out;
  const Timing timing = TimePath(path, p);
  const double count = std::floor(timing.duration / dt) + 2;
  if (count > 1e7) throw InputError("dt gives more than 10 million samples");
  std::size_t segment = 0;
  auto at = [&](double t) {
    while (segment + 1 < path.size() - 1 && timing.time_from_start[segment + 1] <= t) ++segment;
    if (path.size() == 1) {
      out.positions.push_back(path[0]);
      out.velocities.push_back(JointVector::Zero());
      return;
    }
    const MoveProfile& m = timing.moves[segment];
    const double tau = t - timing.time_from_start[segment];
    const JointVector d = path[segment + 1] - path[segment];
    out.positions.push_back(path[segment] + MoveFraction(m, tau) * d);
    out.velocities.push_back(MoveFractionRate(m, tau) * d);
  };
  for (std::size_t k = 0; k * dt < timing.duration; ++k) {
    out.times.push_back(k * dt);
    at(k * dt);
  }
  out.times.push_back(timing.duration);
  at(timing.duration);
  return out;
}

Timing TimePath(const Path& path, const MoveParameters& p) {
  return TimePath(path, std::vector<MoveParameters>(path.empty() ? 0 : path.size() - 1, p));
}

Timing TimePath(const Path& path, const std::vector<MoveParameters>& moves) {
  Timing timing;
  if (path.empty()) return timing;
  if (moves.size() + 1 != path.size()) {
    throw std::invalid_argument("TimePath needs one move per segment");
  }
  timing.time_from_start.push_back(0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const MoveProfile m = ProfileMove(path[i - 1], path[i], moves[i - 1]);
    timing.duration += m.duration;
    timing.time_from_start.push_back(timing.duration);
    timing.peak_speed = timing.peak_speed.cwiseMax(m.peak_speed);
    timing.peak_accel = timing.peak_accel.cwiseMax(m.peak_accel);
    timing.moves.push_back(m);
  }
  return timing;
}

}  // namespace urplan
