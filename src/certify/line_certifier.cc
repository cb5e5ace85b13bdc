#include "src/certify/line_certifier.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace urplan {
namespace {

// Relative and absolute slack on every computed bound: the Jacobian comes from central
// differences (error ~1e-10 of its entries) and the joints from the closed form (~1e-12 rad).
constexpr double kRelativeSlack = 1e-6;
constexpr double kAbsoluteSlack = 1e-9;
// The shortest piece, in s, before a piece that will not meet the bounds is refused.
constexpr double kShortestPiece = 1e-9;

std::string Where(double s, double length) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "at s = %.4f (%.1f mm along it): ", s, s * length * 1e3);
  return buf;
}

std::string Num(double x, const char* format = "%.4g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

// The bounds of one piece (see the header).
struct PieceBounds {
  bool tube = false;         // the tube argument holds
  double sigma_lo = 0.0;     // smallest singular value over the ball
  double deviation = 0.0;    // joints, 2-norm
  double slope_bound = 0.0;  // the largest joint's |q_j'| over the piece
};

PieceBounds Bound(const InverseKinematics& ik, const Eigen::Matrix<double, 6, 1>& twist,
                  double lipschitz, double sa, const JointVector& qa, double sb,
                  const JointVector& qb) {
  PieceBounds out;
  const double h = sb - sa;
  const JointVector dq = qb - qa;
  const JointVector slope = dq / h;
  const Eigen::Matrix<double, 6, kArmJoints> ja = FrameJacobian(ik, qa);
  const JointVector qpa = ja.fullPivLu().solve(twist);
  const double sigma_m = SmallestSingularValue(ik, 0.5 * (qa + qb)) * (1 - kRelativeSlack);
  const double v = twist.norm();
  const double chord = dq.norm();
  for (const double fraction : {0.25, 1.0}) {
    const double r = std::max(fraction * chord, 1e-12);
    const double radius = 0.5 * chord + r;
    const double sigma_lo = sigma_m - lipschitz * radius - kAbsoluteSlack;
    out.sigma_lo = sigma_lo;
    if (sigma_lo <= 0) return out;
    const double osc =
        lipschitz * v * 2 * radius / (sigma_lo * sigma_lo) * (1 + kRelativeSlack) + kAbsoluteSlack;
    if (h * (osc + (qpa - slope).norm()) < r) {
      out.tube = true;
      out.deviation = 0.5 * h * osc;
      out.slope_bound = qpa.cwiseAbs().maxCoeff() + osc;  // per joint: |q_j'| <= |q_j'(a)| + osc
      return out;
    }
  }
  return out;
}

}  // namespace

double JacobianLipschitz(const Scene& scene) {
  const JointVector& rho = scene.tcp_reach();
  double sum = 0.0;
  for (int j = 0; j < kArmJoints; ++j) {
    for (int i = 0; i < kArmJoints; ++i) {
      // d(column i)/d(q_j): for j < i the axis turns (|dz_i| <= 1) and so does the lever
      // (|d(p - o_i)| <= rho_i); for j >= i only the point moves (<= rho_j).
      const double c = j < i ? 4 * rho[i] * rho[i] + 1 : rho[j] * rho[j];
      sum += c;
    }
  }
  return std::sqrt(sum);
}

LineCertificate CertifyLine(CollisionChecker& checker, const InverseKinematics& ik,
                            const Pose& from, const Pose& to, const LinePath& line,
                            const LineCertifyOptions& o) {
  LineCertificate out;
  const Scene& scene = checker.scene();
  auto refuse = [&](double s, const std::string& why) {
    out.certified = false;
    out.refused_s = s;
    out.refusal = Where(s, line.length) + why;
    return out;
  };
  if (!line.ok || line.s.size() < 2) {
    out.refusal = line.ok ? "the line has no samples" : line.refusal;
    out.refused_s = line.refused_s;
    return out;
  }
  const Eigen::Matrix<double, 6, 1> twist = LineTwist(from, to);
  const double lipschitz = JacobianLipschitz(scene);
  double weight = 0.0;  // W: the largest |motion_weight| (2-norm) over the pairs
  for (const GeomPair& pair : scene.collision_pairs()) {
    weight = std::max(weight, pair.motion_weight.norm());
  }
  // s per second at the tool speed (a pure rotation turns at tool_speed rad/s).
  const double travel = line.length > 0 ? line.length : twist.tail<3>().norm();
  const double rate = o.tool_speed / travel;

  out.min_clearance = std::numeric_limits<double>::infinity();
  out.min_singular_value = std::numeric_limits<double>::infinity();
  out.s.push_back(line.s[0]);
  out.q.push_back(line.q[0]);
  int pieces = 0;
  // Pieces still to prove, the next one last: (s_b, q_b) ends; the start is out's last.
  std::vector<std::pair<double, JointVector>> ends;
  for (std::size_t i = line.s.size() - 1; i >= 1; --i) ends.emplace_back(line.s[i], line.q[i]);
  while (!ends.empty()) {
    const double sa = out.s.back();
    const JointVector qa = out.q.back();
    const double sb = ends.back().first;
    const JointVector qb = ends.back().second;
    const double h = sb - sa;
    const bool can_split =
        h > 2 * kShortestPiece && pieces + static_cast<int>(ends.size()) < o.max_pieces;
    auto split = [&]() {
      const double sm = 0.5 * (sa + sb);
      JointVector qm;
      if (!LineJoints(ik, from, to, line.branch, qa, sm, &qm)) return false;
      ends.emplace_back(sm, qm);
      return true;
    };
    const PieceBounds b = Bound(ik, twist, lipschitz, sa, qa, sb, qb);
    std::string trouble;
    if (!b.tube || b.sigma_lo < o.min_singular_value) {
      trouble = b.sigma_lo < o.min_singular_value
                    ? "the line comes near a singularity (the smallest singular value of the "
                      "Jacobian is not bounded above " +
                          Num(o.min_singular_value) + " there)"
                    : "the joint path cannot be bounded there (the inverse kinematics turns "
                      "too fast)";
    } else {
      // Joint limits: the chord's ends inside by the deviation.
      for (int i = 0; i < kArmJoints && trouble.empty(); ++i) {
        for (const double x : {qa[i], qb[i]}) {
          if (x - b.deviation < scene.lower()[i] || x + b.deviation > scene.upper()[i]) {
            trouble = "the line comes within " + Num(b.deviation, "%.3g") + " rad of " +
                      scene.joint_names()[i] + "'s limit";
          }
        }
      }
      if (trouble.empty() && b.slope_bound * rate > o.max_joint_speed) {
        trouble = "the joint speed at the tool speed " + Num(o.tool_speed, "%.3g") +
                  " is not bounded below " + Num(o.max_joint_speed, "%.3f") + " rad/s there";
      }
    }
    if (!trouble.empty()) {
      if (can_split && split()) continue;
      return refuse(sa, trouble + "; the controller would stop there or the line is not provable");
    }
    const double tube = weight * b.deviation;
    Certifier certifier(checker, o.padding + tube);
    const SegmentCertificate c = certifier.Certify(qa, qb);
    out.checks += c.checks;
    if (!c.certified) {
      // A tube that takes a noticeable part of the margin is narrowed before giving up.
      // A tube that takes a noticeable part of the margin, or one without which the chord would
      // pass, is narrowed (it shrinks with the square of the piece) before giving up.
      const bool tube_matters =
          tube > 0.05 * o.padding + 1e-7 || (c.failure == SegmentCertificate::Failure::kTooClose &&
                                             c.min_clearance > o.padding && tube > 1e-9);
      if (tube_matters && can_split && split()) continue;
      const double where = sa + c.s * h;
      std::string why = c.failure == SegmentCertificate::Failure::kTooClose
                            ? "geoms '" + scene.GeomName(c.geom1) + "' and '" +
                                  scene.GeomName(c.geom2) + "' come within " +
                                  Num(c.min_clearance * 1e3, "%.3f") + " mm (padding " +
                                  Num(o.padding * 1e3, "%.3g") + " mm)"
                            : "the certificate stalled (the clearance is too close to the padding)";
      return refuse(where, why);
    }
    ++pieces;
    out.max_deviation = std::max(out.max_deviation, b.deviation);
    out.max_distance_deviation = std::max(out.max_distance_deviation, tube);
    out.min_clearance = std::min(out.min_clearance, c.min_clearance - tube);
    out.min_singular_value = std::min(out.min_singular_value, b.sigma_lo);
    out.max_joint_speed = std::max(out.max_joint_speed, b.slope_bound * rate);
    out.s.push_back(sb);
    out.q.push_back(qb);
    ends.pop_back();
  }
  out.certified = true;
  return out;
}

}  // namespace urplan
