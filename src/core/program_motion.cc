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

PathDistance DistanceToPath(const ProgramMotion& motion, const JointVector& q) {
  PathDistance best;
  best.distance = std::numeric_limits<double>::infinity();
  auto consider = [&](const JointVector& offset, int segment, double slack) {
    int joint = 0;
    const double d = std::max(0.0, offset.cwiseAbs().maxCoeff(&joint) - slack);
    if (d < best.distance) best = {d, joint, segment};
  };
  if (motion.path.empty()) return best;
  // The start box: within the guard's tolerance of the first target, on every joint.
  const double box = motion.guard ? motion.guard->tolerance : 0.0;
  consider(q - motion.path.front(), -1, box);
  for (std::size_t i = 1; i < motion.path.size(); ++i) {
    const JointVector a = motion.path[i - 1], d = motion.path[i] - a;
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
    consider(q - a - s * d, static_cast<int>(i) - 1, 0.0);
  }
  return best;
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
