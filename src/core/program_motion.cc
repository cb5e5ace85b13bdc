#include "src/core/program_motion.h"

#include <algorithm>
#include <limits>

namespace urplan {
namespace {

bool SameMove(const MoveParameters& x, const MoveParameters& y) {
  return x.a == y.a && x.v == y.v && x.t == y.t && x.r == y.r;
}

}  // namespace

ProgramMotion ProgramMotion::Uniform(const Path& path, const MoveParameters& move) {
  ProgramMotion m;
  m.path = path;
  m.moves.assign(path.empty() ? 0 : path.size() - 1, move);
  m.blend.assign(path.size(), 0.0);
  for (std::size_t i = 1; i + 1 < path.size(); ++i) m.blend[i] = move.r;
  m.hold.assign(path.size(), 0.0);
  m.first_move = move;
  return m;
}

std::string ProgramMotion::Inconsistency() const {
  const std::size_t n = path.size();
  if (moves.size() != (n == 0 ? 0 : n - 1)) return "it needs one movej per segment";
  if (blend.size() != n) return "it needs one blend radius per waypoint";
  if (hold.size() != n) return "it needs one hold per waypoint";
  return "";
}

namespace {

// The nearest point of the segment a -> b to q in the max norm, as an offset from it.
JointVector OffsetFromSegment(const JointVector& a, const JointVector& b, const JointVector& q) {
  const JointVector d = b - a;
  // max_j |q_j - a_j - s d_j| is convex in s: golden-section search on [0, 1].
  auto f = [&](double s) { return (q - a - s * d).cwiseAbs().maxCoeff(); };
  double lo = 0.0, hi = 1.0;
  constexpr double kPhi = 0.6180339887498949;
  double x1 = hi - kPhi * (hi - lo), x2 = lo + kPhi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < 80; ++k) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kPhi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kPhi * (hi - lo);
      f2 = f(x2);
    }
  }
  double s = (lo + hi) / 2;
  for (const double end : {0.0, 1.0}) {
    if (f(end) < f(s)) s = end;
  }
  // Where the least is reached along a stretch (a joint off the segment's direction sets it),
  // the Euclidean projection is among the nearest points: taken, so that the joint named is the
  // one that is off, not one that the search happened to trade against it.
  const double dd = d.squaredNorm();
  if (dd > 0) {
    const double projection = std::clamp((q - a).dot(d) / dd, 0.0, 1.0);
    if (f(projection) <= f(s) + 1e-15) s = projection;
  }
  return q - a - s * d;
}

PathDistance Measure(const JointVector& offset, int part, double slack) {
  PathDistance out;
  out.distance = std::max(0.0, offset.cwiseAbs().maxCoeff(&out.joint) - slack);
  out.segment = part;
  return out;
}

}  // namespace

PathDistance DistanceToPart(const ProgramMotion& motion, int part, const JointVector& q) {
  if (part < 0) {
    // The start box: within the guard's tolerance of the first target, on every joint.
    const double box = motion.guard ? motion.guard->tolerance : 0.0;
    return Measure(q - motion.path.front(), -1, box);
  }
  const auto i = static_cast<std::size_t>(part);
  return Measure(OffsetFromSegment(motion.path[i], motion.path[i + 1], q), part, 0.0);
}

PathDistance DistanceToPath(const ProgramMotion& motion, const JointVector& q) {
  PathDistance best;
  best.distance = std::numeric_limits<double>::infinity();
  if (motion.path.empty()) return best;
  for (int part = -1; part + 1 < static_cast<int>(motion.path.size()); ++part) {
    const PathDistance d = DistanceToPart(motion, part, q);
    if (d.distance < best.distance) best = d;
  }
  return best;
}

int ExecutingPart(const ProgramMotion& motion, const JointVector& target) {
  if (motion.path.empty()) return kOffPath;
  for (int part = static_cast<int>(motion.path.size()) - 2; part >= 0; --part) {
    if (DistanceToPart(motion, part, target).distance <= kOnPath) return part;
  }
  return DistanceToPart(motion, -1, target).distance <= kOnPath ? -1 : kOffPath;
}

bool SameMotion(const ProgramMotion& a, const ProgramMotion& b) {
  if (a.path != b.path || a.blend != b.blend || a.hold != b.hold || a.sleep_s != b.sleep_s) {
    return false;
  }
  if (a.moves.size() != b.moves.size() || !SameMove(a.first_move, b.first_move)) return false;
  for (std::size_t i = 0; i < a.moves.size(); ++i) {
    if (!SameMove(a.moves[i], b.moves[i])) return false;
  }
  if (a.guard.has_value() != b.guard.has_value()) return false;
  return !a.guard || (a.guard->start == b.guard->start && a.guard->tolerance == b.guard->tolerance);
}

}  // namespace urplan
