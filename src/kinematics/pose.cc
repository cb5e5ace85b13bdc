#include "src/kinematics/pose.h"

#include <mujoco/mujoco.h>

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

}  // namespace urplan
