#include "src/edit/convex_pieces.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace urplan {
namespace {

using Vec = Eigen::Vector3d;
using Polygon = std::vector<Vec>;

// Points without exact repeats (a soup of triangles repeats every shared corner).
std::vector<Vec> Unique(std::vector<Vec> points) {
  auto less = [](const Vec& a, const Vec& b) {
    return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  };
  std::sort(points.begin(), points.end(), less);
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

std::vector<Vec> PointsOf(const std::vector<Polygon>& polygons) {
  std::vector<Vec> points;
  for (const Polygon& p : polygons) points.insert(points.end(), p.begin(), p.end());
  return Unique(std::move(points));
}

// The parts of a convex polygon on each side of the plane u.x = t (a point on it goes to both).
void Clip(const Polygon& poly, const Vec& u, double t, Polygon* below, Polygon* above) {
  below->clear();
  above->clear();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec& a = poly[i];
    const Vec& b = poly[(i + 1) % n];
    const double sa = u.dot(a) - t, sb = u.dot(b) - t;
    if (sa <= 0) below->push_back(a);
    if (sa >= 0) above->push_back(a);
    if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) {
      const Vec x = a + (sa / (sa - sb)) * (b - a);
      below->push_back(x);
      above->push_back(x);
    }
  }
  if (below->size() < 3) below->clear();
  if (above->size() < 3) above->clear();
}

struct Piece {
  std::vector<Polygon> polygons;
  ConvexHull hull;
  // The best cut found for it: what it gains, and the two sides.
  bool searched = false;
  double gain = 0.0;
  std::vector<Polygon> below, above;
  ConvexHull below_hull, above_hull;
};

void FindCut(Piece& piece, const DecomposeOptions& options) {
  piece.searched = true;
  piece.gain = 0.0;
  const std::vector<Vec> points = PointsOf(piece.polygons);
  Vec mean = Vec::Zero();
  for (const Vec& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  std::vector<Polygon> below, above;
  Polygon b, a;
  // The piece's principal axes (the longest first), then the mesh frame's axes.
  std::vector<Vec> axes;
  for (int axis = 2; axis >= 0; --axis) axes.push_back(eig.eigenvectors().col(axis).normalized());
  for (int axis = 0; axis < 3; ++axis) {  // unless one of those already
    bool near = false;
    for (int k = 0; k < 3; ++k) near = near || std::abs(axes[k][axis]) > 0.99;
    if (!near) axes.push_back(Vec::Unit(axis));
  }
  for (const Vec& u : axes) {
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec& p : points) {
      lo = std::min(lo, u.dot(p));
      hi = std::max(hi, u.dot(p));
    }
    for (int k = 1; k <= options.cuts_per_axis; ++k) {
      const double t = lo + (hi - lo) * k / (options.cuts_per_axis + 1);
      below.clear();
      above.clear();
      for (const Polygon& poly : piece.polygons) {
        Clip(poly, u, t, &b, &a);
        if (!b.empty()) below.push_back(b);
        if (!a.empty()) above.push_back(a);
      }
      if (below.empty() || above.empty()) continue;
      auto hb = HullOf(PointsOf(below));
      if (!hb) continue;
      auto ha = HullOf(PointsOf(above));
      if (!ha) continue;
      const double gain = piece.hull.volume - hb->volume - ha->volume;
      if (gain > piece.gain) {
        piece.gain = gain;
        piece.below = below;
        piece.above = above;
        piece.below_hull = std::move(*hb);
        piece.above_hull = std::move(*ha);
      }
    }
  }
}

}  // namespace

double ConvexHull::Excess(const Eigen::Vector3d& p) const {
  double worst = -INFINITY;
  for (const Eigen::Vector4d& plane : planes) {
    worst = std::max(worst, plane.head<3>().dot(p) + plane[3]);
  }
  return worst;
}

std::optional<ConvexHull> HullOf(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) return std::nullopt;
  std::vector<coordT> coords;
  coords.reserve(points.size() * 3);
  for (const Vec& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  // Qhull's messages go nowhere: a degenerate set is an answer here, not an error to print.
  FILE* sink = std::fopen("/dev/null", "w");
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, sink);
  char options[] = "qhull Qt";
  const int exitcode = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False,
                                    options, nullptr, sink);
  std::optional<ConvexHull> hull;
  if (exitcode == 0) {
    qh_getarea(qh, qh->facet_list);
    ConvexHull h;
    h.volume = qh->totvol;
    vertexT* vertex;
    FORALLvertices {
      const coordT* c = vertex->point;
      h.vertices.emplace_back(c[0], c[1], c[2]);
    }
    facetT* facet;
    FORALLfacets {
      h.planes.emplace_back(facet->normal[0], facet->normal[1], facet->normal[2], facet->offset);
    }
    if (h.volume > 0 && h.vertices.size() >= 4) hull = std::move(h);
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (sink) std::fclose(sink);
  return hull;
}

Decomposition DecomposeMesh(const TriangleMesh& mesh, const DecomposeOptions& options) {
  Decomposition out;
  const int nv = static_cast<int>(mesh.vertices.size());
  // Closed: every edge (between welded corners) borders exactly two triangles.
  std::map<std::tuple<double, double, double>, int> weld;
  std::vector<int> id(mesh.vertices.size());
  for (int i = 0; i < nv; ++i) {
    const Vec& v = mesh.vertices[i];
    if (!v.allFinite()) {
      out.problem = "vertex " + std::to_string(i) + " is not finite";
      return out;
    }
    id[i] = weld.emplace(std::make_tuple(v.x(), v.y(), v.z()), static_cast<int>(weld.size()))
                .first->second;
  }
  std::map<std::pair<int, int>, int> edges;
  std::map<std::pair<int, int>, int> directed;  // a consistently oriented surface has each once
  std::vector<Polygon> polygons;
  double volume6 = 0.0;
  for (const auto& f : mesh.faces) {
    for (int k : f) {
      if (k < 0 || k >= nv) {
        out.problem = "a face names vertex " + std::to_string(k) + " of " + std::to_string(nv);
        return out;
      }
    }
    const Vec &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    volume6 += a.dot(b.cross(c));
    for (int k = 0; k < 3; ++k) {
      const int i = id[f[k]], j = id[f[(k + 1) % 3]];
      ++edges[{std::min(i, j), std::max(i, j)}];
      ++directed[{i, j}];
    }
    polygons.push_back({a, b, c});
  }
  int open = 0;
  for (const auto& [edge, count] : edges) open += count != 2;
  if (open > 0) {
    out.problem = "it is open (" + std::to_string(open) +
                  " edges do not border exactly two triangles), so it has no inside to fit";
    return out;
  }
  const auto whole = HullOf(Unique(mesh.vertices));
  if (!whole) {
    out.problem = "it spans no volume (its vertices lie on a plane)";
    return out;
  }
  out.hull_volume = whole->volume;
  bool oriented = true;
  for (const auto& [edge, count] : directed) oriented = oriented && count == 1;
  // Its volume only where its faces agree on outside; the pieces contain it either way.
  out.mesh_volume = oriented ? std::abs(volume6) / 6.0 : 0.0;
  if (oriented && out.mesh_volume <= 0) {
    out.problem = "it encloses no volume";
    return out;
  }
  std::vector<Piece> pieces(1);
  pieces[0].polygons = std::move(polygons);
  pieces[0].hull = *whole;
  const double needed = options.min_gain * whole->volume;
  while (static_cast<int>(pieces.size()) < options.max_pieces) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (!pieces[i].searched) FindCut(pieces[i], options);
      if (pieces[i].gain > pieces[best].gain) best = i;
    }
    if (pieces[best].gain < needed) break;
    Piece below, above;
    below.polygons = std::move(pieces[best].below);
    below.hull = std::move(pieces[best].below_hull);
    above.polygons = std::move(pieces[best].above);
    above.hull = std::move(pieces[best].above_hull);
    pieces[best] = std::move(below);
    pieces.push_back(std::move(above));
  }
  if (static_cast<int>(pieces.size()) >= options.max_pieces) {
    for (Piece& p : pieces) {
      if (!p.searched) FindCut(p, options);
      out.at_limit = out.at_limit || p.gain >= needed;
    }
  }
  for (Piece& p : pieces) out.pieces.push_back(std::move(p.hull));
  return out;
}

}  // namespace urplan
