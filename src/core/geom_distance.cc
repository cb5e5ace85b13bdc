#include "src/core/geom_distance.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace urplan {
namespace {

using Eigen::Vector3d;

constexpr double kRoundingSlack = kBoundRoundingSlack;
constexpr int kMaxGjkIterations = 128;
// Below this distance of the best pair of points found, GJK refines to kNearTolerance.
constexpr double kNearContact = 1e-3;
constexpr double kNearTolerance = 1e-9;

double Clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }

// The core's end points (point: twice the centre; segment: its two ends).
void SegmentEnds(const PlacedShape& s, Vector3d* p, Vector3d* q) {
  const Vector3d axis = s.rot.col(2) * s.shape->half.z();
  *p = s.pos - axis;
  *q = s.pos + axis;
}

// Closest points of segments [p1, q1] and [p2, q2] (points are segments of length 0).
void ClosestSegmentPoints(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2,
                          const Vector3d& q2, Vector3d* c1, Vector3d* c2) {
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-24;
  double s = 0.0, t = 0.0;
  if (a <= kTiny && e <= kTiny) {
    // two points
  } else if (a <= kTiny) {
    t = Clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = Clamp01(-c / a);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      // Parallel (or nearly): any s gives the nearest t; the clamps below then correct s.
      s = denom > 1e-12 * a * e ? Clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = Clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = Clamp01((b - c) / a);
      }
    }
  }
  *c1 = p1 + s * d1;
  *c2 = p2 + t * d2;
}

// The slab bound along the direction between the nearest points found (0 when they meet).
double SegmentSlab(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2, const Vector3d& q2,
                   const Vector3d& c1, const Vector3d& c2) {
  const Vector3d d = c2 - c1;
  const double len = d.norm();
  if (len <= 1e-12) return 0.0;  // the cores touch: 0 is a bound
  const Vector3d n = d / len;
  return std::max(0.0, std::min(n.dot(p2), n.dot(q2)) - std::max(n.dot(p1), n.dot(q1)));
}

struct CoreResult {
  double lower = 0.0;  // lower bound on the distance of the cores (>= 0 unless cap-limited)
  Vector3d c1 = Vector3d::Zero(), c2 = Vector3d::Zero();  // nearest core points found
};

CoreResult SegmentCores(const PlacedShape& a, const PlacedShape& b) {
  Vector3d p1, q1, p2, q2;
  SegmentEnds(a, &p1, &q1);
  SegmentEnds(b, &p2, &q2);
  CoreResult out;
  ClosestSegmentPoints(p1, q1, p2, q2, &out.c1, &out.c2);
  out.lower = SegmentSlab(p1, q1, p2, q2, out.c1, out.c2);
  return out;
}

// GJK on the Minkowski difference A - B, with the slab bound of each search direction.
struct SimplexVertex {
  Vector3d w, a, b;  // w = a - b
};

// The point of the simplex nearest the origin among the faces that contain the newest vertex
// (the last one); keeps that face's vertices in `simplex` and their weights in `mu`.
Vector3d NearestOnSimplex(std::array<SimplexVertex, 4>& simplex, int& count,
                          std::array<double, 4>& mu) {
  const int newest = count - 1;
  double best = std::numeric_limits<double>::infinity();
  std::array<int, 4> best_ids{};
  std::array<double, 4> best_mu{};
  int best_count = 0;
  Vector3d best_point = Vector3d::Zero();
  for (int mask = 0; mask < (1 << newest); ++mask) {
    std::array<int, 4> ids{};
    int m = 0;
    for (int i = 0; i < newest; ++i) {
      if (mask & (1 << i)) ids[m++] = i;
    }
    ids[m++] = newest;
    const Vector3d& p0 = simplex[ids[0]].w;
    std::array<double, 4> weights{};
    if (m == 1) {
      weights[0] = 1.0;
    } else {
      // Minimise |p0 + sum_i l_i (p_i - p0)|: G l = -E^T p0.
      Eigen::Matrix3d g = Eigen::Matrix3d::Identity();
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      std::array<Vector3d, 3> e;
      for (int i = 1; i < m; ++i) e[i - 1] = simplex[ids[i]].w - p0;
      double scale = 0.0;
      for (int i = 0; i < m - 1; ++i) {
        for (int j = 0; j < m - 1; ++j) g(i, j) = e[i].dot(e[j]);
        rhs[i] = -e[i].dot(p0);
        scale = std::max(scale, g(i, i));
      }
      const int k = m - 1;
      const double det = g.topLeftCorner(k, k).determinant();
      if (!(std::abs(det) > 1e-14 * std::pow(scale, k))) continue;  // degenerate face
      Eigen::Vector3d l = Eigen::Vector3d::Zero();
      if (k == 1) {
        l[0] = rhs[0] / g(0, 0);
      } else if (k == 2) {
        l.head<2>() = g.topLeftCorner<2, 2>().inverse() * rhs.head<2>();
      } else {
        l = g.inverse() * rhs;
      }
      double sum = 0.0;
      bool inside = true;
      for (int i = 0; i < k; ++i) {
        weights[i + 1] = l[i];
        sum += l[i];
        if (!(l[i] > 0.0)) inside = false;
      }
      weights[0] = 1.0 - sum;
      if (!(weights[0] > 0.0)) inside = false;
      if (!inside) continue;
    }
    Vector3d point = Vector3d::Zero();
    for (int i = 0; i < m; ++i) point += weights[i] * simplex[ids[i]].w;
    const double norm = point.squaredNorm();
    if (norm < best) {
      best = norm;
      best_ids = ids;
      best_mu = weights;
      best_count = m;
      best_point = point;
    }
  }
  std::array<SimplexVertex, 4> kept;
  for (int i = 0; i < best_count; ++i) {
    kept[i] = simplex[best_ids[i]];
    mu[i] = best_mu[i];
  }
  simplex = kept;
  count = best_count;
  return best_point;
}

CoreResult GjkCores(const PlacedShape& a, const PlacedShape& b, double cap) {
  auto vertex = [&](const Vector3d& v) {
    SimplexVertex out;
    out.a = CoreSupport(a, -v);
    out.b = CoreSupport(b, v);
    out.w = out.a - out.b;
    return out;
  };
  Vector3d v = a.pos - b.pos;
  if (v.squaredNorm() < 1e-24) v = Vector3d::UnitX();
  std::array<SimplexVertex, 4> simplex;
  std::array<double, 4> mu{1.0, 0.0, 0.0, 0.0};
  simplex[0] = vertex(v);
  int count = 1;
  v = simplex[0].w;
  CoreResult out;
  double lower = 0.0;
  for (int it = 0; it < kMaxGjkIterations; ++it) {
    const double norm = v.norm();
    if (norm <= 1e-12) break;  // the origin is (on) the difference: the cores touch
    const SimplexVertex next = vertex(v);
    lower = std::max(lower, v.dot(next.w) / norm);
    if (lower >= cap) break;
    // Near contact the tolerance would swallow the clearance (a certifier creeping along a
    // 0.02 mm gap would read 0): there GJK refines until the bound is within 1e-9 m.
    const double tolerance =
        norm < kNearContact ? kNearTolerance : kDistanceTolerance + kDistanceRelTolerance * norm;
    if (norm - lower <= tolerance) break;
    bool seen = false;
    for (int i = 0; i < count; ++i) {
      if ((simplex[i].w - next.w).squaredNorm() < 1e-24) seen = true;
    }
    if (seen) break;
    simplex[count++] = next;
    const Vector3d nearer = NearestOnSimplex(simplex, count, mu);
    if (count == 4) {  // the origin is inside the tetrahedron
      v = Vector3d::Zero();
      break;
    }
    if (!(nearer.squaredNorm() < v.squaredNorm())) break;  // no progress (rounding)
    v = nearer;
  }
  out.lower = lower;
  for (int i = 0; i < count; ++i) {
    out.c1 += mu[i] * simplex[i].a;
    out.c2 += mu[i] * simplex[i].b;
  }
  return out;
}

}  // namespace

double SegmentPairBound(const GeomShape& a, const double* pos_a, const double* mat_a,
                        const GeomShape& b, const double* pos_b, const double* mat_b) {
  // The geom's z axis is the third column of the row-major matrix.
  const Vector3d ca(pos_a[0], pos_a[1], pos_a[2]), cb(pos_b[0], pos_b[1], pos_b[2]);
  const Vector3d ha = a.half.z() * Vector3d(mat_a[2], mat_a[5], mat_a[8]);
  const Vector3d hb = b.half.z() * Vector3d(mat_b[2], mat_b[5], mat_b[8]);
  const Vector3d p1 = ca - ha, q1 = ca + ha, p2 = cb - hb, q2 = cb + hb;
  Vector3d c1, c2;
  ClosestSegmentPoints(p1, q1, p2, q2, &c1, &c2);
  return SegmentSlab(p1, q1, p2, q2, c1, c2) - a.radius - b.radius - kRoundingSlack;
}

std::string GeomTypeName(int type) {
  switch (type) {
    case mjGEOM_PLANE:
      return "plane";
    case mjGEOM_HFIELD:
      return "hfield";
    case mjGEOM_SPHERE:
      return "sphere";
    case mjGEOM_CAPSULE:
      return "capsule";
    case mjGEOM_ELLIPSOID:
      return "ellipsoid";
    case mjGEOM_CYLINDER:
      return "cylinder";
    case mjGEOM_BOX:
      return "box";
    case mjGEOM_MESH:
      return "mesh";
    default:
      return "type " + std::to_string(type);
  }
}

// The hull's edges from MuJoCo's convex graph (numvert, numface, vert_edgeadr[numvert],
// vert_globalid[numvert], then each vertex's neighbours as local ids, each list ended by -1):
// none unless every list lies in the mesh's graph and names only hull vertices.
static void HullNeighbours(const mjModel* m, int mesh, GeomShape* s) {
  const int adr = m->mesh_graphadr[mesh];
  int end = m->nmeshgraph;
  for (int k = 0; k < m->nmesh; ++k) {
    if (m->mesh_graphadr[k] > adr && m->mesh_graphadr[k] < end) end = m->mesh_graphadr[k];
  }
  const int* graph = m->mesh_graph + adr;
  const int n = graph[0], length = end - adr;
  if (n < 4 || 2 + 2 * n > length) return;
  const int* edge_adr = graph + 2;
  const int* edges = graph + 2 + 2 * n;
  const int edges_length = length - (2 + 2 * n);
  std::vector<int> begin, list;
  begin.reserve(n + 1);
  for (int v = 0; v < n; ++v) {
    begin.push_back(static_cast<int>(list.size()));
    int i = edge_adr[v];
    if (i < 0) return;
    for (;; ++i) {
      if (i >= edges_length) return;  // a list that runs past the graph
      const int w = edges[i];
      if (w == -1) break;
      if (w < 0 || w >= n || w == v) return;
      list.push_back(w);
    }
    if (static_cast<int>(list.size()) == begin.back()) return;  // a vertex without an edge
  }
  begin.push_back(static_cast<int>(list.size()));
  s->neighbour_begin = std::move(begin);
  s->neighbours = std::move(list);
  s->extremes.clear();
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      int best = 0;
      for (int v = 1; v < n; ++v) {
        if (sign * s->vertices[v][axis] > sign * s->vertices[best][axis]) best = v;
      }
      s->extremes.push_back(best);
    }
  }
}

GeomShape ShapeOf(const mjModel* m, int g) {
  GeomShape s;
  const mjtNum* size = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_PLANE:
      s.core = CoreKind::kPlane;
      break;
    case mjGEOM_SPHERE:
      s.core = CoreKind::kPoint;
      s.radius = size[0];
      break;
    case mjGEOM_CAPSULE:
      s.core = CoreKind::kSegment;
      s.radius = size[0];
      s.half = Vector3d(0, 0, size[1]);
      break;
    case mjGEOM_ELLIPSOID:
      s.core = CoreKind::kEllipsoid;
      s.half = Vector3d(size[0], size[1], size[2]);
      break;
    case mjGEOM_CYLINDER:
      s.core = CoreKind::kCylinder;
      s.half = Vector3d(size[0], size[0], size[1]);
      break;
    case mjGEOM_BOX:
      s.core = CoreKind::kBox;
      s.half = Vector3d(size[0], size[1], size[2]);
      break;
    case mjGEOM_MESH: {
      const int mesh = m->geom_dataid[g];
      if (mesh < 0) break;
      s.core = CoreKind::kHull;
      const float* vert = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
      const int n = m->mesh_vertnum[mesh];
      // The hull's vertices, as MuJoCo's convex graph lists them (graph[0] of them, their ids at
      // graph + 2 + graph[0]): the same support in every direction as all of the mesh's vertices,
      // at a fraction of the cost (the stock UR5 forearm's STL: 3150 vertices, its hull ~100).
      // All of them when there is no graph or it names a vertex the mesh lacks.
      const int adr = m->mesh_graphadr[mesh];
      bool hull = adr >= 0 && m->mesh_graph[adr] > 0 && m->mesh_graph[adr] <= n;
      if (hull) {
        const int* ids = m->mesh_graph + adr + 2 + m->mesh_graph[adr];
        for (int i = 0; i < m->mesh_graph[adr]; ++i) hull = hull && ids[i] >= 0 && ids[i] < n;
        if (hull) {
          s.vertices.reserve(m->mesh_graph[adr]);
          for (int i = 0; i < m->mesh_graph[adr]; ++i) {
            const float* v = vert + 3 * ids[i];
            s.vertices.emplace_back(v[0], v[1], v[2]);
          }
          HullNeighbours(m, mesh, &s);
        }
      }
      if (!hull) {
        s.vertices.reserve(n);
        for (int i = 0; i < n; ++i) {
          s.vertices.emplace_back(vert[3 * i], vert[3 * i + 1], vert[3 * i + 2]);
        }
      }
      if (s.vertices.empty()) s.core = CoreKind::kNone;
      break;
    }
    case mjGEOM_HFIELD: {
      const int h = m->geom_dataid[g];
      if (h < 0) break;
      s.core = CoreKind::kHField;
      const mjtNum* hs = m->hfield_size + 4 * h;
      s.half = Vector3d(hs[0], hs[1], hs[3]);
      s.nrow = m->hfield_nrow[h];
      s.ncol = m->hfield_ncol[h];
      const float* data = m->hfield_data + m->hfield_adr[h];
      s.elevation.resize(static_cast<std::size_t>(s.nrow) * s.ncol);
      for (std::size_t i = 0; i < s.elevation.size(); ++i) s.elevation[i] = data[i] * hs[2];
      if (s.nrow < 2 || s.ncol < 2) s.core = CoreKind::kNone;
      break;
    }
    default:
      break;  // anything newer: not bounded
  }
  return s;
}

int HullSupportVertex(const GeomShape& shape, const Vector3d& l) {
  int at = shape.extremes[0];
  double best = shape.vertices[at].dot(l);
  for (std::size_t k = 1; k < shape.extremes.size(); ++k) {
    const double x = shape.vertices[shape.extremes[k]].dot(l);
    if (x > best) {
      best = x;
      at = shape.extremes[k];
    }
  }
  // Up the hull's edges while a neighbour is farther: each step is strictly better, so it ends.
  for (bool moved = true; moved;) {
    moved = false;
    const int from = at;
    for (int i = shape.neighbour_begin[from]; i < shape.neighbour_begin[from + 1]; ++i) {
      const int w = shape.neighbours[i];
      const double x = shape.vertices[w].dot(l);
      if (x > best) {
        best = x;
        at = w;
        moved = true;
      }
    }
  }
  return at;
}

Vector3d CoreSupport(const PlacedShape& s, const Vector3d& d) {
  const GeomShape& shape = *s.shape;
  const Vector3d l = s.rot.transpose() * d;
  Vector3d local = Vector3d::Zero();
  switch (shape.core) {
    case CoreKind::kPoint:
      break;
    case CoreKind::kSegment:
      local.z() = l.z() >= 0 ? shape.half.z() : -shape.half.z();
      break;
    case CoreKind::kBox:
      for (int k = 0; k < 3; ++k) local[k] = l[k] >= 0 ? shape.half[k] : -shape.half[k];
      break;
    case CoreKind::kCylinder: {
      const double radial = std::hypot(l.x(), l.y());
      if (radial > 0) {
        local.x() = shape.half.x() * l.x() / radial;
        local.y() = shape.half.x() * l.y() / radial;
      }
      local.z() = l.z() >= 0 ? shape.half.z() : -shape.half.z();
      break;
    }
    case CoreKind::kEllipsoid: {
      const Vector3d scaled = shape.half.cwiseProduct(l);
      const double norm = scaled.norm();
      if (norm > 0) local = shape.half.cwiseProduct(scaled) / norm;
      break;
    }
    case CoreKind::kHull: {
      if (!shape.neighbours.empty()) {
        local = shape.vertices[HullSupportVertex(shape, l)];
        break;
      }
      double best = -std::numeric_limits<double>::infinity();
      for (const Vector3d& v : shape.vertices) {
        const double x = v.dot(l);
        if (x > best) {
          best = x;
          local = v;
        }
      }
      break;
    }
    case CoreKind::kPlane:
    case CoreKind::kHField:
    case CoreKind::kNone:
      break;
  }
  return s.pos + s.rot * local;
}

namespace {

// The height field `field` against the convex `other`: the least bound over the cells that the
// other's bounding box (in the field's frame, grown by the cap and its radius) overlaps.
DistanceResult HFieldDistance(const PlacedShape& field, const PlacedShape& other, double cap,
                              bool field_first) {
  const GeomShape& f = *field.shape;
  const double grow = cap + other.shape->radius;
  Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    const Vector3d axis = field.rot.col(k);
    hi[k] = axis.dot(CoreSupport(other, axis) - field.pos) + grow;
    lo[k] = axis.dot(CoreSupport(other, -axis) - field.pos) - grow;
  }
  DistanceResult out;
  out.lower = cap;  // nothing within reach: the distance is at least the cap
  const double dx = 2 * f.half.x() / (f.ncol - 1), dy = 2 * f.half.y() / (f.nrow - 1);
  auto cell_range = [](double from, double to, double half, double step, int n, int* first,
                       int* last) {
    *first = std::max(0, static_cast<int>(std::floor((from + half) / step)));
    *last = std::min(n - 2, static_cast<int>(std::floor((to + half) / step)));
  };
  int c0, c1, r0, r1;
  cell_range(lo.x(), hi.x(), f.half.x(), dx, f.ncol, &c0, &c1);
  cell_range(lo.y(), hi.y(), f.half.y(), dy, f.nrow, &r0, &r1);
  GeomShape cell;
  cell.core = CoreKind::kHull;
  cell.vertices.resize(8);
  PlacedShape placed = field;
  placed.shape = &cell;
  const double lowest = lo.z() + grow;  // the other's lowest point along the field's normal
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      double top = -f.half.z();
      for (int k = 0; k < 4; ++k) {
        const int rr = r + k / 2, cc = c + k % 2;
        const double z = f.elevation[static_cast<std::size_t>(rr) * f.ncol + cc];
        top = std::max(top, z);
        const double x = -f.half.x() + cc * dx, y = -f.half.y() + rr * dy;
        cell.vertices[k] = Vector3d(x, y, z);
        cell.vertices[4 + k] = Vector3d(x, y, -f.half.z());
      }
      // The cell lies below its highest corner: no nearer than that height difference.
      if (lowest - other.shape->radius - top >= out.lower) continue;
      const DistanceResult d = field_first ? ShapeDistance(placed, other, out.lower)
                                           : ShapeDistance(other, placed, out.lower);
      if (d.lower < out.lower) out = d;
    }
  }
  return out;
}

}  // namespace

DistanceResult ShapeDistance(const PlacedShape& a, const PlacedShape& b, double cap) {
  if (a.shape->core == CoreKind::kHField) return HFieldDistance(a, b, cap, true);
  if (b.shape->core == CoreKind::kHField) return HFieldDistance(b, a, cap, false);
  DistanceResult out;
  const CoreKind ka = a.shape->core, kb = b.shape->core;
  const double radii = a.shape->radius + b.shape->radius;
  if (ka == CoreKind::kPlane || kb == CoreKind::kPlane) {
    // A half-space: the other shape's lowest point along the plane's normal is exact.
    const bool plane_first = ka == CoreKind::kPlane;
    const PlacedShape& plane = plane_first ? a : b;
    const PlacedShape& other = plane_first ? b : a;
    const Vector3d n = plane.rot.col(2);
    const Vector3d low = CoreSupport(other, -n);
    const double core = n.dot(low - plane.pos);
    out.lower = core - other.shape->radius - kRoundingSlack;
    const Vector3d on_other = low - other.shape->radius * n;
    const Vector3d on_plane = on_other - n.dot(on_other - plane.pos) * n;
    out.p1 = plane_first ? on_plane : on_other;
    out.p2 = plane_first ? on_other : on_plane;
    out.normal = plane_first ? n : Vector3d(-n);
    return out;
  }
  const CoreResult core =
      IsSegmentLike(ka) && IsSegmentLike(kb) ? SegmentCores(a, b) : GjkCores(a, b, cap + radii);
  out.lower = core.lower - radii - kRoundingSlack;
  const Vector3d d = core.c2 - core.c1;
  const double len = d.norm();
  if (len > 1e-12) out.normal = d / len;
  out.p1 = core.c1 + a.shape->radius * out.normal;
  out.p2 = core.c2 - b.shape->radius * out.normal;
  return out;
}

}  // namespace urplan

namespace urplan {

CoverCapsule CoverOf(const GeomShape& s) {
  CoverCapsule cover;
  std::vector<Eigen::Vector3d> points;
  switch (s.core) {
    case CoreKind::kHull:
      points = s.vertices;
      break;
    case CoreKind::kBox:
    case CoreKind::kCylinder:
    case CoreKind::kEllipsoid:
      // The corners of the box around the shape (a cylinder's (r, r, h), an ellipsoid's radii).
      for (int k = 0; k < 8; ++k) {
        points.emplace_back((k & 1 ? 1 : -1) * s.half.x(), (k & 2 ? 1 : -1) * s.half.y(),
                            (k & 4 ? 1 : -1) * s.half.z());
      }
      break;
    default:
      return cover;
  }
  if (points.empty()) return cover;
  for (const Eigen::Vector3d& v : points) {
    if (!v.allFinite()) return cover;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : points) mean += v;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& v : points) scatter += (v - mean) * (v - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(scatter);
  std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                       Eigen::Vector3d::UnitZ()};
  if (pca.info() == Eigen::Success) {
    for (int k = 0; k < 3; ++k) axes.push_back(pca.eigenvectors().col(k).normalized());
  }
  double best_volume = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& u : axes) {
    if (!u.allFinite() || !(u.norm() > 0.5)) continue;
    // The radius that holds every point about the axis, then the shortest segment at that radius.
    double r2 = 0.0;
    for (const Eigen::Vector3d& v : points) {
      const Eigen::Vector3d w = v - mean;
      r2 = std::max(r2, (w - u.dot(w) * u).squaredNorm());
    }
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& v : points) {
      const Eigen::Vector3d w = v - mean;
      const double t = u.dot(w);
      const double reach = std::sqrt(std::max(0.0, r2 - (w - t * u).squaredNorm()));
      lo = std::min(lo, t + reach);
      hi = std::max(hi, t - reach);
    }
    if (lo > hi) lo = hi = 0.5 * (lo + hi);
    const Eigen::Vector3d a = mean + lo * u, b = mean + hi * u;
    // The radius measured again from the segment chosen: it holds every point whatever the
    // rounding above.
    const Eigen::Vector3d e = b - a;
    const double ee = e.squaredNorm();
    double radius = 0.0;
    for (const Eigen::Vector3d& v : points) {
      const double t = ee > 0 ? std::clamp((v - a).dot(e) / ee, 0.0, 1.0) : 0.0;
      radius = std::max(radius, (v - (a + t * e)).norm());
    }
    radius = radius * (1.0 + 1e-12) + s.radius + kBoundRoundingSlack;
    const double volume = radius * radius * (std::sqrt(ee) + 4.0 / 3.0 * radius);
    if (volume < best_volume) {
      best_volume = volume;
      cover.ok = true;
      cover.centre = 0.5 * (a + b);
      cover.half = 0.5 * e;
      cover.radius = radius;
    }
  }
  return cover;
}

}  // namespace urplan
