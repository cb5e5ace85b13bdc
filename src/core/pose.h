// A rigid pose: a position and a rotation matrix (in the world frame unless said otherwise), and
// the pendant's form of it, p[x, y, z, rx, ry, rz]: metres and a rotation vector (the unit axis
// times the angle, radians), as URScript's get_actual_tcp_pose() returns it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace urplan {

struct Pose {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  // Unit quaternion (w, x, y, z) with w >= 0.
  Eigen::Vector4d quat() const;
  // This pose followed by `other` expressed in this pose's frame.
  Pose operator*(const Pose& other) const { return {pos + rot * other.pos, rot * other.rot}; }
  Pose Inverse() const { return {-(rot.transpose() * pos), rot.transpose()}; }
};

// The rotation about r / |r| by |r| radians (Rodrigues; exact near r = 0).
Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& r);
// The rotation vector of a rotation matrix, angle in [0, pi] (the pendant's choice; at exactly
// pi either sign of the axis is the same rotation).
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& rot);

// p[x, y, z, rx, ry, rz] <-> Pose.
using PendantPose = std::array<double, 6>;
Pose FromPendant(const PendantPose& p);
PendantPose ToPendant(const Pose& pose);

// The frame a pose is given in: the arm's base (the body that carries the first joint) or the
// world.
enum class PoseFrame { kBase, kWorld };

// A pose target as the user gave it: where to put the TCP or another frame.
struct PoseTarget {
  PendantPose pose{};  // metres and a rotation vector
  PoseFrame frame = PoseFrame::kBase;
  std::string site;  // empty: the scene's TCP; else a site ("flange") or BODY:X,Y,Z
};

// The angle of the rotation that takes a to b (radians, in [0, pi]).
double RotationDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace urplan
