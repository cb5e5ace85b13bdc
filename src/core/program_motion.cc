#include "src/core/program_motion.h"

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
