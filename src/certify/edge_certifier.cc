#include "src/certify/edge_certifier.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace urplan {
namespace {

// A side of the walk whose binding pair would advance less than this (a fraction of the
// segment) is creeping towards a contact: the segment is given up.
constexpr double kMinStretch = 1e-7;
// A binding pair within this of the required clearance that is not moving away from it rides
// along it, and the walk would need a step per kRide / speed: the segment is given up.
constexpr double kRide = 1e-4;
// The caches are dropped when they grow past these sizes.
constexpr std::size_t kMaxCachedDistances = std::size_t{1} << 22;
constexpr std::size_t kMaxCachedSegments = std::size_t{1} << 20;

std::size_t Mix(std::size_t h, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  bits ^= bits >> 33;
  bits *= 0xff51afd7ed558ccdULL;
  bits ^= bits >> 33;
  return h ^ (bits + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
}

// The certificate of a walk from the other end, as seen from this one.
SegmentCertificate AlongAb(SegmentCertificate c, bool forward) {
  if (!forward) {
    c.s = 1.0 - c.s;
    c.min_clearance_s = 1.0 - c.min_clearance_s;
  }
  return c;
}

template <std::size_t N>
std::size_t HashOf(const std::array<double, N>& k) {
  std::size_t h = 0;
  for (const double v : k) h = Mix(h, v);
  return h;
}

}  // namespace

bool EdgeCertifier::MakeKey(const JointVector& a, const JointVector& b, SegmentKey* key) {
  const bool forward = std::lexicographical_compare(a.data(), a.data() + kArmJoints, b.data(),
                                                    b.data() + kArmJoints);
  const JointVector& first = forward ? a : b;
  const JointVector& second = forward ? b : a;
  for (int i = 0; i < kArmJoints; ++i) {
    (*key)[i] = first[i];
    (*key)[kArmJoints + i] = second[i];
  }
  return forward;
}

std::size_t EdgeCertifier::KeyHash::operator()(const Key& k) const { return HashOf(k); }
std::size_t EdgeCertifier::KeyHash::operator()(const SegmentKey& k) const { return HashOf(k); }

EdgeCertifier::EdgeCertifier(CollisionChecker& checker, double required, int max_steps)
    : checker_(checker),
      required_(required),
      max_steps_(max_steps),
      pairs_(checker.scene().collision_pairs().size()) {
  if (!(required_ >= 0.0) || !std::isfinite(required_)) {
    throw InputError("required clearance must be a finite distance >= 0 m");
  }
  lo_.resize(pairs_);
  hi_.resize(pairs_);
  const Scene& scene = checker_.scene();
  const mjModel* m = scene.query_model();
  // Hinges in chain order: each joint's body at or below the previous joint's.
  hinges_ = true;
  for (int i = 0; i < kArmJoints; ++i) {
    const int j = scene.joint_ids()[i];
    hinges_ = hinges_ && m->jnt_type[j] == mjJNT_HINGE;
    if (i == 0) continue;
    const int above = m->jnt_bodyid[scene.joint_ids()[i - 1]];
    int b = m->jnt_bodyid[j];
    while (b > 0 && b != above) b = m->body_parentid[b];
    hinges_ = hinges_ && b == above;
  }
  geom_speed_.assign(m->ngeom, 0.0);
  for (int g = 0; g < m->ngeom; ++g) {
    if (scene.geom_role(g) == GeomRole::kArm) arm_geoms_.push_back(g);
  }
  for (const GeomPair& pair : scene.collision_pairs()) {
    const bool arm1 = scene.geom_role(pair.geom1) == GeomRole::kArm;
    const bool arm2 = scene.geom_role(pair.geom2) == GeomRole::kArm;
    moving_geom_.push_back(arm1 == arm2 ? -1 : arm1 ? pair.geom1 : pair.geom2);
  }
  speed_.resize(pairs_);
  open_.reserve(pairs_);
}

const EdgeCertifier::Node& EdgeCertifier::NodeFor(const JointVector& q) {
  Key key;
  for (int i = 0; i < kArmJoints; ++i) key[i] = q[i];
  auto [it, added] = nodes_.try_emplace(key);
  Node& node = it->second;
  if (!added) return node;
  node.offset = distances_.size();
  node.within_limits = checker_.scene().WithinLimits(q);
  node.min = std::numeric_limits<double>::infinity();
  distances_.resize(distances_.size() + pairs_, 0.0);
  if (!node.within_limits) return node;
  // Every pair at once (the checker measures sphere and capsule pairs several at a time).
  checker_.PairDistances(q, required_ + kMeasureBeyond, &scratch_);
  double* d = distances_.data() + node.offset;
  for (std::size_t p = 0; p < pairs_; ++p) {
    d[p] = scratch_[p];
    // A NaN distance becomes the minimum and refuses every segment from here.
    if (!(d[p] >= node.min)) {
      node.min = d[p];
      node.closest = static_cast<int>(p);
    }
  }
  return node;
}

std::optional<SegmentCertificate> EdgeCertifier::Known(const JointVector& a,
                                                       const JointVector& b) const {
  SegmentKey key;
  const bool forward = MakeKey(a, b, &key);
  const auto it = segments_.find(key);
  if (it == segments_.end()) return std::nullopt;
  return AlongAb(it->second, forward);
}

bool EdgeCertifier::Inherit(const JointVector& a, const JointVector& b, const JointVector& part_a,
                            const JointVector& part_b) {
  const std::optional<SegmentCertificate> whole = Known(a, b);
  if (!whole || !whole->certified) return false;
  SegmentKey key;
  MakeKey(part_a, part_b, &key);
  SegmentCertificate part = *whole;
  part.checks = 0;
  part.min_clearance_s = 0.0;  // somewhere on the part: the whole's figure
  segments_.emplace(key, part);
  return true;
}

SegmentCertificate EdgeCertifier::Certify(const JointVector& a, const JointVector& b) {
  // The walk runs from the lexicographically smaller end, so the answer does not depend on the
  // order the caller gives; it is stored as it ran and reported along a -> b.
  SegmentKey key;
  const bool forward = MakeKey(a, b, &key);
  const JointVector& first = forward ? a : b;
  const JointVector& second = forward ? b : a;
  if (const auto it = segments_.find(key); it != segments_.end())
    return AlongAb(it->second, forward);
  if (distances_.size() + 2 * pairs_ > kMaxCachedDistances) {
    nodes_.clear();
    distances_.clear();
  }
  if (segments_.size() >= kMaxCachedSegments) segments_.clear();
  const Node& n1 = NodeFor(first);
  const Node& n2 = NodeFor(second);
  const SegmentCertificate c = Walk(first, n1, second, n2);
  segments_.emplace(key, c);
  return AlongAb(c, forward);
}

// The scene's motion bound (GeomPair::motion_weight) holds for every configuration: it chains
// joint-anchor distances. On one segment a moving geom's points move slower: joint i turns a
// point x at |dq_i| times its distance from joint i's axis, and along the segment that distance
// changes only by the motion of the joints after i (those before move x and the axis together),
// which moves x by at most geom_reach[k] |dq_k| each. So, from a's placement, with c the geom's
// centre and r its bounding radius:
//   speed <= sum_i |dq_i| min(geom_reach[i], dist(c, axis_i) + r + sum_{k>i} geom_reach[k] |dq_k|).
// Pairs of two moving geoms keep the scene's bound.
void EdgeCertifier::TightenSpeeds(const JointVector& a, const JointVector& abs_delta) {
  const Scene& scene = checker_.scene();
  const mjModel* m = scene.query_model();
  checker_.Place(a);
  const mjData* d = checker_.data();
  Eigen::Vector3d anchors[kArmJoints], axes[kArmJoints];
  // Each joint's axis as MuJoCo places it (xanchor, xaxis: the body's frame after its earlier
  // joints), not from the body's final frame, which a later joint on the same body has turned.
  for (int i = 0; i < kArmJoints; ++i) {
    const int j = scene.joint_ids()[i];
    anchors[i] = Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * j);
    axes[i] = Eigen::Map<const Eigen::Vector3d>(d->xaxis + 3 * j).normalized();
  }
  for (const int g : arm_geoms_) {
    const JointVector& reach = scene.geom_reach(g);
    const Eigen::Map<const Eigen::Vector3d> centre(d->geom_xpos + 3 * g);
    double speed = 0.0, inner = 0.0;  // inner: sum over k > i of reach[k] |dq_k|
    for (int i = kArmJoints - 1; i >= 0; --i) {
      if (reach[i] > 0) {
        const double axis_distance = (centre - anchors[i]).cross(axes[i]).norm();
        speed += abs_delta[i] * std::min(reach[i], axis_distance + m->geom_rbound[g] + inner);
        inner += reach[i] * abs_delta[i];
      }
    }
    // Rounding: a little more than computed.
    geom_speed_[g] = speed * (1.0 + 1e-9) + 1e-12;
  }
  for (const int p : open_) {
    if (moving_geom_[p] >= 0) speed_[p] = std::min(speed_[p], geom_speed_[moving_geom_[p]]);
  }
}

SegmentCertificate EdgeCertifier::Walk(const JointVector& a, const Node& na, const JointVector& b,
                                       const Node& nb) {
  ++walks_;
  const auto& pairs = checker_.scene().collision_pairs();
  SegmentCertificate out;
  out.failure = SegmentCertificate::Failure::kTooClose;
  auto closest = [&](double d, std::size_t p, double s) {
    if (!(d >= out.min_clearance)) {
      out.min_clearance = d;
      out.min_clearance_s = s;
      out.geom1 = pairs[p].geom1;
      out.geom2 = pairs[p].geom2;
    }
  };
  // Pair p closer than required at s: the segment is refused there (failure kTooClose).
  auto too_close = [&](double d, std::size_t p, double s) {
    out.s = s;
    out.min_clearance = std::numeric_limits<double>::infinity();
    closest(d, p, s);
    return out;
  };
  out.min_clearance = std::numeric_limits<double>::infinity();
  // The ends themselves.
  for (const auto& [node, s] : {std::pair<const Node*, double>{&na, 0.0}, {&nb, 1.0}}) {
    if (!node->within_limits) {
      out.s = s;
      return out;
    }
    if (node->closest >= 0) closest(node->min, node->closest, s);
    if (!(node->min >= required_)) {
      out.s = s;
      return out;
    }
  }
  const double* da = distances_.data() + na.offset;
  const double* db = distances_.data() + nb.offset;
  const JointVector delta = b - a, abs_delta = delta.cwiseAbs();
  // Each pair is proven clear on [0, lo] and [hi, 1]; it is covered when lo >= hi.
  open_.clear();
  for (std::size_t p = 0; p < pairs_; ++p) {
    const double speed = pairs[p].motion_weight.dot(abs_delta);
    if (!(speed > 0.0)) continue;  // no joint that moves changes this pair's distance
    speed_[p] = speed;
    lo_[p] = (da[p] - required_) / speed;
    hi_[p] = 1.0 - (db[p] - required_) / speed;
    if (lo_[p] < hi_[p]) open_.push_back(static_cast<int>(p));
  }
  out.checks = 0;
  if (!open_.empty() && hinges_) {
    TightenSpeeds(a, abs_delta);
    ++out.checks;
    std::size_t keep = 0;
    for (const int p : open_) {
      lo_[p] = (da[p] - required_) / speed_[p];
      hi_[p] = 1.0 - (db[p] - required_) / speed_[p];
      if (lo_[p] < hi_[p]) open_[keep++] = p;
    }
    open_.resize(keep);
  }
  bool front = true;
  // Per side: the last binding pair measured and its distance.
  struct Side {
    int pair = -1;
    double d = 0.0;
  } sides[2];
  while (!open_.empty()) {
    if (out.checks >= max_steps_) {
      out.failure = SegmentCertificate::Failure::kStalled;
      return out;
    }
    // The first point of the segment some open pair has not been proven clear at, from the
    // front or (every other step) from the back.
    double s = front ? 1.0 : 0.0;
    for (const int p : open_) s = front ? std::min(s, lo_[p]) : std::max(s, hi_[p]);
    checker_.Place(a + s * delta);
    ++out.checks;
    // The binding pairs (proven up to s, no further) are measured first; they say where the next
    // step can go at best, and the other open pairs are measured only when their proof ends
    // before that (measured later, nearer the end of its proof, a pair's distance proves more).
    double next = front ? 1.0 : 0.0;
    for (int pass = 0; pass < 2; ++pass) {
      for (const int p : open_) {
        const bool binding = front ? lo_[p] <= s : hi_[p] >= s;
        if (pass == 0 ? !binding : (binding || (front ? lo_[p] >= next : hi_[p] <= next))) {
          continue;
        }
        const double d = checker_.PairDistance(p, required_ + kMeasureBeyond);
        closest(d, p, s);
        // NaN never certifies, binding or not.
        if (!(d >= required_)) return too_close(d, p, s);
        const double reach = (d - required_) / speed_[p];
        if (binding) {
          if (reach < kMinStretch) {
            out.s = s;
            out.failure = SegmentCertificate::Failure::kStalled;
            return out;
          }
          // Riding along the required clearance: given up (kRide).
          Side& side = sides[front ? 0 : 1];
          if (side.pair == p && d <= side.d && d - required_ < kRide) {
            out.s = s;
            out.failure = SegmentCertificate::Failure::kStalled;
            return out;
          }
          side.pair = p;
          side.d = d;
        }
        // Within a stretch already proven (not binding) the distance only extends the proof.
        if (reach > 0.0) {
          if (front) {
            lo_[p] = std::max(lo_[p], s + reach);
            if (binding) next = std::min(next, lo_[p]);
          } else {
            hi_[p] = std::min(hi_[p], s - reach);
            if (binding) next = std::max(next, hi_[p]);
          }
        }
      }
    }
    std::size_t keep = 0;
    for (const int p : open_) {
      if (lo_[p] < hi_[p]) open_[keep++] = p;
    }
    open_.resize(keep);
    front = !front;
  }
  out.certified = true;
  out.failure = SegmentCertificate::Failure::kNone;
  out.s = 1.0;
  return out;
}

}  // namespace urplan
