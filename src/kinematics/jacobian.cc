#include "src/kinematics/jacobian.h"

#include <vector>

namespace urplan {

void PrepareJacobians(const Scene& scene, const JointVector& q, mjData* d) {
  const mjModel* m = scene.query_model();
  scene.SetArmQpos(q, d->qpos);
  mj_kinematics(m, d);
  mj_comPos(m, d);
}

PointJacobian ArmJacobian(const Scene& scene, const mjData* d, const Eigen::Vector3d& point,
                          int body) {
  const mjModel* m = scene.query_model();
  thread_local std::vector<mjtNum> jacp;
  jacp.assign(3 * m->nv, 0.0);
  mj_jac(m, d, jacp.data(), nullptr, point.data(), body);
  PointJacobian out;
  for (int i = 0; i < kArmJoints; ++i) {
    const int dof = m->jnt_dofadr[scene.joint_ids()[i]];
    for (int r = 0; r < 3; ++r) out(r, i) = jacp[r * m->nv + dof];
  }
  return out;
}

}  // namespace urplan
