// The UR controller's movej timing model (r = 0): each move is a joint-space straight line from
// the previous target; all joints are synchronised to the leading axis (largest |dq|), which
// follows a trapezoidal velocity profile with acceleration a and speed v, or a triangular one when
// it cannot reach v; t > 0 sets the duration instead. sleep(s) holds still.
#pragma once

#include <vector>

#include "src/core/path.h"

namespace urplan {

struct MoveParameters {
  double a = 1.0;  // rad/s^2 (the report's value; URScript's default is 1.4)
  double v = 1.0;  // rad/s (the report's value; URScript's default is 1.05)
  double t = 0.0;  // s; > 0 sets the move's duration
  double r = 0.0;  // blend radius [m]; timing assumes r = 0 (a stop at every target)
};

// One move's profile, for its leading axis and for every joint.
struct MoveProfile {
  double duration = 0.0;                         // s
  double accel_time = 0.0;                       // s spent accelerating (and as long decelerating)
  double lead_distance = 0.0;                    // rad, the leading axis' |dq|
  double lead_speed = 0.0;                       // rad/s, peak speed of the leading axis
  double lead_accel = 0.0;                       // rad/s^2, its acceleration
  JointVector peak_speed = JointVector::Zero();  // per joint, |peak velocity|
  JointVector peak_accel = JointVector::Zero();  // per joint, |acceleration|
};

// The profile of one move from a to b; throws InputError for a, v <= 0 or a negative t.
MoveProfile ProfileMove(const JointVector& a, const JointVector& b, const MoveParameters& p);

// Fraction of the move done (0..1) at time tau into it.
double MoveFraction(const MoveProfile& profile, double tau);

// Its rate (1/s) at tau: the leading axis' speed over its distance; a joint's velocity is its
// |dq| share of the move times this.
double MoveFractionRate(const MoveProfile& profile, double tau);

struct Timing {
  std::vector<double> time_from_start;  // per waypoint: 0 for the first
  std::vector<MoveProfile> moves;       // per segment
  double duration = 0.0;
  JointVector peak_speed = JointVector::Zero();
  JointVector peak_accel = JointVector::Zero();
};

// Times a path as consecutive movej moves with the same parameters.
Timing TimePath(const Path& path, const MoveParameters& p);
// The same with each segment's own parameters (moves[i] for path[i] -> path[i + 1]).
Timing TimePath(const Path& path, const std::vector<MoveParameters>& moves);

// A path run as movej moves with `p`, sampled every dt seconds from 0 (and at its end): the
// times, the joints and the joint velocities there (rad/s; at a waypoint, 0: each move stops).
struct PathSamples {
  std::vector<double> times;
  Path positions;
  Path velocities;
};
// Throws InputError for dt <= 0 or more than 10 million samples.
PathSamples SamplePath(const Path& path, const MoveParameters& p, double dt);

}  // namespace urplan
