// The tube `send --follow` holds a program to, and what the arm can sweep once it leaves it.
// The follower stops the program when the arm is farther than `tube` (max norm, rad) from the
// part of the path the controller executes (src/core/program_motion.h: ExecutingPart). From the
// moment it leaves, the arm may go on for the reaction time: up to `silence` seconds before the
// follower hears of it (the longest it goes without an RTDE sample before it calls its sight
// lost, and stops anyway), then each stop command's deadline (the dashboard server's `stop`,
// then a `stopj(decel)` program), and then it decelerates. A joint moving at v travels
//   v * reaction + v^2 / (2 decel)
// beyond the tube (stopj decelerates the leading axis at decel and the others in proportion;
// UR does not document the dashboard stop's deceleration, and the bound takes it to be at least
// decel). With the peak joint speed the movej timing model gives each segment, the tube of
// radius tube + that travel around the segment is what the certificate covers (CertifyTube).
// The model assumes the arm moves no faster than the program commands; a joint that runs away
// faster than that is outside it.
#pragma once

#include <string>
#include <vector>

#include "src/core/program_motion.h"

namespace urplan {

struct FollowTube {
  double tube = 0.01;           // rad: the trigger, around the executing part of the path
  double silence = 0.1;         // s: RTDE silence that is a lost sight
  double stop_deadline = 0.05;  // s: each stop command's (dashboard stop, then the stopj program)
  double decel = 4.0;           // rad/s^2: stopj's deceleration (of the leading axis)

  // Seconds from leaving the tube to the last stop command sent.
  double Reaction() const { return silence + 2 * stop_deadline; }
  // rad: how far a joint at `speed` (rad/s) travels beyond the tube before it stands still.
  double StopTravel(double speed) const { return speed * Reaction() + speed * speed / (2 * decel); }
};

// Why these numbers cannot be a follow tube (empty when they can): each finite, the tube at
// least kMinFollowTube (the servo's tracking error at rest is ~1e-5 rad: a tube below it stops
// a healthy run), silence at least one 125 Hz sample period and at most 10 s, the deadline in
// (0, 1] s, the deceleration in (0, 40] rad/s^2.
inline constexpr double kMinFollowTube = 1e-4;
std::string FollowTubeProblem(const FollowTube& tube);

// Per part of a motion: the peak joint speed (the faster of the part's own and the next part's,
// where a stop decided on it may be carried out) and the radius the certificate must cover.
struct FollowRadii {
  // The start box (with a guard): the first movej from the guard box's far corner; its radius is
  // added to the guard's tolerance (and kStartGuardMargin). 0 without a guard.
  double start_speed = 0.0, start_radius = 0.0;
  std::vector<double> speed, radius;  // per segment
};
// Throws InputError for a motion the timing model rejects.
FollowRadii FollowTubeRadii(const ProgramMotion& motion, const FollowTube& tube);

}  // namespace urplan
