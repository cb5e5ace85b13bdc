// An independent reference for the distance between two convex geoms, for tests of
// src/geom_distance: alternating exact projections (Cheney-Goldstein). Each shape's projection
// is computed from its definition (clamps for boxes and cylinders, a root for ellipsoids, the
// nearest hull triangle for meshes, whose hull the reference builds itself by brute force); no
// support function and no GJK. The result is the length of a pair of points of the two shapes,
// so it is never below the true distance, and it converges to it.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "src/core/geom_distance.h"

namespace urplan::testing {

class ReferenceShape {
 public:
  // `placed.shape` must outlive this object.
  explicit ReferenceShape(const PlacedShape& placed);
  // The point of the solid shape (core swept by the radius) nearest x (x itself when inside).
  Eigen::Vector3d Project(const Eigen::Vector3d& x) const;
  const Eigen::Vector3d& centre() const { return placed_.pos; }

 private:
  Eigen::Vector3d ProjectCore(const Eigen::Vector3d& local) const;
  PlacedShape placed_;
  struct Face {
    Eigen::Vector3d a, b, c, normal;
  };
  std::vector<Face> faces_;  // hulls only
};

// The distance of the two shapes (0 when they overlap), from above, within ~1e-9 m.
double ReferenceDistance(const ReferenceShape& a, const ReferenceShape& b);

// The point of triangle abc nearest p.
Eigen::Vector3d NearestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace urplan::testing
