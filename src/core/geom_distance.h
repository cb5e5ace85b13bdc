// Sound distances between MuJoCo geoms, computed by urplan itself (MuJoCo 2.2.2's narrow phase
// gives contacts, not distances, at large margins: docs/PITFALLS.md).
//
// Every geom is a convex core swept by a sphere of radius `radius`: a sphere is a point core, a
// capsule a segment core, a box, cylinder, ellipsoid or mesh (its convex hull, as MuJoCo
// collides it) its own core with radius 0; a plane is the half-space below it. The distance of
// two geoms is the distance of their cores minus both radii.
//
// Soundness rests on one inequality: for any unit vector n, the distance of convex sets A and B
// is at least min_{b in B} n.b - max_{a in A} n.a (they lie on either side of a slab of that
// width). Both terms are support functions, evaluated exactly for every core. Closed forms
// (point and segment pairs) and GJK (everything else) only choose n; the value returned is this
// bound for that n, never the length of a pair of points. So the bound cannot exceed the true
// distance whatever the search did, and it is tight when n is the true separating direction:
// GJK stops when the bound and the best pair of points are within kDistanceTolerance. Height
// fields are not convex: see ShapeDistance.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace urplan {

// GJK stops when its lower bound is within this (absolute, metres) or kDistanceRelTolerance
// (relative) of the length of its best pair of points; within 1 mm of contact, within 1e-9 m
// (or at its iteration limit).
inline constexpr double kDistanceTolerance = 2e-5;
inline constexpr double kDistanceRelTolerance = 1e-4;

enum class CoreKind {
  kPoint,
  kSegment,
  kBox,
  kCylinder,
  kEllipsoid,
  kHull,
  kPlane,
  kHField,  // a height field: bounded cell by cell (not a convex core)
  kNone
};

// A geom's shape in its own frame (geom_xpos / geom_xmat place it).
struct GeomShape {
  CoreKind core = CoreKind::kNone;
  double radius = 0.0;                             // sphere / capsule rounding
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box half sizes; cylinder (r, r, h);
                                                   // ellipsoid radii; segment (0, 0, h)
  std::vector<Eigen::Vector3d> vertices;  // hull: its vertices (local frame; MuJoCo's hull graph)
  // Hull: each vertex's neighbours on the hull (vertex i's are neighbours[neighbour_begin[i] ..
  // neighbour_begin[i + 1]]), from MuJoCo's convex graph; empty when it has none. The support
  // then climbs from the best of `extremes` (the vertices farthest along +-x, +-y, +-z) to a
  // vertex no neighbour beats, which on a convex hull is the farthest.
  std::vector<int> neighbour_begin, neighbours;
  std::vector<int> extremes;
  // Height field: a grid of nrow x ncol elevations (metres, row r at y = -half.y + r * dy, column
  // c at x = -half.x + c * dx) over [-half.x, half.x] x [-half.y, half.y], solid down to
  // -half.z (MuJoCo's hfield_size: x, y, z_top, z_bottom).
  int nrow = 0, ncol = 0;
  std::vector<double> elevation;
};

// The shape MuJoCo collides for geom g; core kNone for a geom urplan cannot bound (a mesh
// without vertices, a height field of fewer than 2x2 points, a type newer than MuJoCo 2.2).
GeomShape ShapeOf(const mjModel* m, int g);

// A placed shape.
struct PlacedShape {
  const GeomShape* shape = nullptr;
  Eigen::Vector3d pos;
  Eigen::Matrix3d rot;  // columns: the geom's axes in the world
};

// The result of a distance query between two placed shapes.
struct DistanceResult {
  // A lower bound on the signed distance of the two shapes (negative: the cores' distance is
  // less than the sum of the radii; 0 when the cores touch or overlap, so overlapping
  // unrounded shapes report 0: ask MuJoCo for a depth). Values >= `cap` are not refined.
  double lower = 0.0;
  // Nearest points found (world), on the shapes' surfaces, and the unit normal from the first
  // shape towards the second (zero when the cores overlap).
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero(), p2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

// The sound lower bound above. Neither shape may be kNone; two planes (or height fields, or a
// plane and a height field) are not a pair. A height field is bounded cell by cell: each cell's
// solid (MuJoCo's two triangular prisms) lies inside the convex hull of its four corners and their
// four feet, and the bound is the least of the cells' within reach.
DistanceResult ShapeDistance(const PlacedShape& a, const PlacedShape& b, double cap);

// Subtracted from every bound: covers the rounding of the few dot products that make it.
inline constexpr double kBoundRoundingSlack = 1e-9;

// The same bound for two point/segment cores (spheres, capsules), straight from MuJoCo's geom
// arrays (geom_xpos: 3, geom_xmat: 9, row-major), without the nearest points: for hot loops.
double SegmentPairBound(const GeomShape& a, const double* pos_a, const double* mat_a,
                        const GeomShape& b, const double* pos_b, const double* mat_b);
// A capsule that contains a bounded convex shape (box, cylinder, ellipsoid, hull, with its
// radius), in the shape's own frame: the segment centre +- half, and the radius. Containing the
// shape's vertices (a hull's, or the corners of the box around a cylinder or an ellipsoid) with
// the radius rounded up, it contains the shape: a capsule is convex. Of the capsules along the
// shape's principal axes and its frame's axes, the one of least volume.
struct CoverCapsule {
  bool ok = false;  // false for the other kinds (points, segments, planes, height fields)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), half = Eigen::Vector3d::Zero();
  double radius = 0.0;
};
CoverCapsule CoverOf(const GeomShape& s);

inline bool IsSegmentLike(CoreKind k) { return k == CoreKind::kPoint || k == CoreKind::kSegment; }

// The shapes' support point (world) in direction d: the point of the core (without the radius)
// that maximises d.x.
Eigen::Vector3d CoreSupport(const PlacedShape& s, const Eigen::Vector3d& d);
// A hull with neighbours (GeomShape::neighbours): the vertex farthest along `local` (the shape's
// frame), by climbing the hull's edges.
int HullSupportVertex(const GeomShape& shape, const Eigen::Vector3d& local);

// "sphere", "capsule", ... for messages.
std::string GeomTypeName(int type);

}  // namespace urplan
