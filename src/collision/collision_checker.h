// CollisionChecker: is a configuration valid, how far is the arm from touching anything, and
// which geoms touch. Backed by MuJoCo: mj_kinematics places the geoms and MuJoCo's own
// narrow-phase functions (mjCOLLISIONFUNC, margin 0) decide contact for each pair of
// Scene::collision_pairs(). Distances are urplan's sound lower bounds
// (src/core/geom_distance.h), with MuJoCo's depth for pairs in contact. One mjData per
// checker: use one checker per thread. Geom poses come from ArmKinematics (the arm's bodies only),
// which tests hold to mj_kinematics.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "src/collision/segment_pairs.h"
#include "src/core/types.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"

namespace urplan {

struct CheckerOptions {
  // A configuration is valid when every checked pair is at least this far apart (metres, >= 0):
  // 0 is MuJoCo's contact test, more is measured by the sound distance bound.
  double padding = 0.0;
};

// One geom pair's nearest approach, as MuJoCo reports it.
struct Contact {
  int geom1 = -1;
  int geom2 = -1;
  double dist = 0.0;               // signed distance; negative: penetration depth
  std::array<double, 3> pos{};     // midpoint between the two surfaces (world frame)
  std::array<double, 3> normal{};  // from geom1 towards geom2
};

class CollisionChecker {
 public:
  // Distance beyond which Clearance stops looking; a clearance this large is a lower bound.
  static constexpr double kDefaultMaxDistance = 1.0;
  // A pair whose distance bound is below this (metres) is also asked of MuJoCo at margin 0.
  static constexpr double kJudgeBand = 1e-3;
  // PairDistances takes a pair's covering capsules' bound as its distance when it is at least
  // this fraction of max_distance (measured: 12 % off the shared robot's MoveIt calls, the same
  // paths); below it the pair is measured.
  static constexpr double kCoverStands = 0.5;

  explicit CollisionChecker(std::shared_ptr<const Scene> scene, CheckerOptions options = {});
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  // Joint limits, then contacts: true when within limits and no pair is closer than the padding.
  bool IsValid(const JointVector& q);
  // The smallest signed distance over all checked pairs, capped at max_distance: never above
  // the true distance, and within 2e-5 m + 1e-4 of it (exact for sphere/capsule pairs). When
  // `nearest` is given it receives the closest pair (geom ids -1 if none is within max_distance).
  double Clearance(const JointVector& q, double max_distance = kDefaultMaxDistance,
                   Contact* nearest = nullptr);
  // The distance of every pair of Scene::collision_pairs() (same order), measured up to
  // max_distance; a pair beyond it gets a lower bound of at least max_distance (PairDistance).
  // A pair screened by covering capsules whose covers are at least kCoverStands * max_distance
  // apart gets their bound (sound, not measured).
  // A configuration with NaN or infinity gives NaN for every pair (and Clearance NaN).
  void PairDistances(const JointVector& q, double max_distance, std::vector<double>* out);
  // Places the geoms for q (one check); PairDistance then measures pairs there.
  void Place(const JointVector& q) { SetConfiguration(q); }
  // Pair `index` of Scene::collision_pairs() at the placed configuration: a sound lower bound on
  // its distance (MuJoCo's depth when in contact), measured when the pair's bounding spheres are
  // within `cap` of each other; otherwise the distance of the bounding spheres (also a bound,
  // and more than `cap`).
  double PairDistance(std::size_t index, double cap);
  // Every pair closer than the padding (deepest contact per pair), in pair order.
  std::vector<Contact> Contacts(const JointVector& q) { return Within(q, options_.padding); }
  // Every pair closer than `distance` (nearest contact per pair), in pair order.
  std::vector<Contact> Within(const JointVector& q, double distance);

  // How many configurations this checker has been asked about.
  std::int64_t checks() const { return checks_; }
  // How many pair distances it has computed (bounding-sphere tests not counted).
  std::int64_t distance_queries() const { return distance_queries_; }
  const Scene& scene() const { return *scene_; }
  const CheckerOptions& options() const { return options_; }
  // The checker's mjData: xpos, xmat, geom_xpos and geom_xmat of the last configuration checked
  // (other fields, xquat among them, are not kept up to date).
  const mjData* data() const {
    GeomFrames();
    return data_.get();
  }

 private:
  // Places the geoms for q: qpos, then the arm's bodies only (or mj_kinematics).
  void SetConfiguration(const JointVector& q);
  // Completes the geoms' frames of the configuration placed (placing computes their z axes
  // only: enough for sphere and capsule pairs).
  void GeomFrames() const;
  // The pair's nearest approach when it is closer than `margin`: for margin <= 0 MuJoCo's
  // contact, otherwise the sound distance bound (and MuJoCo's depth when in contact).
  bool Closest(const GeomPair& pair, double margin, Contact* out);
  // The same question, for the distance alone (`dist` may be null: yes or no only).
  bool Below(const GeomPair& pair, double margin, double* dist);
  // Below and Closest of the pair's own geometry, without its shift.
  bool BelowRaw(const GeomPair& pair, double margin, double* dist);
  bool ClosestRaw(const GeomPair& pair, double margin, Contact* out);
  // How much further a bounded pair is counted (GeomPair::least): 0 for every other pair.
  double Shift(const GeomPair& pair) const;
  // The bounding spheres are farther apart than `margin`.
  bool Beyond(const GeomPair& pair, double margin) const;
  // The pair's sound distance bound (refined up to `cap`); a GJK direction found is kept as the
  // pair's slab direction.
  double Bound(const GeomPair& pair, double cap);
  // A sound lower bound from the slab along the pair's last separating direction: the gap between
  // the two shapes' support planes, less their radii. -infinity before GJK has found a direction,
  // and for a pair without a hull or with an unbounded shape (planes, height fields).
  double SlabBound(const GeomPair& pair);
  // Keeps GJK's separating direction as the pair's slab direction.
  void KeepDirection(const GeomPair& pair, const DistanceResult& d);
  // The pair's place in Scene::collision_pairs() (`pair` is one of them).
  std::size_t IndexOf(const GeomPair& pair) const;
  // MuJoCo's narrow phase for one pair: the closest contact with dist < margin, if any.
  bool MujocoContact(const GeomPair& pair, double margin, Contact* out);
  PlacedShape Placed(int geom) const;

  std::shared_ptr<const Scene> scene_;
  CheckerOptions options_;
  DataPtr data_;
  std::int64_t checks_ = 0;
  std::int64_t distance_queries_ = 0;
  bool finite_ = true;                   // the last configuration placed is finite
  mutable bool frames_complete_ = true;  // geom_xmat whole for it (not its z axis alone)
  std::size_t last_hit_ = 0;  // the pair that failed the last check is tried first next time
  std::array<mjContact, mjMAXCONPAIR> buffer_;
  // The sphere and capsule pairs, measured four at a time (null when there are none).
  std::unique_ptr<SegmentPairs> segments_;
  std::vector<std::size_t> uncovered_;  // the pairs segments_ does not cover
  // Per pair: the last direction (geom1's frame, towards geom2) GJK separated it along, zero
  // before any; whether its shapes have bounded supports (a slab can bound it).
  std::vector<Eigen::Vector3d> slab_;
  std::vector<bool> slabbable_;
};

}  // namespace urplan
