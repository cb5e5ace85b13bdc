// Inverse kinematics: every configuration within the joint limits that puts a frame (the TCP or
// a site) at a pose given in the arm's base frame.
//
// The arm is read from the compiled model as a product of exponentials: each joint's axis and a
// point on it, and the frame's pose, in the base frame at q = 0. Arms with the UR structure
// (joints 2, 3, 4 parallel and perpendicular to joint 1, joint 5 perpendicular to them, joints 5
// and 6 intersecting: every UR, CB3 and e-Series, from its own model) get the closed form: up to
// 8 branches (shoulder left/right, elbow up/down, wrist flip). Any other arm gets a numeric
// solver: damped least squares on mj_jac from seeded restarts. Either way each solution's 2 pi
// copies within the limits are returned too, and every solution is checked against the forward
// kinematics before it is returned.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "src/core/pose.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"
#include "src/model/tcp.h"

namespace urplan {

struct IkSolution {
  JointVector q = JointVector::Zero();
  // Closed form: bit 0 the shoulder (0: the first root of joint 1), bit 1 the wrist flip, bit 2
  // the elbow; numeric: the index of the distinct solution in the order found. 2 pi copies share
  // their branch. Copies more than 3 turns away (limits wider than +-6 pi) are not returned.
  int branch = 0;
};

struct IkOutcome {
  std::vector<IkSolution> solutions;  // within the limits, by branch, then copies
  bool closed_form = false;
  // "shoulder", "elbow", "wrist" when the pose is at (within 1e-7 rad of) such a singularity. At a
  // wrist singularity joint 6 and joints 2-4 turn about parallel axes, and one of infinitely many
  // solutions per branch is returned (joint 6 held at the --near value).
  std::vector<std::string> singular;
  // Why there is no solution, when there is none: unreachable, or reachable only outside the
  // joint limits.
  std::string message;
  std::int64_t iterations = 0;  // numeric: Newton steps taken, all restarts
};

struct IkOptions {
  // Where a free joint is held at a singularity, and the numeric solver's first start.
  JointVector near = JointVector::Zero();
  int restarts = 48;       // numeric: random starts after the first (from `near`)
  std::uint64_t seed = 1;  // numeric: the restarts' generator
  bool copies = true;      // add every solution's 2 pi copies within the limits
  bool force_numeric = false;
};

// Residual tolerances every returned solution meets (forward kinematics vs the target).
inline constexpr double kIkPositionTolerance = 1e-10;  // metres
inline constexpr double kIkRotationTolerance = 1e-10;  // radians

class InverseKinematics {
 public:
  // `frame`: the TCP (Scene::tcp()) or a site (ResolveTcp). Throws InputError when some arm
  // joint does not move it.
  InverseKinematics(std::shared_ptr<const Scene> scene, const Tcp& frame);
  InverseKinematics(const InverseKinematics&) = delete;
  InverseKinematics& operator=(const InverseKinematics&) = delete;

  // Whether the arm has the UR structure (and the closed form is used).
  bool closed_form() const { return closed_form_; }
  // Why it has not (for messages), empty when it has.
  const std::string& structure_note() const { return structure_note_; }

  // The frame's pose in the base frame at q (product of exponentials, no MuJoCo call).
  Pose Forward(const JointVector& q) const;

  // Every solution within the limits for a pose of the frame in the base frame.
  IkOutcome Solve(const Pose& target, const IkOptions& options = {});

  // The branches of the closed form before limits and copies (for benchmarks and tests); their
  // count is returned, the solutions in `out` (at most 8), and for each whether its forward
  // kinematics reproduces the target within the tolerances. Requires closed_form().
  int ClosedFormBranches(const Pose& target, const JointVector& near,
                         std::array<JointVector, 8>* out, std::array<int, 8>* branches,
                         std::array<bool, 8>* reproduces, std::vector<std::string>* singular,
                         std::string* message) const;

  // Damped least squares from q toward the target on MuJoCo's kinematics and mj_jac; true when
  // it converged within the tolerances (q is then the solution).
  bool Newton(const Pose& target, JointVector* q, std::int64_t* iterations, int max_steps = 100);

 private:
  void ReadChain();
  // The motion of joint i turned by `angle` (from the reference configuration).
  Pose Turn(int i, double angle) const;
  void CheckStructure();

  std::shared_ptr<const Scene> scene_;
  Tcp frame_;
  DataPtr data_;
  // In the base frame at q = 0: joint axes (unit), a point on each, the frame's pose.
  std::array<Eigen::Vector3d, kArmJoints> w_, p_;
  Pose m_;
  std::array<Eigen::Matrix3d, kArmJoints> k_, k2_;  // each axis's cross-product matrix, squared
  bool closed_form_ = false;
  std::string structure_note_;
  // Closed-form constants (CheckStructure).
  Eigen::Vector3d u_, e2_, eb_;  // joints 2-4's axis; a basis of the plane across it
  std::array<double, 3> s_{};    // +-1: joints 2, 3, 4 along u or against it
  double d_ = 0;                 // u-offset of joint 5's axis from joint 1's
  Eigen::Vector3d c_t_, w6_t_;   // the wrist centre and joint 6's axis in the frame
  double phi5_ = 0, h5_ = 1;     // joint 5: u . w6(theta5) = h5 cos(theta5 - phi5)
  // The plane across u: joint 2's axis, the links from it to joint 3's and from there to joint
  // 4's, their lengths, and the angle between them.
  Eigen::Vector2d a2_, v_, w2_;
  double l1_ = 0, l2_ = 0, angle_vw_ = 0;
};

}  // namespace urplan
