#include "src/kinematics/line_path.h"

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>

namespace urplan {
namespace {

std::string Where(double s, double length) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "at s = %.4f (%.1f mm along it): ", s, s * length * 1e3);
  return buf;
}

// `q` moved by whole turns, joint by joint, to the copy nearest `near`.
JointVector Unwrapped(JointVector q, const JointVector& near) {
  for (int i = 0; i < kArmJoints; ++i) q[i] += 2 * kPi * std::round((near[i] - q[i]) / (2 * kPi));
  return q;
}

}  // namespace

Eigen::Matrix<double, 6, kArmJoints> FrameJacobian(const InverseKinematics& ik,
                                                   const JointVector& q) {
  Eigen::Matrix<double, 6, kArmJoints> j;
  constexpr double h = 1e-6;
  for (int i = 0; i < kArmJoints; ++i) {
    JointVector a = q, b = q;
    a[i] -= h;
    b[i] += h;
    const Pose pa = ik.Forward(a), pb = ik.Forward(b);
    j.block<3, 1>(0, i) = (pb.pos - pa.pos) / (2 * h);
    j.block<3, 1>(3, i) = RotationVector(pb.rot * pa.rot.transpose()) / (2 * h);
  }
  return j;
}

double SmallestSingularValue(const InverseKinematics& ik, const JointVector& q) {
  const Eigen::Matrix<double, 6, kArmJoints> j = FrameJacobian(ik, q);
  // Dynamic size: GCC 12 reports a false "maybe uninitialized" inside Eigen's fixed-size SVD.
  const Eigen::MatrixXd dynamic = j;
  return Eigen::JacobiSVD<Eigen::MatrixXd>(dynamic).singularValues().minCoeff();
}

Pose LinePose(const Pose& from, const Pose& to, double s) {
  const Eigen::Vector3d turn = RotationVector(from.rot.transpose() * to.rot);
  return {from.pos + s * (to.pos - from.pos), from.rot * RotationFromVector(s * turn)};
}

Eigen::Matrix<double, 6, 1> LineTwist(const Pose& from, const Pose& to) {
  Eigen::Matrix<double, 6, 1> v;
  v.head<3>() = to.pos - from.pos;
  v.tail<3>() = from.rot * RotationVector(from.rot.transpose() * to.rot);
  return v;
}

bool LineJoints(const InverseKinematics& ik, const Pose& from, const Pose& to, int branch,
                const JointVector& near, double s, JointVector* q) {
  std::array<JointVector, 8> qs;
  std::array<int, 8> branches;
  std::array<bool, 8> reproduces;
  std::vector<std::string> singular;
  std::string message;
  const int n = ik.ClosedFormBranches(LinePose(from, to, s), near, &qs, &branches, &reproduces,
                                      &singular, &message);
  for (int k = 0; k < n; ++k) {
    if (branches[k] == branch && reproduces[k]) {
      *q = Unwrapped(qs[k], near);
      return true;
    }
  }
  return false;
}

LinePath BuildLine(InverseKinematics& ik, const Scene& scene, const JointVector& q0, const Pose& to,
                   const LineOptions& o) {
  LinePath out;
  auto refuse = [&](double s, const std::string& why) {
    out.ok = false;
    out.refused_s = s;
    out.refusal = Where(s, out.length) + why;
    return out;
  };
  if (!ik.closed_form()) {
    out.refusal =
        "a straight line needs an arm with the UR structure (the closed-form inverse "
        "kinematics): " +
        ik.structure_note();
    return out;
  }
  const Pose from = ik.Forward(q0);
  out.length = (to.pos - from.pos).norm();
  const double turn = RotationVector(from.rot.transpose() * to.rot).norm();
  if (out.length <= 0 && turn <= 0) return refuse(0, "the line has no length");
  // A turn of (nearly) pi: both ways round reach the target's orientation, and which one the
  // controller takes is a rounding tie in its own numbers (its measured start pose, the target's
  // printed digits); urplan could certify one way while the arm goes the other.
  if (turn > kPi - kLineTurnTieMargin) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the line turns the tool by %.6f rad, within %.4g rad of pi: the controller "
                  "may turn either way round (a tie in its rounding); split the line into two "
                  "that each turn less",
                  turn, kLineTurnTieMargin);
    return refuse(0, buf);
  }
  const int steps = std::max(
      1, static_cast<int>(std::ceil(std::max(out.length / o.max_step, turn / o.max_turn))));

  out.min_singular_value = SmallestSingularValue(ik, q0);
  if (out.min_singular_value < o.min_singular_value) {
    char buf[128];
    std::snprintf(buf, sizeof buf,
                  "the line starts near a singularity (smallest singular value of the Jacobian "
                  "%.4g, below %.4g)",
                  out.min_singular_value, o.min_singular_value);
    return refuse(0, buf);
  }
  // The branch the line starts on: the closed-form solution at the start that is q0.
  std::array<JointVector, 8> qs;
  std::array<int, 8> branches;
  std::array<bool, 8> reproduces;
  std::vector<std::string> singular;
  std::string message;
  int n = ik.ClosedFormBranches(from, q0, &qs, &branches, &reproduces, &singular, &message);
  for (int k = 0; k < n; ++k) {
    if (reproduces[k] && (Unwrapped(qs[k], q0) - q0).cwiseAbs().maxCoeff() < 1e-6) {
      out.branch = branches[k];
    }
  }
  if (out.branch < 0) return refuse(0, "the start is on no branch of the closed form");
  out.s.push_back(0.0);
  out.q.push_back(q0);
  // Time per sample at the tool speed (a pure rotation: the turn at tool_speed rad/s).
  const double dt = (out.length > 0 ? out.length : turn) / steps / o.tool_speed;
  for (int i = 1; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    const JointVector& previous = out.q.back();
    n = ik.ClosedFormBranches(LinePose(from, to, s), previous, &qs, &branches, &reproduces,
                              &singular, &message);
    int found = -1;
    for (int k = 0; k < n; ++k) {
      if (branches[k] == out.branch && reproduces[k]) found = k;
    }
    if (found < 0) {
      return refuse(s, "the line leaves the arm's reach on its branch" +
                           (message.empty() ? std::string() : " (" + message + ")") +
                           "; the controller would stop there");
    }
    const JointVector q = Unwrapped(qs[found], previous);
    const double sigma = SmallestSingularValue(ik, q);
    out.min_singular_value = std::min(out.min_singular_value, sigma);
    if (sigma < o.min_singular_value) {
      std::string which;
      for (const std::string& w : singular) which += (which.empty() ? "" : ", ") + w;
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "the line passes near a%s singularity (smallest singular value of the "
                    "Jacobian %.4g, below %.4g)",
                    which.empty() ? "" : (" " + which).c_str(), sigma, o.min_singular_value);
      return refuse(s, std::string(buf) + "; the controller would stop there");
    }
    int joint = 0;
    const double jump = (q - previous).cwiseAbs().maxCoeff(&joint);
    const double speed = jump / dt;
    out.max_joint_speed = std::max(out.max_joint_speed, speed);
    // A step that turns a joint by more than the Jacobian allows for this much travel is a
    // change of branch (a flip), not motion along the line.
    if (jump > 0.1) {
      return refuse(s, scene.joint_names()[joint] + " jumps by " + std::to_string(jump) +
                           " rad between two samples: the solution changes branch there");
    }
    if (speed > o.max_joint_speed) {
      char buf[160];
      std::snprintf(buf, sizeof buf, " turns at %.3f rad/s at the tool speed %.3g m/s, above %.3f",
                    speed, o.tool_speed, o.max_joint_speed);
      return refuse(s, scene.joint_names()[joint] + buf);
    }
    const auto violations = scene.LimitViolations(q);
    if (!violations.empty()) {
      return refuse(
          s, "the line leaves the joint limits: " + scene.DescribeViolation(violations[0], true));
    }
    out.s.push_back(s);
    out.q.push_back(q);
  }
  out.ok = true;
  return out;
}

}  // namespace urplan
