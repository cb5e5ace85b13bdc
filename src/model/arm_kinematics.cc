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
  using RowMatrix = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  auto store_matrix = [](const Eigen::Matrix3d& r, double* out) {
    Eigen::Map<RowMatrix> target(out);
    target = r;
  };
  for (int b = 1; b < m->nbody; ++b) {
    if (!InSubtree(m, b, arm_root)) continue;
    if (m->body_mocapid[b] >= 0) supported_ = false;
    Body body;
    body.id = b;
    body.parent = m->body_parentid[b];
    for (int k = 0; k < 3; ++k) body.pos[k] = m->body_pos[3 * b + k];
    const Eigen::Matrix3d body_rot = QuatToMatrix(m->body_quat + 4 * b);
    store_matrix(body_rot, body.rot);
    body.rot_identity = body_rot == Eigen::Matrix3d::Identity();
    for (int j = m->body_jntadr[b]; j < m->body_jntadr[b] + m->body_jntnum[b]; ++j) {
      const int type = m->jnt_type[j];
      if (type != mjJNT_HINGE && type != mjJNT_SLIDE) supported_ = false;
      Joint joint;
      joint.hinge = type == mjJNT_HINGE;
      joint.id = j;
      joint.qpos = m->jnt_qposadr[j];
      joint.qpos0 = m->qpos0[joint.qpos];
      const Eigen::Vector3d axis = Eigen::Vector3d(m->jnt_axis + 3 * j).normalized();
      for (int k = 0; k < 3; ++k) {
        joint.axis[k] = axis[k];
        joint.pos[k] = m->jnt_pos[3 * j + k];
      }
      joint.pos_zero = joint.pos[0] == 0.0 && joint.pos[1] == 0.0 && joint.pos[2] == 0.0;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(std::abs(axis[a]) - 1.0) < 1e-15 &&
            axis.squaredNorm() - axis[a] * axis[a] == 0.0) {
          joint.coordinate_axis = a;
          joint.axis_sign = axis[a] > 0 ? 1.0 : -1.0;
        }
      }
      body.joints.push_back(joint);
    }
    // By geom_bodyid, not body_geomadr: a task's carried part is a geom re-homed to the TCP's
    // body (Scene::Derive).
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != b) continue;
      Geom geom;
      geom.id = g;
      for (int k = 0; k < 3; ++k) geom.pos[k] = m->geom_pos[3 * g + k];
      const Eigen::Matrix3d rot = QuatToMatrix(m->geom_quat + 4 * g);
      store_matrix(rot, geom.rot);
      geom.identity = rot == Eigen::Matrix3d::Identity();
      body.geoms.push_back(geom);
    }
    bodies_.push_back(std::move(body));
  }
}

namespace {

// out = a * b (row-major 3x3); out may not alias a or b.
inline void Multiply(const double* a, const double* b, double* out) {
  for (int i = 0; i < 9; i += 3) {
    const double a0 = a[i], a1 = a[i + 1], a2 = a[i + 2];
    out[i] = a0 * b[0] + a1 * b[3] + a2 * b[6];
    out[i + 1] = a0 * b[1] + a1 * b[4] + a2 * b[7];
    out[i + 2] = a0 * b[2] + a1 * b[5] + a2 * b[8];
  }
}

// out = p + r * v.
inline void Transform(const double* p, const double* r, const double* v, double* out) {
  const double v0 = v[0], v1 = v[1], v2 = v[2];
  out[0] = p[0] + r[0] * v0 + r[1] * v1 + r[2] * v2;
  out[1] = p[1] + r[3] * v0 + r[4] * v1 + r[5] * v2;
  out[2] = p[2] + r[6] * v0 + r[7] * v1 + r[8] * v2;
}

// sin and cos of x to within 2e-16 of libm's (Taylor series to the 16th power on |r| <= pi/4
// after reducing x by multiples of pi/2 in three exact parts, as fdlibm does): libm's sincos is
// four times slower and was 40 % of a placement. Outside |x| < 1e5 it is libm's.
inline void SinCos(double x, double* s, double* c) {
  if (!(std::abs(x) < 1e5)) {
    *s = std::sin(x);
    *c = std::cos(x);
    return;
  }
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  constexpr double kPio2_1 = 1.57079632673412561417e+00;  // pi/2 in three 33-bit parts
  constexpr double kPio2_2 = 6.07710050630396597660e-11;
  constexpr double kPio2_3 = 2.02226624871116645580e-21;
  const double k = (x * kTwoOverPi + kRound) - kRound;
  const double r = ((x - k * kPio2_1) - k * kPio2_2) - k * kPio2_3;
  const double r2 = r * r;
  const double sin_r =
      r + r * r2 *
              (-1.0 / 6 +
               r2 * (1.0 / 120 +
                     r2 * (-1.0 / 5040 +
                           r2 * (1.0 / 362880 +
                                 r2 * (-1.0 / 39916800 +
                                       r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000)))))));
  const double cos_r =
      1.0 +
      r2 * (-0.5 +
            r2 * (1.0 / 24 +
                  r2 * (-1.0 / 720 +
                        r2 * (1.0 / 40320 +
                              r2 * (-1.0 / 3628800 + r2 * (1.0 / 479001600 +
                                                           r2 * (-1.0 / 87178291200 +
                                                                 r2 * (1.0 / 20922789888000))))))));
  switch (static_cast<long long>(k) & 3) {
    case 0:
      *s = sin_r;
      *c = cos_r;
      break;
    case 1:
      *s = cos_r;
      *c = -sin_r;
      break;
    case 2:
      *s = -sin_r;
      *c = -cos_r;
      break;
    default:
      *s = -cos_r;
      *c = sin_r;
      break;
  }
}

}  // namespace

void ArmKinematics::Update(const mjModel*, mjData* d, bool geom_frames) const {
  for (const Body& body : bodies_) {
    const double* parent_pos = d->xpos + 3 * body.parent;
    const double* parent_rot = d->xmat + 9 * body.parent;
    double* pos = d->xpos + 3 * body.id;
    double* rot = d->xmat + 9 * body.id;
    Transform(parent_pos, parent_rot, body.pos, pos);
    if (body.rot_identity) {
      for (int k = 0; k < 9; ++k) rot[k] = parent_rot[k];
    } else {
      Multiply(parent_rot, body.rot, rot);
    }
    for (const Joint& joint : body.joints) {
      const double value = d->qpos[joint.qpos] - joint.qpos0;
      double* anchor = d->xanchor + 3 * joint.id;
      double* axis = d->xaxis + 3 * joint.id;
      if (joint.pos_zero) {
        for (int k = 0; k < 3; ++k) anchor[k] = pos[k];
      } else {
        Transform(pos, rot, joint.pos, anchor);
      }
      if (joint.coordinate_axis >= 0) {
        // The axis is +-e_a exactly: the product is that column of rot, bit for bit.
        const int a = joint.coordinate_axis;
        for (int k = 0; k < 3; ++k) axis[k] = joint.axis[a] * rot[3 * k + a];
      } else {
        for (int k = 0; k < 3; ++k) {
          axis[k] = rot[3 * k] * joint.axis[0] + rot[3 * k + 1] * joint.axis[1] +
                    rot[3 * k + 2] * joint.axis[2];
        }
      }
      if (joint.hinge) {
        // Rotation about the joint's axis through its anchor.
        if (joint.coordinate_axis >= 0) {
          // About a coordinate axis (+-x, y or z, as most arms' joints): two columns turn.
          double s = 0.0, c = 1.0;
          SinCos(value, &s, &c);
          s *= joint.axis_sign;
          const int i = (joint.coordinate_axis + 1) % 3, k = (joint.coordinate_axis + 2) % 3;
          for (int row = 0; row < 3; ++row) {
            const double ci = rot[3 * row + i], ck = rot[3 * row + k];
            rot[3 * row + i] = c * ci + s * ck;
            rot[3 * row + k] = c * ck - s * ci;
          }
        } else {
          const Eigen::Matrix3d turn =
              Eigen::AngleAxisd(value, Eigen::Vector3d(joint.axis[0], joint.axis[1], joint.axis[2]))
                  .toRotationMatrix();
          double turn_rows[9], before[9];
          Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rows(turn_rows);
          rows = turn;
          for (int k = 0; k < 9; ++k) before[k] = rot[k];
          Multiply(before, turn_rows, rot);
        }
        if (!joint.pos_zero) {
          // pos = anchor - rot * joint.pos
          for (int k = 0; k < 3; ++k) {
            pos[k] = anchor[k] - (rot[3 * k] * joint.pos[0] + rot[3 * k + 1] * joint.pos[1] +
                                  rot[3 * k + 2] * joint.pos[2]);
          }
        }
      } else {
        for (int k = 0; k < 3; ++k) pos[k] += axis[k] * value;
      }
    }
    for (const Geom& geom : body.geoms) {
      Transform(pos, rot, geom.pos, d->geom_xpos + 3 * geom.id);
      double* geom_rot = d->geom_xmat + 9 * geom.id;
      if (geom.identity) {
        for (int k = 0; k < 9; ++k) geom_rot[k] = rot[k];
      } else if (geom_frames) {
        Multiply(rot, geom.rot, geom_rot);
      } else {
        // The z axis only (the third column), as Multiply computes it.
        for (int i = 0; i < 9; i += 3) {
          geom_rot[i + 2] =
              rot[i] * geom.rot[2] + rot[i + 1] * geom.rot[5] + rot[i + 2] * geom.rot[8];
        }
      }
    }
  }
}

void ArmKinematics::CompleteGeomFrames(mjData* d) const {
  for (const Body& body : bodies_) {
    const double* rot = d->xmat + 9 * body.id;
    for (const Geom& geom : body.geoms) {
      if (!geom.identity) Multiply(rot, geom.rot, d->geom_xmat + 9 * geom.id);
    }
  }
}

}  // namespace urplan
