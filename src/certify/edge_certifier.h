// Certified edges for planning: a straight joint-space segment is accepted only when every
// checked pair keeps `required` clearance everywhere on it. The proof is conservative
// advancement (as in Certifier), run from both ends with each pair advanced on its own: a pair
// whose distances at the two ends cover the whole segment (it cannot close the gap in between)
// costs nothing more, and only the pairs still uncovered are measured at the next configuration.
// The distances at segment ends (tree nodes, path waypoints) and the outcome of every segment
// are cached, so an edge from a known configuration costs the query at its new end and, near
// obstacles, a few more. Sound for the same reasons as Certifier: every distance is the checker's
// lower bound, and no point of a pair moves faster than its motion bound.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "src/certify/certifier.h"
#include "src/collision/collision_checker.h"

namespace urplan {

class EdgeCertifier {
 public:
  // `required`: the clearance every configuration must keep (metres, >= 0). `max_steps`: the
  // configurations one segment may visit between its ends before it is given up (not certified).
  EdgeCertifier(CollisionChecker& checker, double required, int max_steps = 400);

  // Certifies the segment a-b (the same answer either way round); cached.
  SegmentCertificate Certify(const JointVector& a, const JointVector& b);
  // Part of a segment certified earlier is certified too (it lies on it): records part_a-part_b
  // with the whole's certificate and returns true, or false when a-b is not known certified.
  bool Inherit(const JointVector& a, const JointVector& b, const JointVector& part_a,
               const JointVector& part_b);
  // The walk's budget (configurations between the ends) from now on.
  void set_max_steps(int max_steps) { max_steps_ = max_steps; }
  // The certificate of a segment certified (or refused) earlier, if any.
  std::optional<SegmentCertificate> Known(const JointVector& a, const JointVector& b) const;

  CollisionChecker& checker() { return checker_; }
  double required() const { return required_; }
  // Segments certified or refused by a walk (cache hits not counted).
  std::int64_t walks() const { return walks_; }

 private:
  using Key = std::array<double, kArmJoints>;
  using SegmentKey = std::array<double, 2 * kArmJoints>;
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
    std::size_t operator()(const SegmentKey& k) const;
  };
  struct Node {
    std::size_t offset = 0;  // into distances_
    bool within_limits = false;
    double min = 0.0;  // the smallest pair distance
    int closest = -1;  // its pair
  };

  // The key of segment a-b, its lexicographically smaller end first; true when that is a.
  static bool MakeKey(const JointVector& a, const JointVector& b, SegmentKey* key);
  const Node& NodeFor(const JointVector& q);
  // Tightens speed_ of the open pairs for the segment from a (placed here) by delta: see the .cc.
  void TightenSpeeds(const JointVector& a, const JointVector& abs_delta);
  SegmentCertificate Walk(const JointVector& a, const Node& na, const JointVector& b,
                          const Node& nb);

  CollisionChecker& checker_;
  double required_;
  int max_steps_;
  std::size_t pairs_;
  std::int64_t walks_ = 0;
  std::unordered_map<Key, Node, KeyHash> nodes_;
  std::vector<double> distances_;  // pairs_ per node
  std::unordered_map<SegmentKey, SegmentCertificate, KeyHash> segments_;
  // Scratch for one walk, kept to avoid allocating.
  std::vector<int> open_;
  std::vector<double> scratch_;  // a node's distances

  std::vector<double> lo_, hi_, speed_;
  // Tighter speed bounds: whether the arm's six joints are all hinges; each pair's one moving
  // geom (-1: both move, or none); the arm's geoms; scratch per geom.
  bool hinges_ = false;
  std::vector<int> moving_geom_;
  std::vector<int> arm_geoms_;
  std::vector<double> geom_speed_;
};

}  // namespace urplan
