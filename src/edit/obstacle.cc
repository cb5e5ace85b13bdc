#include "src/edit/obstacle.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "src/core/types.h"
#include "src/edit/mjcf_file.h"

namespace urplan {
namespace {

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

const char* TypeName(ObstacleType type) {
  switch (type) {
    case ObstacleType::kCapsule:
      return "capsule";
    case ObstacleType::kBox:
      return "box";
    case ObstacleType::kCylinder:
      return "cylinder";
    case ObstacleType::kSphere:
      return "sphere";
  }
  return "capsule";
}

Eigen::Vector4d QuatFromEuler(const Eigen::Vector3d& euler) {
  // Lower-case axes rotate with the frame: each rotation multiplies on the right, as MuJoCo's
  // compiler does for eulerseq="xyz".
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int i = 0; i < 3; ++i) {
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(euler[i], Eigen::Vector3d::Unit(i)));
  }
  return {q.w(), q.x(), q.y(), q.z()};
}

Eigen::Vector3d EulerFromQuat(const Eigen::Vector4d& quat) {
  const Eigen::Matrix3d r =
      Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
  // R = Rx(a) Ry(b) Rz(c): R(0,2) = sin b, R(1,2) = -sin a cos b, R(2,2) = cos a cos b,
  // R(0,1) = -cos b sin c, R(0,0) = cos b cos c.
  return {std::atan2(-r(1, 2), r(2, 2)), std::asin(std::clamp(r(0, 2), -1.0, 1.0)),
          std::atan2(-r(0, 1), r(0, 0))};
}

bool HasSegment(ObstacleType t) {
  return t == ObstacleType::kCapsule || t == ObstacleType::kCylinder;
}

void CheckObstacle(const Obstacle& o, const std::string& what) {
  const std::string type = TypeName(o.type);
  if (HasSegment(o.type)) {
    if (!Finite(o.from) || !Finite(o.to)) {
      throw InputError(what + ": the end points must be finite numbers");
    }
    if ((o.from - o.to).norm() < 1e-9) {
      throw InputError(what + ": from and to are the same point (use a sphere, not a " + type +
                       ")");
    }
  } else if (!Finite(o.pos)) {
    throw InputError(what + ": the position must be finite numbers");
  }
  if (o.type == ObstacleType::kBox) {
    for (int i = 0; i < 3; ++i) {
      if (!(o.size[i] > 0) || !std::isfinite(o.size[i])) {
        throw InputError(what + ": the half extents must be > 0 m (got " +
                         Numbers({o.size[0], o.size[1], o.size[2]}) + ")");
      }
    }
    if (!o.quat.allFinite() || !(o.quat.norm() > 1e-9)) {
      throw InputError(what + ": the orientation must be a nonzero quaternion of finite numbers");
    }
  } else if (!(o.radius > 0) || !std::isfinite(o.radius)) {
    throw InputError(what + ": the radius must be > 0 m (got " + Number(o.radius) + ")");
  }
}

std::string ObstacleGeometry(const Obstacle& o) {
  if (HasSegment(o.type)) {
    return "fromto=\"" + Numbers({o.from[0], o.from[1], o.from[2], o.to[0], o.to[1], o.to[2]}) +
           "\" size=\"" + Number(o.radius) + "\"";
  }
  if (o.type == ObstacleType::kSphere) {
    return "pos=\"" + Numbers({o.pos[0], o.pos[1], o.pos[2]}) + "\" size=\"" + Number(o.radius) +
           "\"";
  }
  // A quaternion as written, normalised only when it is not a unit one already.
  const Eigen::Vector4d q = std::abs(o.quat.norm() - 1) < 1e-12 ? o.quat : o.quat.normalized();
  return "pos=\"" + Numbers({o.pos[0], o.pos[1], o.pos[2]}) + "\" size=\"" +
         Numbers({o.size[0], o.size[1], o.size[2]}) + "\" quat=\"" +
         Numbers({q[0], q[1], q[2], q[3]}) + "\"";
}

}  // namespace urplan
