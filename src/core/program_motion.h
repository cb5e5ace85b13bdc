// The motion a robot program commands, as one value: what export builds and writes, what the
// program reader reads back (src/io/urscript.h), what the verifier certifies
// (src/certify/verifier.h) and what playback times (src/render/playback.h). A trajectory without
// a program is the same motion with one movej's parameters everywhere (Uniform).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "src/core/path.h"
#include "src/core/timing.h"

namespace urplan {

// Before any motion the program halts unless every joint is within `tolerance` (rad) of `start`.
struct StartGuard {
  JointVector start = JointVector::Zero();
  double tolerance = 0.0;
};

struct ProgramMotion {
  Path path;                          // the movej targets
  std::vector<MoveParameters> moves;  // moves[i]: the movej that goes from path[i] to path[i+1]
  // blend[i]: the blend radius at path[i] (metres); 0 where the arm stops: the last target and
  // targets followed by a sleep. (A blend at the first target, which the arm reaches from
  // wherever it is, cannot be certified: the verifier says so.)
  std::vector<double> blend;
  std::vector<double> hold;  // hold[i]: seconds of sleep at path[i] (before the first movej: 0)
  double sleep_s = 0.0;      // total time spent in sleep
  std::optional<StartGuard> guard;  // the start guard, when the program has one
  MoveParameters first_move;        // the movej that goes to path[0] from wherever the arm is

  // `path` run with `move` everywhere: its blend radius at every interior waypoint, no sleeps,
  // no guard.
  static ProgramMotion Uniform(const Path& path, const MoveParameters& move);
  // Empty when the per-waypoint and per-segment lists fit the path, else what does not.
  std::string Inconsistency() const;
};

// How far a configuration is from a motion's path, in the joint-space max norm (the norm of a
// start guard's tolerance): the least, over the movej segments and the start guard's box, of the
// largest joint offset. `joint` is the joint that sets it at the nearest point, `segment` the
// segment it is nearest (-1: the start box).
struct PathDistance {
  double distance = 0.0;
  int joint = 0;
  int segment = -1;
};
PathDistance DistanceToPath(const ProgramMotion& motion, const JointVector& q);
// The same to one part of it: a segment (0-based), or -1 for the start box (the first target
// alone when there is no guard).
PathDistance DistanceToPart(const ProgramMotion& motion, int part, const JointVector& q);

// The part of the motion the controller executes when its target (RTDE target_q) is `target`:
// the segment whose line the target lies on (within kOnPath; at a waypoint, the later segment,
// the one it starts next), else -1 while the target lies in the start box (the first movej,
// from wherever the guard let the arm begin), else kOffPath.
inline constexpr double kOnPath = 1e-7;
inline constexpr int kOffPath = -2;
int ExecutingPart(const ProgramMotion& motion, const JointVector& target);

// Exactly the same motion: targets, movej parameters, blends, holds, sleeps and guard.
bool SameMotion(const ProgramMotion& a, const ProgramMotion& b);

}  // namespace urplan
