#include "planners/smoother.h"

#include <algorithm>

namespace urplan {
namespace {}  // namespace

Path RemoveVisibleWaypoints(const Path& path, MotionValidator& motion, const StopCondition& stop) {
  Path out = path;
  bool changed = true;
  while (changed && out.size() > 2) {
    changed = false;
    for (std::size_t i = 1; i + 1 < out.size();) {
      if (stop()) return out;
      if (motion.ValidBetweenValid(out[i - 1], out[i + 1])) {
        out.erase(out.begin() + static_cast<long>(i));
        changed = true;
      } else {
        ++i;
      }
    }
  }
  return out;
}

Path PruneToFarthestVisible(const Path& path, MotionValidator& motion, const StopCondition& stop) {
  if (path.size() <= 2) return path;
  Path out = {path.front()};
  std::size_t from = 0;
  while (from + 1 < path.size()) {
    std::size_t to = from + 1;  // a path's own segment is already valid
    for (std::size_t j = path.size() - 1; j > from + 1; --j) {
      if (stop()) return path;
      if (motion.ValidBetweenValid(path[from], path[j])) {
        to = j;
        break;
      }
    }
    out.push_back(path[to]);
    from = to;
  }
  return out;
}

Path Shortcut(const Path& path, MotionValidator& motion, std::mt19937_64& rng, int attempts,
              const StopCondition& stop, double min_gain) {
  Path out = path;
  double length = PathLength(out);
  const int patience = std::max(1, attempts / 4);
  int idle = 0;
  for (int attempt = 0; attempt < attempts && out.size() > 2 && idle < patience; ++attempt) {
    if (stop()) break;
    ++idle;
    // Two points on different segments i < j: a = on segment (i, i+1), b = on (j, j+1).
    const int segments = static_cast<int>(out.size()) - 1;
    std::uniform_int_distribution<int> pick(0, segments - 1);
    int i = pick(rng), j = pick(rng);
    if (i == j) continue;
    if (i > j) std::swap(i, j);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double ta = unit(rng), tb = unit(rng);
    const JointVector a = out[i] + ta * (out[i + 1] - out[i]);
    const JointVector b = out[j] + tb * (out[j + 1] - out[j]);
    Path next(out.begin(), out.begin() + i + 1);
    next.push_back(a);
    next.push_back(b);
    next.insert(next.end(), out.begin() + j + 1, out.end());
    const double next_length = PathLength(next);
    if (next_length > length - min_gain) continue;  // not worth a check
    // The three segments the shortcut creates are all checked: out[i]->a, a->b, b->out[j+1].
    if (!motion.Valid(a, b)) continue;
    // The other two lie on the path's own segments.
    if (!motion.ValidPart(out[i], out[i + 1], out[i], a, true) ||
        !motion.ValidPart(out[j], out[j + 1], b, out[j + 1], false)) {
      continue;
    }
    out = std::move(next);
    length = next_length;
    idle = 0;
  }
  return out;
}

Path RemoveCollinear(const Path& path, double tolerance) {
  if (path.size() <= 2) return path;
  Path out = {path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const JointVector in = path[i] - out.back(), onward = path[i + 1] - path[i];
    const double n_in = in.norm(), n_on = onward.norm();
    // A repeated waypoint, or one where the direction does not turn, is not a stop.
    if (n_in <= tolerance || n_on <= tolerance) continue;  // a repeat: judged at its twin
    if ((in / n_in - onward / n_on).norm() <= tolerance) continue;
    out.push_back(path[i]);
  }
  out.push_back(path.back());
  return out;
}

Path Smooth(const Path& path, MotionValidator& motion, std::mt19937_64& rng, int attempts,
            const StopCondition& stop) {
  Path out = PruneToFarthestVisible(path, motion, stop);
  out = RemoveVisibleWaypoints(out, motion, stop);
  out = Shortcut(out, motion, rng, attempts, stop);
  out = RemoveVisibleWaypoints(out, motion, stop);
  return RemoveCollinear(out);
}

}  // namespace urplan
