// The joint path of a straight TCP line (URScript movel: the tool moves linearly in Cartesian
// space, its orientation turning about one fixed axis), as the controller follows it: the inverse
// kinematics of every point of the line on the branch the line starts on. This builds the path
// and refuses a line the controller could not run, naming where on it: out of reach, near a
// singularity, across a branch change, outside the joint limits, or faster than the joint speed
// limit at its tool speed. (It does not certify the path collision-free: that is the certify
// layer's, issue 26.)
#pragma once

#include <string>
#include <vector>

#include "src/core/path.h"
#include "src/core/pose.h"
#include "src/kinematics/inverse_kinematics.h"

namespace urplan {

// The pose at s in [0, 1] of the line from `from` to `to`: the position linear, the rotation
// turning about the fixed axis of from.rot^T to.rot at a constant rate.
Pose LinePose(const Pose& from, const Pose& to, double s);

struct LineOptions {
  double max_step = 0.0005;      // metres of TCP travel between samples
  double max_turn = 8.7e-4;      // radians of TCP rotation between samples (0.05 degrees)
  double tool_speed = 0.25;      // m/s, movel's v
  double max_joint_speed = kPi;  // rad/s
  // Below this smallest singular value of the 6 x 6 Jacobian (metres and radians per radian) the
  // line is refused as near a singularity: the joint speeds grow without bound there.
  double min_singular_value = 0.01;
};

struct LinePath {
  bool ok = false;
  std::string refusal;            // why not, naming where: "at s = 0.42 (21 mm along it): ..."
  double refused_s = -1.0;        // where (s in [0, 1]), when refused
  std::vector<double> s;          // every sample's parameter, 0 first and 1 last
  Path q;                         // the joints at each sample
  int branch = -1;                // the closed-form branch followed
  double min_singular_value = 0;  // over the samples
  double max_joint_speed = 0;     // rad/s at the tool speed, over the samples
  double length = 0;              // metres of TCP travel
};

// The joints at s of the line from `from` to `to` on closed-form branch `branch`, the copy
// nearest `near` (whole turns); false when that branch has no solution reproducing the pose.
bool LineJoints(const InverseKinematics& ik, const Pose& from, const Pose& to, int branch,
                const JointVector& near, double s, JointVector* q);

// The 6 x 6 geometric Jacobian of the frame at q in the base frame (central differences of the
// forward kinematics: rows 0-2 the frame point's velocity, rows 3-5 the angular velocity, per
// radian of each joint).
Eigen::Matrix<double, 6, kArmJoints> FrameJacobian(const InverseKinematics& ik,
                                                   const JointVector& q);
// Its smallest singular value.
double SmallestSingularValue(const InverseKinematics& ik, const JointVector& q);

// The line's twist per unit of s (constant along it): the position's rate, then the angular
// velocity in the base frame.
Eigen::Matrix<double, 6, 1> LineTwist(const Pose& from, const Pose& to);

// A line whose orientation turns by more than pi minus this (rad) is refused: at pi both ways
// round are equally short and the controller's choice is a tie. The controller starts the line
// from its measured pose; at rest each joint is within kStartGuardMargin (1e-4 rad, ten times the
// servo's tracking error) of where urplan certified it, and six joints turn the tool by at most
// 6e-4 rad; the target's printed digits add less than 1e-12. 1e-3 rad (0.057 deg) covers both.
inline constexpr double kLineTurnTieMargin = 1e-3;

// The line from the frame's pose at q0 to `to` (the base frame). Needs an arm with the closed
// form (InverseKinematics::closed_form()); otherwise refused, saying so.
LinePath BuildLine(InverseKinematics& ik, const Scene& scene, const JointVector& q0, const Pose& to,
                   const LineOptions& options = {});

}  // namespace urplan
