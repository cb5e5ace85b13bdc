#include "src/certify/blend.h"

#include <algorithm>
#include <limits>

#include "src/certify/certifier.h"

namespace urplan {
namespace {

constexpr int kMaxDepth = 10;  // triangle splits (4^10 pieces at most)
constexpr std::int64_t kMaxChecks = 200000;
constexpr double kMinStep = 1e-6;  // the sphere walk stops when a step gets this small
constexpr int kProbeGrid = 32;     // an uncertified triangle is searched on this grid for a contact

}  // namespace

BlendCertifier::BlendCertifier(CollisionChecker& checker, Kinematics& kinematics, double required)
    : checker_(checker),
      kinematics_(kinematics),
      required_(required),
      tcp_reach_(checker.scene().tcp_reach()) {
  checker.scene().tcp();  // throws when there is no TCP
}

double BlendCertifier::Extent(const JointVector& corner, const JointVector& toward, double r,
                              BlendCertificate* out) {
  const JointVector delta = toward - corner;
  // Over a change du of the fraction, the TCP moves at most lipschitz * du.
  const double lipschitz = tcp_reach_.dot(delta.cwiseAbs());
  const Eigen::Vector3d centre = kinematics_.TcpPose(corner).pos;
  auto distance = [&](double u) {
    ++out->checks;
    return (kinematics_.TcpPose(corner + u * delta).pos - centre).norm();
  };
  // Walk in from the far waypoint over the whole segment (the TCP's path is no straight line: a
  // long pan can bring it back near the corner): every fraction passed over is proven outside
  // the sphere, so the walk stops at or beyond the farthest point the TCP can be within r.
  double u = 1.0;
  double d = distance(u);
  if (!(d > r)) return 1.0;  // the neighbouring waypoint itself is inside the sphere
  while (lipschitz > 0) {
    const double step = (d - r) / lipschitz;
    if (step < kMinStep || u - step <= 0) break;
    u -= step;
    d = distance(u);
  }
  return lipschitz > 0 ? u : 0.0;
}

bool BlendCertifier::Triangle(const JointVector& a, const JointVector& b, const JointVector& c,
                              int depth, BlendCertificate* out) {
  const auto& pairs = checker_.scene().collision_pairs();
  checker_.PairDistances(a, required_ + kMeasureBeyond, &distances_);
  ++out->checks;
  // Every point of the triangle is within this of a, joint by joint (the triangle is convex).
  const JointVector extent = (b - a).cwiseAbs().cwiseMax((c - a).cwiseAbs());
  bool enough = true;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const double d = distances_[p];
    if (d < out->min_clearance) {
      out->min_clearance = d;
      out->geom1 = pairs[p].geom1;
      out->geom2 = pairs[p].geom2;
    }
    if (!(d >= required_)) {  // NaN never certifies
      out->failure = BlendCertificate::Failure::kTooClose;
      return false;
    }
    if (d - required_ <= pairs[p].motion_weight.dot(extent)) enough = false;
  }
  if (enough) return true;
  if (depth >= kMaxDepth || out->checks > kMaxChecks) {
    out->failure = BlendCertificate::Failure::kStalled;
    return false;
  }
  const JointVector ab = (a + b) / 2, bc = (b + c) / 2, ca = (c + a) / 2;
  return Triangle(a, ab, ca, depth + 1, out) && Triangle(ab, b, bc, depth + 1, out) &&
         Triangle(ca, bc, c, depth + 1, out) && Triangle(ab, bc, ca, depth + 1, out);
}

void BlendCertifier::Probe(const JointVector& a, const JointVector& b, const JointVector& c,
                           BlendCertificate* out) {
  const auto& pairs = checker_.scene().collision_pairs();
  for (int i = 0; i <= kProbeGrid; ++i) {
    for (int j = 0; i + j <= kProbeGrid; ++j) {
      const JointVector q = a + (static_cast<double>(i) / kProbeGrid) * (b - a) +
                            (static_cast<double>(j) / kProbeGrid) * (c - a);
      checker_.PairDistances(q, required_ + kMeasureBeyond, &distances_);
      ++out->checks;
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        if (distances_[p] < required_ && distances_[p] < out->min_clearance) {
          out->failure = BlendCertificate::Failure::kTooClose;
          out->min_clearance = distances_[p];
          out->geom1 = pairs[p].geom1;
          out->geom2 = pairs[p].geom2;
        }
      }
    }
  }
}

BlendCertificate BlendCertifier::Certify(const JointVector& previous, const JointVector& corner,
                                         const JointVector& next, double r) {
  BlendCertificate out;
  out.min_clearance = std::numeric_limits<double>::infinity();
  out.enter = Extent(corner, previous, r, &out);
  out.exit = Extent(corner, next, r, &out);
  if (out.enter >= 1.0 || out.exit >= 1.0) {
    out.failure = BlendCertificate::Failure::kTooLarge;
    return out;
  }
  const JointVector enter = corner + out.enter * (previous - corner);
  const JointVector exit = corner + out.exit * (next - corner);
  out.certified = Triangle(corner, enter, exit, 0, &out);
  if (out.failure == BlendCertificate::Failure::kStalled) Probe(corner, enter, exit, &out);
  return out;
}

}  // namespace urplan
