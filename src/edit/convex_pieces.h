// Convex pieces of a triangle mesh (issue 37): MuJoCo 2.2.2 collides a mesh geom as its convex
// hull, which for a non-convex link (the UR5's forearm, an elbow and a tube) swallows what comes
// near its concave side. DecomposeMesh cuts the mesh with planes, each triangle clipped into the
// sides it crosses, and returns the convex hull of each side's part: the union of the hulls
// contains every vertex and every triangle of the mesh (and, for a closed mesh, its inside: the
// part of the solid on one side of a cut is bounded by that side's surface and the cut's face,
// whose edge loop lies on that side's surface). Cuts are chosen greedily across the pieces'
// principal axes and the mesh frame's axes, each the one that removes the most hull volume, until
// a cut gains too little or the pieces reach their limit. Hulls are Qhull's (Debian's
// libqhull-dev).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace urplan {

struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;  // the hull's vertices
  // Facet planes (unit normal n, offset c): a point p is inside when n.p + c <= 0 for all.
  std::vector<Eigen::Vector4d> planes;
  double volume = 0.0;
  // The largest n.p + c over the planes (<= 0 inside; metres).
  double Excess(const Eigen::Vector3d& p) const;
};

// The convex hull of the points, or nothing when they span no volume (fewer than 4 points, all on
// a plane or a line).
std::optional<ConvexHull> HullOf(const std::vector<Eigen::Vector3d>& points);

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
};

struct DecomposeOptions {
  int max_pieces = 8;      // at most this many pieces (1: the hull)
  double min_gain = 0.05;  // a cut must remove this fraction of the whole hull's volume
  int cuts_per_axis = 7;   // candidate planes per axis, evenly across the piece
};

struct Decomposition {
  std::vector<ConvexHull> pieces;  // one piece (the hull) when no cut gains enough
  double hull_volume = 0.0;        // the single hull's
  double mesh_volume = 0.0;  // what the closed mesh encloses (0: its faces disagree on outside)
  std::string problem;    // why the mesh cannot be decomposed (pieces then empty): degenerate, open
  bool at_limit = false;  // stopped at max_pieces while a cut would still have gained enough
};

// The mesh's convex pieces. A mesh with no volume, with an edge not shared by exactly two
// triangles (open), or with an index out of range gets `problem` set and no pieces.
Decomposition DecomposeMesh(const TriangleMesh& mesh, const DecomposeOptions& options = {});

}  // namespace urplan
