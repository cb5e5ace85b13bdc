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

// Exactly the same motion: targets, movej parameters, blends, holds, sleeps and guard.
bool SameMotion(const ProgramMotion& a, const ProgramMotion& b);

}  // namespace urplan
