#include "src/core/pose.h"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>

namespace urplan {

Eigen::Vector4d Pose::quat() const {
  mjtNum mat[9], q[4];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) mat[3 * r + c] = rot(r, c);
  }
  mju_mat2Quat(q, mat);
  Eigen::Vector4d out(q[0], q[1], q[2], q[3]);
  out.normalize();
  return out[0] < 0 ? Eigen::Vector4d(-out) : out;
}

Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  Eigen::Matrix3d k;
  k << 0, -r[2], r[1], r[2], 0, -r[0], -r[1], r[0], 0;
  // sin(a)/a and (1 - cos(a))/a^2, by their series where the quotients lose digits.
  double s, c;
  if (angle < 1e-4) {
    const double a2 = angle * angle;
    s = 1.0 - a2 / 6.0;
    c = 0.5 - a2 / 24.0;
  } else {
    s = std::sin(angle) / angle;
    c = (1.0 - std::cos(angle)) / (angle * angle);
  }
  return Eigen::Matrix3d::Identity() + s * k + c * k * k;
}

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& rot) {
  // Through the quaternion: 2 atan2(|v|, w) is accurate at every angle, 0 and pi included.
  Eigen::Quaterniond q(rot);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double n = v.norm();
  if (n < 1e-300) return Eigen::Vector3d::Zero();
  const double angle = 2.0 * std::atan2(n, q.w());
  return v * (angle / n);
}

Pose FromPendant(const PendantPose& p) {
  return {Eigen::Vector3d(p[0], p[1], p[2]), RotationFromVector(Eigen::Vector3d(p[3], p[4], p[5]))};
}

PendantPose ToPendant(const Pose& pose) {
  const Eigen::Vector3d r = RotationVector(pose.rot);
  return {pose.pos[0], pose.pos[1], pose.pos[2], r[0], r[1], r[2]};
}

double RotationDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return RotationVector(a.transpose() * b).norm();
}

}  // namespace urplan
