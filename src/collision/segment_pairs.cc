#include "src/collision/segment_pairs.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__SSE2__) || defined(__AVX__)
#include <immintrin.h>
#endif
#include <limits>

#include "src/core/geom_distance.h"

namespace urplan {
namespace {

// Subtracted from every bound, as SegmentPairBound does.
constexpr double kRoundingSlack = kBoundRoundingSlack;
constexpr double kTiny = 1e-24;

// 1 / |e|^2 for a segment of that length squared; 0 for a point.
double InverseOrZero(double length2) { return length2 > kTiny ? 1.0 / length2 : 0.0; }

// kLanes doubles in one value (GCC's and Clang's vector extension): +, -, *, / and comparisons
// act lane by lane. Four with AVX (URPLAN_NATIVE on a machine that has it), else two (SSE2).
typedef double Lanes __attribute__((vector_size(8 * SegmentPairs::kLanes)));
typedef long long Mask __attribute__((vector_size(8 * SegmentPairs::kLanes)));

inline Lanes Load(const std::vector<double>& v, std::size_t k) {
  Lanes x;
  std::memcpy(&x, v.data() + k, sizeof x);
  return x;
}
inline void Store(const Lanes& x, std::vector<double>& v, std::size_t k) {
  std::memcpy(v.data() + k, &x, sizeof x);
}
inline Lanes Splat(double x) { return Lanes{} + x; }
// m ? x : y, lane by lane (m's lanes are all ones or all zeros).
inline Lanes Select(Mask m, Lanes x, Lanes y) {
  return reinterpret_cast<Lanes>((m & reinterpret_cast<Mask>(x)) |
                                 (~m & reinterpret_cast<Mask>(y)));
}
inline Lanes Min(Lanes a, Lanes b) { return Select(a < b, a, b); }
inline Lanes Max(Lanes a, Lanes b) { return Select(a > b, a, b); }
inline Lanes Clamp01(Lanes x) { return Min(Max(x, Splat(0.0)), Splat(1.0)); }
inline bool Any(Mask m) {
  long long any = 0;
  for (int l = 0; l < SegmentPairs::kLanes; ++l) any |= m[l];
  return any != 0;
}
inline Lanes Sqrt(Lanes x) {
#if defined(__AVX__)
  return reinterpret_cast<Lanes>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(x)));
#elif defined(__SSE2__)
  return reinterpret_cast<Lanes>(_mm_sqrt_pd(reinterpret_cast<__m128d>(x)));
#else
  for (int l = 0; l < SegmentPairs::kLanes; ++l) x[l] = std::sqrt(x[l]);
  return x;
#endif
}

}  // namespace

void SegmentPairs::SegmentOf(const mjData* d, const Source& s, double* p, double* e) {
  if (s.own) {
    const double* c = d->geom_xpos + 3 * s.geom;
    const double* r = d->geom_xmat + 9 * s.geom;
    for (int k = 0; k < 3; ++k) {
      const double axis = s.half * r[3 * k + 2];  // the geom's z axis: the matrix's third column
      p[k] = c[k] - axis;
      e[k] = 2.0 * axis;
    }
    return;
  }
  const double* x = d->xpos + 3 * s.body;
  const double* r = d->xmat + 9 * s.body;
  for (int k = 0; k < 3; ++k) {
    const double* row = r + 3 * k;
    p[k] = x[k] + row[0] * s.p[0] + row[1] * s.p[1] + row[2] * s.p[2];
    e[k] = row[0] * s.e[0] + row[1] * s.e[1] + row[2] * s.e[2];
  }
}

void SegmentPairs::SetPartner(std::size_t k, const double* p, const double* e) {
  px_[k] = p[0];
  py_[k] = p[1];
  pz_[k] = p[2];
  ex_[k] = e[0];
  ey_[k] = e[1];
  ez_[k] = e[2];
}

SegmentPairs::SegmentPairs(const Scene& scene, const mjData* d) {
  const mjModel* m = scene.query_model();
  const auto& pairs = scene.collision_pairs();
  covered_.assign(pairs.size(), false);
  auto moves = [&](int geom) { return scene.geom_reach(geom).maxCoeff() > 0.0; };
  // Each geom's source: its own segment, or its cover's in its body's frame (none: not here).
  std::vector<Source> sources(m->ngeom);
  std::vector<bool> has_source(m->ngeom, false);
  for (int g = 0; g < m->ngeom; ++g) {
    const GeomShape& shape = scene.geom_shape(g);
    Source& s = sources[g];
    s.geom = g;
    if (IsSegmentLike(shape.core)) {
      s.half = shape.half.z();
      s.radius = shape.radius;
      has_source[g] = true;
      continue;
    }
    const CoverCapsule cover = CoverOf(shape);
    if (!cover.ok) continue;
    // The cover in the body's frame: geom_pos + R(geom_quat) (centre -+ half).
    double rot[9];
    mju_quat2Mat(rot, m->geom_quat + 4 * g);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(rot);
    const Eigen::Vector3d pos(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]);
    const Eigen::Vector3d start = pos + r * (cover.centre - cover.half);
    const Eigen::Vector3d dir = r * (2.0 * cover.half);
    s.own = false;
    s.body = m->geom_bodyid[g];
    s.half = cover.half.norm();
    s.radius = cover.radius;
    for (int k = 0; k < 3; ++k) {
      s.p[k] = start[k];
      s.e[k] = dir[k];
    }
    has_source[g] = true;
  }
  // Pairs under their first moving geom, in the order of the pairs; static boxes apart.
  std::vector<std::vector<std::pair<int, int>>> by_geom(m->ngeom);  // (pair, partner)
  std::vector<std::vector<std::pair<int, int>>> boxes_of(m->ngeom);
  std::vector<int> order;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const GeomPair& pair = pairs[i];
    if (std::isfinite(pair.least)) continue;  // a bounded pair: the checker shifts it
    int a = pair.geom1, b = pair.geom2;
    if (!moves(a)) std::swap(a, b);
    if (!moves(a) || !has_source[a]) continue;
    const bool box = !moves(b) && scene.geom_shape(b).core == CoreKind::kBox;
    if (!box && !has_source[b]) continue;
    covered_[i] = true;
    if (by_geom[a].empty() && boxes_of[a].empty()) order.push_back(a);
    (box ? boxes_of : by_geom)[a].emplace_back(static_cast<int>(i), b);
  }
  // |e|^2 and its inverse are the segment's length squared, (2 half)^2, whatever its pose.
  auto add_slot = [&](int pair, double half, double radii, bool exact, const double* p,
                      const double* e) {
    for (auto* v : {&px_, &py_, &pz_, &ex_, &ey_, &ez_}) v->push_back(0.0);
    const double length2 = 4.0 * half * half;
    ee_.push_back(length2);
    inv_ee_.push_back(InverseOrZero(length2));
    radii_.push_back(radii);
    pair_.push_back(pair);
    exact_.push_back(exact);
    SetPartner(pair_.size() - 1, p, e);
  };
  const double far[3] = {1e9, 1e9, 1e9}, none[3] = {0, 0, 0};  // padding: a point far away
  std::vector<int> moving_index(m->ngeom, -1);
  for (const int a : order) {
    Group group;
    group.source = sources[a];
    group.half = group.source.half;
    group.length2 = 4.0 * group.half * group.half;
    group.inv_length2 = InverseOrZero(group.length2);
    group.begin = pair_.size();
    for (const auto& [index, b] : by_geom[a]) {
      const Source& partner = sources[b];
      double p[3], e[3];
      SegmentOf(d, partner, p, e);
      if (moves(b)) {
        if (moving_index[b] < 0) {
          moving_index[b] = static_cast<int>(moving_sources_.size());
          moving_sources_.push_back(partner);
        }
        moving_.push_back({pair_.size(), static_cast<std::size_t>(moving_index[b])});
      }
      add_slot(index, partner.half, group.source.radius + partner.radius,
               group.source.own && partner.own, p, e);
    }
    while (pair_.size() % kLanes != 0) add_slot(-1, 0.0, 0.0, true, far, none);
    group.end = pair_.size();
    groups_.push_back(group);
  }
  // The static boxes' slots after every group's segment slots.
  for (Group& group : groups_) {
    group.box_begin = boxes_.size();
    for (const auto& [index, b] : boxes_of[group.source.geom]) {
      BoxPartner box;
      box.slot = pair_.size();
      const GeomShape& shape = scene.geom_shape(b);
      for (int k = 0; k < 3; ++k) {
        box.centre[k] = d->geom_xpos[3 * b + k];
        box.half[k] = shape.half[k];
        // Row k of the transpose: the box's k-th axis, column k of geom_xmat.
        for (int j = 0; j < 3; ++j) box.axes[3 * k + j] = d->geom_xmat[9 * b + 3 * j + k];
      }
      box.radii = group.source.radius + shape.radius;
      boxes_.push_back(box);
      add_slot(index, 0.0, box.radii, false, far, none);
    }
    group.box_end = boxes_.size();
  }
  bound_.assign(pair_.size(), std::numeric_limits<double>::infinity());
  moving_segments_.assign(6 * moving_sources_.size(), 0.0);
}

void SegmentPairs::Compute(const mjData* d, double cull, bool values) {
  for (std::size_t k = 0; k < moving_sources_.size(); ++k) {
    double* segment = moving_segments_.data() + 6 * k;
    SegmentOf(d, moving_sources_[k], segment, segment + 3);
  }
  for (const MovingPartner& m : moving_) {
    const double* segment = moving_segments_.data() + 6 * m.source;
    SetPartner(m.slot, segment, segment + 3);
  }
  // kLanes slots at a time (a group's slots come in multiples of kLanes). First the distance from
  // the group's
  // segment's midpoint m to the partner's segment, less the group's half-length (every point of
  // the group's segment is that close to m): the slab along m - c, c the nearest point found,
  // so that rounding in c cannot make it too large. Where one of the lanes is nearer than `cull`,
  // they all get the segments' slab bound as well, and each slot keeps the larger of its two
  // bounds.
  measured_ = 0;
  below_.clear();
  const Lanes zero = Splat(0.0), one = Splat(1.0);
  // Notes the slots of the block at k whose bound is below cull.
  auto note_below = [&](std::size_t k, const Lanes& bound) {
    for (int l = 0; l < kLanes; ++l) {
      if (bound[l] < cull && pair_[k + l] >= 0) below_.push_back(k + l);
    }
  };
  for (const Group& group : groups_) {
    double p1[3], d1[3];
    SegmentOf(d, group.source, p1, d1);
    const double p1x = p1[0], p1y = p1[1], p1z = p1[2];
    const double d1x = d1[0], d1y = d1[1], d1z = d1[2];
    const double cx = p1x + 0.5 * d1x, cy = p1y + 0.5 * d1y, cz = p1z + 0.5 * d1z;
    const double half = group.half, a = group.length2, inv_a = group.inv_length2;
    const bool a_point = a <= kTiny;
    for (std::size_t j = group.box_begin; j < group.box_end; ++j) {
      const BoxPartner& box = boxes_[j];
      // The segment's ends in the box's frame; the largest over the six faces of the nearer end's
      // height above the face.
      const double u[3] = {p1x - box.centre[0], p1y - box.centre[1], p1z - box.centre[2]};
      double beyond = -std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        const double* axis = box.axes + 3 * k;
        const double s0 = axis[0] * u[0] + axis[1] * u[1] + axis[2] * u[2];
        const double s1 = s0 + (axis[0] * d1x + axis[1] * d1y + axis[2] * d1z);
        const double lo = s0 < s1 ? s0 : s1, hi = s0 < s1 ? s1 : s0;
        beyond = std::max(beyond, std::max(lo - box.half[k], -hi - box.half[k]));
      }
      const double bound = beyond - box.radii - kRoundingSlack;
      bound_[box.slot] = bound;
      if (bound < cull) below_.push_back(box.slot);
    }
    for (std::size_t k = group.begin; k < group.end; k += kLanes) {
      const Lanes p2x = Load(px_, k), p2y = Load(py_, k), p2z = Load(pz_, k);
      const Lanes d2x = Load(ex_, k), d2y = Load(ey_, k), d2z = Load(ez_, k);
      const Lanes e = Load(ee_, k), inv_e = Load(inv_ee_, k), radii = Load(radii_, k);
      if (!values && cull >= 0.0) {
        // Only "at least cull?": the same bound compared without a square root or a division,
        // slab >= need |n| as slab >= 0 and slab^2 >= need^2 |n|^2. Slots that pass keep `cull`.
        const Lanes wx = cx - p2x, wy = cy - p2y, wz = cz - p2z;
        const Lanes t = Clamp01((wx * d2x + wy * d2y + wz * d2z) * inv_e);
        const Lanes nx = wx - t * d2x, ny = wy - t * d2y, nz = wz - t * d2z;
        const Lanes len2 = nx * nx + ny * ny + nz * nz;
        const Lanes slab =
            (nx * wx + ny * wy + nz * wz) - Max(nx * d2x + ny * d2y + nz * d2z, zero);
        const Lanes need = cull + half + radii + kRoundingSlack;
        const Mask clear = (len2 > 1e-24) & (slab >= 0.0) & (slab * slab >= need * need * len2);
        if (!Any(~clear)) {
          Store(Splat(cull), bound_, k);
          continue;
        }
      }
      Lanes bound;
      {
        const Lanes wx = cx - p2x, wy = cy - p2y, wz = cz - p2z;
        const Lanes t = Clamp01((wx * d2x + wy * d2y + wz * d2z) * inv_e);
        const Lanes nx = wx - t * d2x, ny = wy - t * d2y, nz = wz - t * d2z;
        const Lanes len = Sqrt(nx * nx + ny * ny + nz * nz);
        // n.(m - p2) - max(0, n.d2): the slab between m and the partner's segment, times |n|.
        const Lanes n_w = nx * wx + ny * wy + nz * wz;
        const Lanes n_d2 = nx * d2x + ny * d2y + nz * d2z;
        const Mask apart = len > 1e-12;
        const Lanes slab = (n_w - Max(n_d2, zero)) / Select(apart, len, one);
        bound = Select(apart, slab, zero) - half - radii - kRoundingSlack;
      }
      if (!Any(bound < cull)) {
        Store(bound, bound_, k);
        continue;
      }
      measured_ += kLanes;
      // ClosestSegmentPoints' cases, each lane computing every one and keeping its own.
      const Lanes rx = p1x - p2x, ry = p1y - p2y, rz = p1z - p2z;
      const Lanes f = d2x * rx + d2y * ry + d2z * rz;
      const Lanes c = d1x * rx + d1y * ry + d1z * rz;
      const Lanes b = d1x * d2x + d1y * d2y + d1z * d2z;
      const Lanes denom = a * e - b * b;
      const Mask general = denom > 1e-12 * a * e;
      const Lanes s0 =
          Select(general, Clamp01((b * f - c * e) / Select(general, denom, one)), zero);
      const Lanes t0 = (b * s0 + f) * inv_e;
      const Lanes s_low = Clamp01(-c * inv_a);
      const Lanes s_high = Clamp01((b - c) * inv_a);
      Lanes s = Select(t0 < 0.0, s_low, Select(t0 > 1.0, s_high, s0));
      Lanes t = Clamp01(t0);
      // A partner that is a point: t = 0, s = -c / a clamped. The group's own a point: s = 0.
      const Mask e_point = e <= kTiny;
      s = Select(e_point, s_low, s);
      t = Select(e_point, zero, t);
      if (a_point) {
        s = zero;
        t = Clamp01(f * inv_e);
      }
      // The direction between the closest points found, then the slab along it:
      // (min(n.p2, n.q2) - max(n.p1, n.q1)) / |n|.
      const Lanes nx = (p2x + t * d2x) - (p1x + s * d1x);
      const Lanes ny = (p2y + t * d2y) - (p1y + s * d1y);
      const Lanes nz = (p2z + t * d2z) - (p1z + s * d1z);
      const Lanes len = Sqrt(nx * nx + ny * ny + nz * nz);
      const Lanes n_p2 = nx * p2x + ny * p2y + nz * p2z;
      const Lanes n_q2 = n_p2 + (nx * d2x + ny * d2y + nz * d2z);
      const Lanes n_p1 = nx * p1x + ny * p1y + nz * p1z;
      const Lanes n_q1 = n_p1 + (nx * d1x + ny * d1y + nz * d1z);
      const Mask apart = len > 1e-12;  // else the cores touch: 0 is a bound
      const Lanes slab = (Min(n_p2, n_q2) - Max(n_p1, n_q1)) / Select(apart, len, one);
      const Lanes exact = Select(apart, Max(slab, zero), zero) - radii - kRoundingSlack;
      const Lanes best = Max(exact, bound);
      Store(best, bound_, k);
      note_below(k, best);
    }
  }
}

}  // namespace urplan
