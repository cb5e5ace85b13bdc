// The checker's pairs of segment-like geoms (spheres and capsules: a segment, or a point, and a
// radius), measured several at a time; and a screen for the pairs with other bounded convex
// geoms (meshes' hulls, boxes, cylinders, ellipsoids), each measured as a capsule that contains
// it (CoverOf, src/core/geom_distance.h): a bound of the cover is a bound of the geom, looser.
// Every pair is grouped under a geom the arm moves; its partners' segments lie side by side
// (structure of arrays), so one pass measures the group's segment against kLanes partners with SIMD
// arithmetic (two doubles with SSE2 on any x86-64, four with AVX when built with URPLAN_NATIVE=ON).
// The bounds are slab bounds along directions between nearest points found: each is a lower bound
// whatever the rounding of those points, less the radii and SegmentPairBound's rounding slack.
// Partners that do not move are placed once.
#pragma once

#include <mujoco/mujoco.h>

#include <cstddef>
#include <vector>

#include "src/model/scene.h"

namespace urplan {

class SegmentPairs {
 public:
#if defined(__AVX__)
  static constexpr int kLanes = 4;
#else
  static constexpr int kLanes = 2;
#endif

  // `d`: the model placed at any configuration (the geoms the arm does not move keep their poses).
  SegmentPairs(const Scene& scene, const mjData* d);

  // Whether pair `index` of Scene::collision_pairs() is one of these: measured (both geoms
  // spheres or capsules) or screened (at least one measured as its cover).
  bool covers(std::size_t index) const { return covered_[index]; }
  // Whether slot k's bound is the pair's own (not its covers').
  bool slot_exact(std::size_t k) const { return exact_[k]; }
  bool empty() const { return groups_.empty(); }

  // A sound lower bound of every covered pair's distance for the geom poses in d: slot k holds
  // pair slot_pair(k) (-1: a padding slot, a point far away). Each slot gets the distance from
  // its moving geom's segment's midpoint to the partner's segment less the half-length; where
  // one of kLanes slots is nearer than `cull`, they get the larger of that and the segments'
  // slab bound, as SegmentPairBound gives it (src/core/geom_distance.h).
  // With `values` false only "at least cull?" is wanted: a slot found that far may keep `cull`
  // itself as its bound (a cheaper test, without square roots).
  void Compute(const mjData* d, double cull, bool values = true);
  std::size_t slots() const { return pair_.size(); }
  int slot_pair(std::size_t k) const { return pair_[k]; }
  double slot_bound(std::size_t k) const { return bound_[k]; }
  // The slots whose bound the last Compute found below `cull`, group by group.
  const std::vector<std::size_t>& below() const { return below_; }
  // How many slots the last Compute measured segment to segment (in kLanes).
  std::size_t measured() const { return measured_; }

 private:
  // Where a geom's segment comes from: its own (a sphere's or capsule's: geom_xpos and the z
  // axis of geom_xmat, half-length `half`), or its cover's, fixed in its body's frame (start p,
  // direction e; placed by xpos and xmat, which the checker always completes).
  struct Source {
    int geom = -1;
    bool own = true;
    int body = -1;
    double half = 0.0, radius = 0.0;
    double p[3] = {0, 0, 0}, e[3] = {0, 0, 0};
  };
  struct Group {
    Source source;  // the moving geom every slot of the group is measured from
    double half = 0.0, length2 = 0.0, inv_length2 = 0.0;  // its segment's (2 half)^2, inverse
    std::size_t begin = 0, end = 0;                       // slots, a multiple of kLanes apart
    std::size_t box_begin = 0, box_end = 0;               // its static boxes, in boxes_
  };
  // A static box partner: bounded by its six faces' planes (the box is where all six half-spaces
  // meet, so the largest of the segment's distances beyond one of them is a bound).
  struct BoxPartner {
    std::size_t slot = 0;
    double centre[3] = {0, 0, 0};
    double axes[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // rows: the box's axes (world)
    double half[3] = {0, 0, 0};
    double radii = 0.0;
  };
  struct MovingPartner {
    std::size_t slot = 0;
    std::size_t source = 0;  // in moving_sources_
  };
  // The segment (start p, direction e) of a placed source.
  static void SegmentOf(const mjData* d, const Source& s, double* p, double* e);
  // Stores the partner's segment (start p, direction e) in slot k.
  void SetPartner(std::size_t k, const double* p, const double* e);

  std::vector<bool> covered_;
  std::vector<bool> exact_;  // per slot
  std::vector<Group> groups_;
  std::vector<MovingPartner> moving_;
  // The moving partners' sources, each placed once per Compute (start, direction: 6 each).
  std::vector<Source> moving_sources_;
  std::vector<double> moving_segments_;
  std::vector<BoxPartner> boxes_;
  // Per slot: the partner's segment start p and direction e = q - p, |e|^2 and its inverse (0 for
  // a point), the radii's sum, the pair.
  std::vector<double> px_, py_, pz_, ex_, ey_, ez_, ee_, inv_ee_, radii_;
  std::vector<int> pair_;
  std::vector<double> bound_;
  std::size_t measured_ = 0;  // slots whose segments the last Compute measured
  std::vector<std::size_t> below_;
};

}  // namespace urplan
