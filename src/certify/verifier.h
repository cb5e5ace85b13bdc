// Verification of a path as the controller will run it: every segment certified collision-free
// with the required clearance (src/certifier: no sampling), joint limits, start and goal, and the
// joints' peak speeds and accelerations under the movej timing model.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/certify/certifier.h"
#include "src/certify/follow_tube.h"
#include "src/core/path.h"
#include "src/core/program_motion.h"
#include "src/core/timing.h"
#include "src/model/scene.h"

namespace urplan {

struct VerifyOptions {
  double clearance = 0.0;                  // metres every configuration must keep
  MoveParameters move;                     // how a bare path is run (Verify's path overload)
  double max_speed = kPi;                  // rad/s, every UR5 joint
  double max_accel = 15.0;                 // rad/s^2, the limit we check against (an option)
  std::optional<JointVector> start, goal;  // must match when given (1e-9 rad)
  std::vector<JointVector> more_goals;     // with `goal`: alternatives to it (any one matches)
  bool goal_anywhere = false;              // the goal may be any waypoint (a program that returns)
  // A goal given as a pose: the waypoint (the last, or any with goal_anywhere) must put `frame`
  // at `pose` (the arm's base frame) within 1e-6 m and 1e-6 rad.
  struct GoalPose {
    Pose pose;
    Tcp frame;
  };
  std::optional<GoalPose> goal_pose;
  // Certify the tube `send --follow` lets the arm sweep (src/certify/follow_tube.h) around
  // every segment, and the start box widened by it; a program with blends cannot have one.
  std::optional<FollowTube> follow_tube;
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

// With VerifyOptions::follow_tube: the radii certified (per segment, and the start box's extra
// half width), whether every one held, and the least clearance bound over them. (At namespace
// scope: clang cannot construct a nested struct with member initializers inside std::optional
// of its enclosing class.)
struct FollowTubeReport {
  FollowTube tube;
  FollowRadii radii;
  bool certified = false;
  double clearance_bound = 0.0;
  std::int64_t checks = 0;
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
  double start_tolerance = 0.0;             // the motion's start guard's (0: none)
  std::optional<BoxCertificate> start_box;  // with a start guard
  using FollowTubeReport = urplan::FollowTubeReport;
  std::optional<FollowTubeReport> follow_tube;  // with options.follow_tube
  std::vector<Violation> violations;
};

// Verifies a program's motion as the controller runs it: each segment with its own movej, every
// corner with a blend certified (src/certify/blend.h; a blend at the first or last waypoint
// cannot be and is a violation), the sleeps in the duration, and with a start guard every
// configuration of its box certified to keep the clearance (CertifyBox), so that the first movej,
// from wherever the guard lets it begin, is certified too, and its speed and acceleration from
// the box's far corner checked. Throws std::invalid_argument for an inconsistent motion.
VerifyReport Verify(const std::shared_ptr<const Scene>& scene, const ProgramMotion& motion,
                    const VerifyOptions& options);
// A path run with options.move everywhere (ProgramMotion::Uniform).
VerifyReport Verify(const std::shared_ptr<const Scene>& scene, const Path& path,
                    const VerifyOptions& options);

}  // namespace urplan
