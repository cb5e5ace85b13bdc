// A rigid pose in the world frame: a position and a rotation matrix.
#pragma once

#include <Eigen/Core>

namespace urplan {

struct Pose {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  // Unit quaternion (w, x, y, z) with w >= 0.
  Eigen::Vector4d quat() const;
};

}  // namespace urplan
