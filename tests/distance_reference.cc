#include "tests/distance_reference.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace urplan::testing {

using Eigen::Vector3d;

Vector3d NearestOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                           const Vector3d& c) {
  // Voronoi regions of the vertices, edges and face, by barycentric signs.
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

ReferenceShape::ReferenceShape(const PlacedShape& placed) : placed_(placed) {
  if (placed.shape->core != CoreKind::kHull) return;
  // Every triangle of vertices with all the others on one side is on the hull's boundary.
  const auto& v = placed.shape->vertices;
  const int n = static_cast<int>(v.size());
  double scale = 0;
  for (const Vector3d& p : v) scale = std::max(scale, p.norm());
  const double eps = 1e-9 * scale;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        Vector3d normal = (v[j] - v[i]).cross(v[k] - v[i]);
        if (normal.norm() < 1e-12 * scale * scale) continue;
        normal.normalize();
        bool below = true, above = true;
        for (int l = 0; l < n; ++l) {
          const double side = normal.dot(v[l] - v[i]);
          if (side > eps) below = false;
          if (side < -eps) above = false;
        }
        if (!below && !above) continue;
        faces_.push_back({v[i], v[j], v[k], below ? normal : Vector3d(-normal)});
      }
    }
  }
}

Vector3d ReferenceShape::ProjectCore(const Vector3d& l) const {
  const GeomShape& s = *placed_.shape;
  switch (s.core) {
    case CoreKind::kPoint:
      return Vector3d::Zero();
    case CoreKind::kSegment:
      return Vector3d(0, 0, std::clamp(l.z(), -s.half.z(), s.half.z()));
    case CoreKind::kBox:
      return l.cwiseMax(-s.half).cwiseMin(s.half);
    case CoreKind::kCylinder: {
      // A disc times an interval: project each factor.
      Vector3d out = l;
      const double radial = std::hypot(l.x(), l.y());
      if (radial > s.half.x()) {
        out.x() *= s.half.x() / radial;
        out.y() *= s.half.x() / radial;
      }
      out.z() = std::clamp(l.z(), -s.half.z(), s.half.z());
      return out;
    }
    case CoreKind::kEllipsoid: {
      const Vector3d a2 = s.half.cwiseProduct(s.half);
      if (l.cwiseQuotient(s.half).squaredNorm() <= 1.0) return l;
      // x_i = a_i^2 l_i / (t + a_i^2) with sum (x_i / a_i)^2 = 1: f(t) is convex and
      // decreasing for t >= 0, so Newton from 0 climbs to the root monotonically.
      double t = 0;
      for (int it = 0; it < 200; ++it) {
        double f = -1.0, df = 0.0;
        for (int k = 0; k < 3; ++k) {
          const double q = s.half[k] * l[k] / (t + a2[k]);
          f += q * q;
          df += -2.0 * q * q / (t + a2[k]);
        }
        const double step = f / df;
        t -= step;
        if (std::abs(step) <= 1e-15 * (1.0 + t)) break;
      }
      Vector3d out;
      for (int k = 0; k < 3; ++k) out[k] = a2[k] * l[k] / (t + a2[k]);
      return out;
    }
    case CoreKind::kHull: {
      bool inside = true;
      for (const Face& f : faces_) {
        if (f.normal.dot(l - f.a) > 0) inside = false;
      }
      if (inside) return l;
      Vector3d best = l;
      double best_d = std::numeric_limits<double>::infinity();
      for (const Face& f : faces_) {
        const Vector3d p = NearestOnTriangle(l, f.a, f.b, f.c);
        const double d = (p - l).squaredNorm();
        if (d < best_d) {
          best_d = d;
          best = p;
        }
      }
      return best;
    }
    case CoreKind::kPlane:
      return l.z() > 0 ? Vector3d(l.x(), l.y(), 0.0) : l;
    case CoreKind::kHField:  // not convex: the tests use its cells as hulls
    case CoreKind::kNone:
      break;
  }
  return l;
}

Vector3d ReferenceShape::Project(const Vector3d& x) const {
  const Vector3d local = placed_.rot.transpose() * (x - placed_.pos);
  Vector3d p = ProjectCore(local);
  const double r = placed_.shape->radius;
  if (r > 0) {
    // The core swept by a sphere: the nearest core point, then r towards x.
    const Vector3d d = local - p;
    const double len = d.norm();
    p = len <= r ? local : Vector3d(p + d * (r / len));
  }
  return placed_.pos + placed_.rot * p;
}

double ReferenceDistance(const ReferenceShape& a, const ReferenceShape& b) {
  Vector3d x = a.Project(b.centre());
  Vector3d y = b.Project(x);
  double best = (x - y).norm();
  for (int it = 0; it < 20000 && best > 0; ++it) {
    x = a.Project(y);
    y = b.Project(x);
    const double d = (x - y).norm();
    const bool progress = d < best - 1e-13;
    best = std::min(best, d);
    if (!progress) break;
  }
  return best;
}

}  // namespace urplan::testing
