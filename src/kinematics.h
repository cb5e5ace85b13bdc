// Forward kinematics of the arm: the world pose of a site for a joint configuration.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>

#include "src/scene.h"

namespace urplan {

struct Pose {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  // Unit quaternion (w, x, y, z) with w >= 0.
  Eigen::Vector4d quat() const;
};

class Kinematics {
 public:
  explicit Kinematics(std::shared_ptr<const Scene> scene);
  ~Kinematics();
  Kinematics(const Kinematics&) = delete;
  Kinematics& operator=(const Kinematics&) = delete;

  // The world pose of `site` at configuration q (runs mj_kinematics only).
  Pose SitePose(const JointVector& q, int site);
  Pose TcpPose(const JointVector& q) { return SitePose(q, scene_->tcp_site()); }

 private:
  std::shared_ptr<const Scene> scene_;
  mjData* data_ = nullptr;
};

}  // namespace urplan
