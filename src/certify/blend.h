// Certifies a blended corner (movej with r > 0). What urplan assumes of the controller (UR's
// manuals: a MoveJ blend starts when the TCP comes within r of the waypoint's TCP position, ends
// when it leaves that sphere, is a smooth joint-space mix of the incoming and outgoing moves and
// never overlaps a neighbouring blend): every configuration of the blend lies in the triangle
// (enter, corner, exit), where enter and exit are the farthest points of the two whole segments
// whose TCP can be within r. A corner whose neighbouring waypoint lies inside its sphere is
// refused (kTooLarge), and Verify refuses neighbouring corners whose regions share a segment
// (the first one's exit beyond the next one's enter). The triangle is certified like a segment:
// from a vertex, each pair's distance minus its motion bound over the triangle's extent must stay
// above the required clearance; otherwise it is split in four, down to a fixed depth. A triangle
// that cannot be certified is searched on a grid for the contact that explains why.
#pragma once

#include <cstdint>

#include "src/collision/collision_checker.h"
#include "src/kinematics/kinematics.h"

namespace urplan {

struct BlendCertificate {
  bool certified = false;
  enum class Failure {
    kNone,
    kTooClose,  // a configuration of the blend region is closer than required (or in contact)
    kStalled,   // the clearance is too close to the requirement to certify at the depth limit
    kTooLarge,  // a neighbouring waypoint's TCP lies inside the blend sphere
  } failure = Failure::kNone;
  double enter = 0.0;          // fraction of the incoming segment, back from the corner (a bound)
  double exit = 0.0;           // fraction of the outgoing segment, on from the corner (a bound)
  double min_clearance = 0.0;  // smallest pair distance at the configurations visited
  int geom1 = -1, geom2 = -1;  // the closest pair
  std::int64_t checks = 0;
};

class BlendCertifier {
 public:
  BlendCertifier(CollisionChecker& checker, Kinematics& kinematics, double required);

  // The corner at `corner` between the segments from `previous` and to `next`, radius r > 0 m.
  BlendCertificate Certify(const JointVector& previous, const JointVector& corner,
                           const JointVector& next, double r);

 private:
  // The largest fraction u in [0, 1] of the segment corner -> toward whose TCP can be within r
  // of the corner's TCP (or more: a conservative bound); 1 when `toward`'s TCP is within r.
  double Extent(const JointVector& corner, const JointVector& toward, double r,
                BlendCertificate* out);
  // After a stall: looks for a configuration of the triangle closer than required (kTooClose).
  void Probe(const JointVector& a, const JointVector& b, const JointVector& c,
             BlendCertificate* out);
  bool Triangle(const JointVector& a, const JointVector& b, const JointVector& c, int depth,
                BlendCertificate* out);

  CollisionChecker& checker_;
  Kinematics& kinematics_;
  double required_;
  JointVector tcp_reach_;
  std::vector<double> distances_;
};

}  // namespace urplan
