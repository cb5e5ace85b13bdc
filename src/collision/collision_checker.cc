#include "src/collision/collision_checker.h"

#include <algorithm>
#include <cmath>

namespace urplan {

CollisionChecker::CollisionChecker(std::shared_ptr<const Scene> scene, CheckerOptions options)
    : scene_(std::move(scene)), options_(options) {
  if (!(options_.padding >= 0.0) || !std::isfinite(options_.padding)) {
    throw InputError("collision padding must be a finite distance >= 0 m");
  }
  data_ = MakeData(scene_->query_model());
  // The bodies the arm does not move keep these poses for good.
  mj_kinematics(scene_->query_model(), data_.get());
  segments_ = std::make_unique<SegmentPairs>(*scene_, data_.get());
  if (segments_->empty()) segments_.reset();
  const auto& pairs = scene_->collision_pairs();
  slab_.assign(pairs.size(), Eigen::Vector3d::Zero());
  slabbable_.assign(pairs.size(), false);
  auto bounded = [](CoreKind k) {
    return k != CoreKind::kPlane && k != CoreKind::kHField && k != CoreKind::kNone;
  };
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!segments_ || !segments_->covers(i)) uncovered_.push_back(i);
    const CoreKind k1 = scene_->geom_shape(pairs[i].geom1).core;
    const CoreKind k2 = scene_->geom_shape(pairs[i].geom2).core;
    // Worth it where a support costs less than MuJoCo's narrow phase: a hull on either side.
    slabbable_[i] = bounded(k1) && bounded(k2) && (k1 == CoreKind::kHull || k2 == CoreKind::kHull);
  }
}

std::size_t CollisionChecker::IndexOf(const GeomPair& pair) const {
  return static_cast<std::size_t>(&pair - scene_->collision_pairs().data());
}

void CollisionChecker::KeepDirection(const GeomPair& pair, const DistanceResult& d) {
  const std::size_t i = IndexOf(pair);
  // In geom1's frame: a pair that one joint turns (a link and the next but one) keeps the
  // direction that separates it from one configuration to the next.
  if (slabbable_[i] && !d.normal.isZero()) slab_[i] = Placed(pair.geom1).rot.transpose() * d.normal;
}

double CollisionChecker::SlabBound(const GeomPair& pair) {
  const std::size_t i = IndexOf(pair);
  if (!slabbable_[i]) return -std::numeric_limits<double>::infinity();
  // Only along a direction GJK found: the centres' line seldom separates a pair whose bounding
  // spheres overlap, and a hull's support is a pass over its vertices.
  const double length = slab_[i].norm();
  if (!(length > 0)) return -std::numeric_limits<double>::infinity();  // none found yet
  const PlacedShape a = Placed(pair.geom1), b = Placed(pair.geom2);
  const Eigen::Vector3d n = a.rot * (slab_[i] / length);
  // A lies below the plane n.x = n.CoreSupport(a, n) (+ its radius), B above n.x =
  // n.CoreSupport(b, -n) (- its radius): the slab between them is the bound (geom_distance.h).
  return n.dot(CoreSupport(b, -n)) - n.dot(CoreSupport(a, n)) - a.shape->radius - b.shape->radius -
         kBoundRoundingSlack;
}

void CollisionChecker::SetConfiguration(const JointVector& q) {
  ++checks_;
  finite_ = q.allFinite();
  scene_->SetArmQpos(q, data_->qpos);
  const ArmKinematics& arm = scene_->arm_kinematics();
  if (arm.supported()) {
    // Geoms' z axes only: the rest of their frames when a query needs them (GeomFrames).
    arm.Update(scene_->query_model(), data_.get(), false);
    frames_complete_ = false;
  } else {
    mj_kinematics(scene_->query_model(), data_.get());
    frames_complete_ = true;
  }
}

void CollisionChecker::GeomFrames() const {
  if (frames_complete_) return;
  scene_->arm_kinematics().CompleteGeomFrames(data_.get());
  frames_complete_ = true;
}

bool CollisionChecker::MujocoContact(const GeomPair& pair, double margin, Contact* out) {
  GeomFrames();
  const mjModel* m = scene_->query_model();
  // MuJoCo's functions look for contacts closer than a non-negative margin; the filter below
  // applies the margin asked for, which may be negative once a penetration has been found.
  const int n =
      pair.collide(m, data_.get(), buffer_.data(), pair.geom1, pair.geom2, std::max(margin, 0.0));
  int best = -1;
  for (int i = 0; i < n; ++i) {
    if (buffer_[i].dist < margin && (best < 0 || buffer_[i].dist < buffer_[best].dist)) best = i;
  }
  if (best < 0) return false;
  if (out) {
    const mjContact& c = buffer_[best];
    out->geom1 = pair.geom1;
    out->geom2 = pair.geom2;
    out->dist = c.dist;
    for (int k = 0; k < 3; ++k) {
      out->pos[k] = c.pos[k];
      out->normal[k] = c.frame[k];
    }
  }
  return true;
}

PlacedShape CollisionChecker::Placed(int geom) const {
  GeomFrames();
  PlacedShape s;
  s.shape = &scene_->geom_shape(geom);
  s.pos = Eigen::Map<const Eigen::Vector3d>(data_->geom_xpos + 3 * geom);
  s.rot =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->geom_xmat + 9 * geom);
  return s;
}

bool CollisionChecker::Beyond(const GeomPair& pair, double margin) const {
  if (pair.rbound <= 0) return false;
  const mjtNum* p1 = data_->geom_xpos + 3 * pair.geom1;
  const mjtNum* p2 = data_->geom_xpos + 3 * pair.geom2;
  const double dx = p1[0] - p2[0], dy = p1[1] - p2[1], dz = p1[2] - p2[2];
  const double reach = pair.rbound + margin;
  return dx * dx + dy * dy + dz * dz > reach * reach;
}

double CollisionChecker::Bound(const GeomPair& pair, double cap) {
  ++distance_queries_;
  const GeomShape& s1 = scene_->geom_shape(pair.geom1);
  const GeomShape& s2 = scene_->geom_shape(pair.geom2);
  if (IsSegmentLike(s1.core) && IsSegmentLike(s2.core)) {
    return SegmentPairBound(s1, data_->geom_xpos + 3 * pair.geom1,
                            data_->geom_xmat + 9 * pair.geom1, s2,
                            data_->geom_xpos + 3 * pair.geom2, data_->geom_xmat + 9 * pair.geom2);
  }
  const DistanceResult d = ShapeDistance(Placed(pair.geom1), Placed(pair.geom2), cap);
  KeepDirection(pair, d);
  return d.lower;
}

bool CollisionChecker::BelowRaw(const GeomPair& pair, double margin, double* dist) {
  if (Beyond(pair, margin)) return false;
  // A slab at least the margin wide, and wide enough that MuJoCo would not be asked: clear.
  if (SlabBound(pair) >= std::max(margin, kJudgeBand)) return false;
  Contact contact;
  // Contact itself (margin 0, or a depth below an earlier one): MuJoCo's narrow phase decides,
  // unless urplan's bound finds the pair clear of the band (and keeps the direction it found).
  if (margin <= 0.0) {
    if (slabbable_[IndexOf(pair)] && Bound(pair, kJudgeBand) >= kJudgeBand) return false;
    if (!MujocoContact(pair, margin, &contact)) return false;
    if (dist) *dist = contact.dist;
    return true;
  }
  // A distance: urplan's sound lower bound (src/core/geom_distance.h), not MuJoCo's contact at
  // a margin. Within kJudgeBand of contact MuJoCo decides as well, and its depth is kept.
  double lower = Bound(pair, margin);
  // Closer than the margin: yes whatever MuJoCo says; it is asked only for a depth wanted.
  if (lower < margin && !dist) return true;
  if (lower < kJudgeBand && MujocoContact(pair, 0.0, &contact))
    lower = std::min(lower, contact.dist);
  if (lower >= margin) return false;
  if (dist) *dist = lower;
  return true;
}

bool CollisionChecker::ClosestRaw(const GeomPair& pair, double margin, Contact* out) {
  if (Beyond(pair, margin)) return false;
  if (SlabBound(pair) >= std::max(margin, kJudgeBand)) return false;
  if (margin <= 0.0) return MujocoContact(pair, margin, out);
  ++distance_queries_;
  const DistanceResult d = ShapeDistance(Placed(pair.geom1), Placed(pair.geom2), margin);
  KeepDirection(pair, d);
  Contact contact;
  if (d.lower < kJudgeBand && MujocoContact(pair, 0.0, &contact) && contact.dist < d.lower) {
    *out = contact;
    return true;
  }
  if (d.lower >= margin) return false;
  out->geom1 = pair.geom1;
  out->geom2 = pair.geom2;
  out->dist = d.lower;
  for (int k = 0; k < 3; ++k) {
    out->pos[k] = 0.5 * (d.p1[k] + d.p2[k]);
    out->normal[k] = d.normal[k];
  }
  return true;
}

// A bounded pair (GeomPair::least below the padding) is measured as that much further: asked
// whether it is below `margin`, it is asked of its own geometry at margin - shift.
double CollisionChecker::Shift(const GeomPair& pair) const {
  return pair.least < options_.padding ? options_.padding - pair.least : 0.0;
}

bool CollisionChecker::Below(const GeomPair& pair, double margin, double* dist) {
  const double shift = Shift(pair);
  if (shift == 0.0) return BelowRaw(pair, margin, dist);
  if (!BelowRaw(pair, margin - shift, dist)) return false;
  if (dist) *dist += shift;
  return true;
}

bool CollisionChecker::Closest(const GeomPair& pair, double margin, Contact* out) {
  const double shift = Shift(pair);
  if (shift == 0.0) return ClosestRaw(pair, margin, out);
  if (!ClosestRaw(pair, margin - shift, out)) return false;
  out->dist += shift;
  return true;
}

bool CollisionChecker::IsValid(const JointVector& q) {
  if (!scene_->WithinLimits(q)) {
    ++checks_;
    return false;
  }
  SetConfiguration(q);
  const auto& pairs = scene_->collision_pairs();
  if (pairs.empty()) return true;
  if (Below(pairs[last_hit_], options_.padding, nullptr)) return false;
  auto hit = [&](std::size_t i) {
    if (i == last_hit_ || !Below(pairs[i], options_.padding, nullptr)) return false;
    last_hit_ = i;
    return true;
  };
  if (segments_) {
    // A sphere or capsule pair whose bound clears both the padding and the band where MuJoCo
    // judges contact is clear; the others are asked as before.
    const double clear = std::max(options_.padding, kJudgeBand);
    segments_->Compute(data_.get(), clear, false);
    distance_queries_ += static_cast<std::int64_t>(segments_->measured());
    for (const std::size_t k : segments_->below()) {
      if (hit(static_cast<std::size_t>(segments_->slot_pair(k)))) return false;
    }
  }
  for (const std::size_t i : uncovered_) {
    if (hit(i)) return false;
  }
  return true;
}

double CollisionChecker::Clearance(const JointVector& q, double max_distance, Contact* nearest) {
  SetConfiguration(q);
  if (!finite_) return std::numeric_limits<double>::quiet_NaN();
  double best = max_distance;
  Contact contact;
  if (nearest) *nearest = Contact{};
  for (const GeomPair& pair : scene_->collision_pairs()) {
    // Each pair is asked only for contacts closer than the best so far.
    if (Closest(pair, best, &contact)) {
      best = contact.dist;
      if (nearest) *nearest = contact;
    }
  }
  return best;
}

double CollisionChecker::PairDistance(std::size_t index, double cap) {
  // A configuration that is not a number has no distances: NaN, which no certificate takes.
  if (!finite_) return std::numeric_limits<double>::quiet_NaN();
  const GeomPair& pair = scene_->collision_pairs()[index];
  if (const double shift = Shift(pair); shift > 0.0) {
    double d = cap - shift;
    return (BelowRaw(pair, cap - shift, &d) ? d : cap - shift) + shift;
  }
  if (pair.rbound > 0) {
    // Each geom lies inside its bounding sphere, so the spheres' distance is a bound too.
    const mjtNum* p1 = data_->geom_xpos + 3 * pair.geom1;
    const mjtNum* p2 = data_->geom_xpos + 3 * pair.geom2;
    const double dx = p1[0] - p2[0], dy = p1[1] - p2[1], dz = p1[2] - p2[2];
    const double centres = dx * dx + dy * dy + dz * dz, reach = pair.rbound + cap;
    if (centres > reach * reach) return std::sqrt(centres) - pair.rbound - 1e-9;
  }
  double d = cap;
  return Below(pair, cap, &d) ? d : cap;
}

void CollisionChecker::PairDistances(const JointVector& q, double max_distance,
                                     std::vector<double>* out) {
  SetConfiguration(q);
  const std::size_t n = scene_->collision_pairs().size();
  out->resize(n);
  if (!segments_ || !finite_) {
    for (std::size_t i = 0; i < n; ++i) (*out)[i] = PairDistance(i, max_distance);
    return;
  }
  segments_->Compute(data_.get(), max_distance);
  distance_queries_ += static_cast<std::int64_t>(segments_->measured());
  for (std::size_t k = 0; k < segments_->slots(); ++k) {
    const int i = segments_->slot_pair(k);
    if (i < 0) continue;
    // Within the band where MuJoCo judges contact, its depth may be below the bound. A cover's
    // bound is looser than the pair's: it stands where it reaches half of max_distance (a pair
    // that far gives a certifier's walk a long stride either way), else the pair is measured.
    const double bound = segments_->slot_bound(k);
    const double enough = segments_->slot_exact(k) ? kJudgeBand : kCoverStands * max_distance;
    (*out)[i] = bound >= enough ? bound : PairDistance(i, max_distance);
  }
  for (const std::size_t i : uncovered_) (*out)[i] = PairDistance(i, max_distance);
}

std::vector<Contact> CollisionChecker::Within(const JointVector& q, double distance) {
  SetConfiguration(q);
  std::vector<Contact> out;
  Contact contact;
  for (const GeomPair& pair : scene_->collision_pairs()) {
    if (Closest(pair, distance, &contact)) out.push_back(contact);
  }
  return out;
}

}  // namespace urplan
