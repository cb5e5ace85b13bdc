// Verification of a path as the controller will run it: every segment certified collision-free
// with the required clearance (src/certifier: no sampling), joint limits, start and goal, and the
// joints' peak speeds and accelerations under the movej timing model.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/certify/certifier.h"
#include "src/core/path.h"
#include "src/core/timing.h"
#include "src/model/scene.h"

namespace urplan {

struct VerifyOptions {
  double clearance = 0.0;                  // metres every configuration must keep
  MoveParameters move;                     // how the path will be run
  double max_speed = kPi;                  // rad/s, every UR5 joint
  double max_accel = 15.0;                 // rad/s^2, the limit we check against (an option)
  std::optional<JointVector> start, goal;  // must match when given (1e-9 rad)
  bool goal_anywhere = false;              // the goal may be any waypoint (a program that returns)
  // A goal given as a pose: the waypoint (the last, or any with goal_anywhere) must put `frame`
  // at `pose` (the arm's base frame) within 1e-6 m and 1e-6 rad.
  struct GoalPose {
    Pose pose;
    Tcp frame;
  };
  std::optional<GoalPose> goal_pose;
  // One movej per segment (a program's own parameters); when empty, `move` runs every segment.
  std::vector<MoveParameters> segment_moves;
  // The blend radius at each waypoint (metres); when empty, move.r at every interior waypoint.
  // Every corner with a blend is certified (src/certify/blend.h); a blend at the first or last
  // waypoint cannot be and is a violation.
  std::vector<double> blends;
  double hold_s = 0.0;  // time spent holding still (sleep), added to the duration
  // A program's start guard lets the arm begin anywhere within this many radians of the first
  // waypoint on every joint (0: no guard). Every configuration of that box must keep the
  // clearance (CertifyBox), so the first movej, from wherever the guard lets it begin, is
  // certified too.
  double start_tolerance = 0.0;
  // The movej that goes to the first waypoint (a program's own); when unset, `move`. With a start
  // tolerance, its speed and acceleration from the far corner of the box are checked too.
  std::optional<MoveParameters> first_move;
};

// The box a start guard's tolerance is certified with is this much wider on every joint (rad):
// the guard compares the joints' measured positions, which may differ from the positions the
// controller plans the first movej from by the servo's tracking error at rest (~1e-5 rad).
inline constexpr double kStartGuardMargin = 1e-4;

struct Violation {
  std::string kind;     // "collision", "clearance", "limits", "speed", "acceleration", "start", ...
  std::string message;  // names the segment, joint or geoms
  int segment = -1;
};

struct VerifyReport {
  bool verified = false;
  double min_clearance = 0.0;
  int min_clearance_segment = -1;
  double min_clearance_s = 0.0;
  int geom1 = -1, geom2 = -1;
  int segments = 0;
  int blends = 0;  // blended corners certified
  std::int64_t checks = 0;
  double duration = 0.0;
  std::optional<BoxCertificate> start_box;  // with a start tolerance
  std::vector<Violation> violations;
};

VerifyReport Verify(const std::shared_ptr<const Scene>& scene, const Path& path,
                    const VerifyOptions& options);

}  // namespace urplan
