// Positional Jacobians of points on the arm, from MuJoCo's mj_jac, restricted to the arm's six
// joints: d(point)/d(q) as a 3 x 6 matrix.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "src/model/scene.h"

namespace urplan {

using PointJacobian = Eigen::Matrix<double, 3, kArmJoints>;

// Runs mj_kinematics and mj_comPos for q (what mj_jac needs) on d.
void PrepareJacobians(const Scene& scene, const JointVector& q, mjData* d);

// The Jacobian of the world point `point`, moving with `body`; d must be prepared for q.
PointJacobian ArmJacobian(const Scene& scene, const mjData* d, const Eigen::Vector3d& point,
                          int body);

}  // namespace urplan
