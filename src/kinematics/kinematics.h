// Forward kinematics of the arm: the world pose of a site or of the TCP for a joint configuration.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>

#include "src/core/pose.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"

namespace urplan {

class Kinematics {
 public:
  explicit Kinematics(std::shared_ptr<const Scene> scene);
  Kinematics(const Kinematics&) = delete;
  Kinematics& operator=(const Kinematics&) = delete;

  // The world pose of `site` at configuration q (runs mj_kinematics only).
  Pose SitePose(const JointVector& q, int site);
  // The TCP's world pose; throws InputError when the scene has no TCP (Scene::tcp()).
  Pose TcpPose(const JointVector& q);
  // The world pose of any frame fixed to a body (a Tcp from ResolveTcp).
  Pose FramePose(const JointVector& q, const Tcp& frame);

 private:
  std::shared_ptr<const Scene> scene_;
  DataPtr data_;
};

}  // namespace urplan
