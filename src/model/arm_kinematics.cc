#include "src/model/arm_kinematics.h"

#include <Eigen/Geometry>
#include <cmath>

namespace urplan {
namespace {

Eigen::Matrix3d QuatToMatrix(const mjtNum* q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

bool InSubtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (b == root) return true;
  }
  return false;
}

}  // namespace

ArmKinematics::ArmKinematics(const mjModel* m, int arm_root) {
  for (int b = 1; b < m->nbody; ++b) {
    if (!InSubtree(m, b, arm_root)) continue;
    if (m->body_mocapid[b] >= 0) supported_ = false;
    Body body;
    body.id = b;
    body.parent = m->body_parentid[b];
    body.pos = Eigen::Vector3d(m->body_pos + 3 * b);
    body.rot = QuatToMatrix(m->body_quat + 4 * b);
    for (int j = m->body_jntadr[b]; j < m->body_jntadr[b] + m->body_jntnum[b]; ++j) {
      const int type = m->jnt_type[j];
      if (type != mjJNT_HINGE && type != mjJNT_SLIDE) supported_ = false;
      Joint joint;
      joint.hinge = type == mjJNT_HINGE;
      joint.id = j;
      joint.qpos = m->jnt_qposadr[j];
      joint.qpos0 = m->qpos0[joint.qpos];
      joint.axis = Eigen::Vector3d(m->jnt_axis + 3 * j).normalized();
      joint.pos = Eigen::Vector3d(m->jnt_pos + 3 * j);
      for (int a = 0; a < 3; ++a) {
        if (std::abs(std::abs(joint.axis[a]) - 1.0) < 1e-15 &&
            joint.axis.squaredNorm() - joint.axis[a] * joint.axis[a] == 0.0) {
          joint.coordinate_axis = a;
          joint.axis_sign = joint.axis[a] > 0 ? 1.0 : -1.0;
        }
      }
      body.joints.push_back(joint);
    }
    // By geom_bodyid, not body_geomadr: a task's carried part is a geom re-homed to the TCP's
    // body (Scene::Derive).
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != b) continue;
      Geom geom{g, Eigen::Vector3d(m->geom_pos + 3 * g), QuatToMatrix(m->geom_quat + 4 * g)};
      geom.identity = geom.rot == Eigen::Matrix3d::Identity();
      body.geoms.push_back(geom);
    }
    bodies_.push_back(std::move(body));
  }
}

void ArmKinematics::Update(const mjModel*, mjData* d) const {
  using RowMatrix = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  for (const Body& body : bodies_) {
    const Eigen::Map<const Eigen::Vector3d> parent_pos(d->xpos + 3 * body.parent);
    const Eigen::Map<const RowMatrix> parent_rot(d->xmat + 9 * body.parent);
    Eigen::Vector3d pos = parent_pos + parent_rot * body.pos;
    Eigen::Matrix3d rot = parent_rot * body.rot;
    for (const Joint& joint : body.joints) {
      const double value = d->qpos[joint.qpos] - joint.qpos0;
      const Eigen::Vector3d anchor = pos + rot * joint.pos;
      Eigen::Map<Eigen::Vector3d>(d->xanchor + 3 * joint.id) = anchor;
      Eigen::Map<Eigen::Vector3d>(d->xaxis + 3 * joint.id) = rot * joint.axis;
      if (joint.hinge) {
        // Rotation about the joint's axis through its anchor.
        if (joint.coordinate_axis >= 0) {
          // About a coordinate axis (+-x, y or z, as most arms' joints): two columns turn.
          const double c = std::cos(value), s = std::sin(value) * joint.axis_sign;
          const int i = (joint.coordinate_axis + 1) % 3, k = (joint.coordinate_axis + 2) % 3;
          const Eigen::Vector3d ci = rot.col(i), ck = rot.col(k);
          rot.col(i) = c * ci + s * ck;
          rot.col(k) = c * ck - s * ci;
        } else {
          rot = rot * Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
        }
        pos = anchor - rot * joint.pos;
      } else {
        pos += rot * joint.axis * value;
      }
    }
    Eigen::Map<Eigen::Vector3d>(d->xpos + 3 * body.id) = pos;
    Eigen::Map<RowMatrix>(d->xmat + 9 * body.id) = rot;
    for (const Geom& geom : body.geoms) {
      Eigen::Map<Eigen::Vector3d>(d->geom_xpos + 3 * geom.id) = pos + rot * geom.pos;
      if (geom.identity) {
        Eigen::Map<RowMatrix>(d->geom_xmat + 9 * geom.id) = rot;
      } else {
        Eigen::Map<RowMatrix>(d->geom_xmat + 9 * geom.id).noalias() = rot * geom.rot;
      }
    }
  }
}

}  // namespace urplan
