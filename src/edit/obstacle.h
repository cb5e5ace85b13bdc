// Obstacles as urplan edits them: the capsule, box, cylinder and sphere geoms directly in an MJCF
// file's <worldbody>; the capsules are the report's N x 7 matrix [x1 y1 z1 x2 y2 z2 r].
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>

namespace urplan {

enum class ObstacleType { kCapsule, kBox, kCylinder, kSphere };

// "capsule", "box", "cylinder", "sphere": the MJCF geom type.
const char* TypeName(ObstacleType type);

// One obstacle geom. Capsules and cylinders are a segment and a radius (a cylinder's flat ends
// lie at `from` and `to`), spheres a centre and a radius, boxes a centre, half extents and an
// orientation. The first four fields come first so that a capsule reads {name, from, to, r}.
struct Obstacle {
  std::string name;
  Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
  double radius = 0.0;
  ObstacleType type = ObstacleType::kCapsule;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();       // box, sphere: the centre
  Eigen::Vector3d size = Eigen::Vector3d::Zero();      // box: half extents
  Eigen::Vector4d quat = Eigen::Vector4d(1, 0, 0, 0);  // box: w x y z, as MJCF's quat
};
// The N x 7 row, from before obstacles had a type (an Obstacle is a capsule unless told).
using Capsule = Obstacle;

// The rotation of MJCF's euler="a b c" under the default eulerseq "xyz": about x, then about the
// rotated y, then the rotated z (R = Rx(a) Ry(b) Rz(c)); angles in radians. Returns w x y z.
Eigen::Vector4d QuatFromEuler(const Eigen::Vector3d& euler);
// The inverse (b in [-pi/2, pi/2]), for showing an orientation in the same terms.
Eigen::Vector3d EulerFromQuat(const Eigen::Vector4d& quat);

// The most obstacles a scene may hold (import, add-*).
constexpr std::size_t kMaxObstacles = 20000;

// Capsules and cylinders: a segment (from, to); spheres and boxes: a centre (pos).
bool HasSegment(ObstacleType t);

// Refuses what MuJoCo would compile into something else or not at all: a size that is not a
// positive finite number, a segment of zero length, an orientation that is no rotation. Throws
// InputError starting with `what`.
void CheckObstacle(const Obstacle& o, const std::string& what);

// The attributes that place and size the geom in MJCF, as urplan writes them: fromto and size
// (capsules, cylinders), pos and size (spheres), pos, size and quat (boxes; a quat, not euler, so
// that it means the same whatever the file's compiler angle and eulerseq).
std::string ObstacleGeometry(const Obstacle& o);

}  // namespace urplan
