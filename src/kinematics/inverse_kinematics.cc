#include "src/kinematics/inverse_kinematics.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace urplan {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
// How far from exact the UR structure may be (unit vectors; the closed form's answers are then
// polished by Newton steps to the tolerances).
constexpr double kStructureTolerance = 1e-6;
// A cosine this far past +-1 is rounding (clamped), farther is out of reach.
constexpr double kSingularTolerance = 1e-9;
// Two branches closer than this (the half-angle between them, radians) meet at a singularity.
// acos near +-1 turns a rounding error of 1e-16 into 1.4e-8, so an exact singularity lands
// below it; a pose 1e-6 rad from one does not, and gets both branches.
constexpr double kSingularSpread = 1e-7;

bool Merged(double spread) { return spread < kSingularSpread || kPi - spread < kSingularSpread; }

double Wrap(double a) {
  if (a > -kPi && a <= kPi) return a;  // most values: atan2's, and their sums of two
  a = std::remainder(a, kTwoPi);       // in [-pi, pi]
  return a <= -kPi ? a + kTwoPi : a;
}

double Angle2(const Eigen::Vector2d& v) { return std::atan2(v[1], v[0]); }

Eigen::Vector2d Rot2(double a, const Eigen::Vector2d& v) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1]};
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// Whether two poses agree within the tolerances. For small angles |R - R*|_F = sqrt(2) * angle
// (to third order): a cheaper test than the angle itself, held slightly tighter.
bool Close(const Pose& p, const Pose& target) {
  return (p.pos - target.pos).squaredNorm() <= kIkPositionTolerance * kIkPositionTolerance &&
         (p.rot - target.rot).squaredNorm() <= 1.9 * kIkRotationTolerance * kIkRotationTolerance;
}

bool Residual(const InverseKinematics& ik, const Pose& target, const JointVector& q) {
  return Close(ik.Forward(q), target);
}

// Largest per-joint difference modulo 2 pi.
double CircularGap(const JointVector& a, const JointVector& b) {
  double gap = 0;
  for (int i = 0; i < kArmJoints; ++i) {
    double d = std::abs(a[i] - b[i]);
    if (d > kPi) d = std::abs(Wrap(d));
    gap = std::max(gap, d);
  }
  return gap;
}

// A joint's values within its limits: the value and its 2 pi copies.
struct Copies {
  std::array<double, 8> v{};
  int n = 0;
};

}  // namespace

InverseKinematics::InverseKinematics(std::shared_ptr<const Scene> scene, const Tcp& frame)
    : scene_(std::move(scene)), frame_(frame) {
  const mjModel* m = scene_->query_model();
  for (int i = 0; i < kArmJoints; ++i) {
    const int body = m->jnt_bodyid[scene_->joint_ids()[i]];
    if (!IsInSubtree(m, frame_.body, body)) {
      throw InputError("'" + frame_.name + "' (on body '" + scene_->BodyName(frame_.body) +
                       "') is not moved by the arm joint '" + scene_->joint_names()[i] +
                       "': inverse kinematics needs a frame beyond the sixth joint");
    }
  }
  data_ = MakeData(m);
  ReadChain();
  CheckStructure();
}

void InverseKinematics::ReadChain() {
  const mjModel* m = scene_->query_model();
  mjData* d = data_.get();
  scene_->SetArmQpos(JointVector::Zero(), d->qpos);
  mj_kinematics(m, d);
  const Pose base_inv = scene_->base_pose().Inverse();
  for (int i = 0; i < kArmJoints; ++i) {
    const int j = scene_->joint_ids()[i];
    w_[i] = (base_inv.rot * Eigen::Vector3d(d->xaxis + 3 * j)).normalized();
    p_[i] = base_inv.rot * Eigen::Vector3d(d->xanchor + 3 * j) + base_inv.pos;
  }
  m_ = base_inv * frame_.WorldPose(d);
  for (int i = 0; i < kArmJoints; ++i) {
    const Eigen::Vector3d& w = w_[i];
    k_[i] << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
    k2_[i] = k_[i] * k_[i];
  }
}

void InverseKinematics::CheckStructure() {
  const double tol = kStructureTolerance;
  auto fail = [&](const std::string& why) {
    closed_form_ = false;
    structure_note_ = why;
  };
  u_ = w_[1];
  for (int i = 1; i < 4; ++i) {
    if (w_[i].cross(u_).norm() > tol) {
      return fail("joints 2, 3 and 4 are not parallel");
    }
    s_[i - 1] = w_[i].dot(u_) > 0 ? 1.0 : -1.0;
  }
  if (std::abs(w_[0].dot(u_)) > tol) return fail("joint 1 is not perpendicular to joint 2");
  if (std::abs(w_[4].dot(u_)) > tol) return fail("joint 5 is not perpendicular to joint 4");
  // Joints 5 and 6 must meet: the wrist centre.
  const Eigen::Vector3d n = w_[4].cross(w_[5]);
  if (n.norm() < 0.5) return fail("joints 5 and 6 are (nearly) parallel");
  const Eigen::Vector3d gap = p_[5] - p_[4];
  if (std::abs(gap.dot(n.normalized())) > tol)
    return fail("the axes of joints 5 and 6 do not meet");
  // The point of joint 5's axis closest to joint 6's: p5 + t w5 with (p5 + t w5 - p6) . n' = 0.
  const Eigen::Vector3d n6 = w_[5].cross(n);  // in joint 6's plane, across it
  const double t = gap.dot(n6) / w_[4].dot(n6);
  const Eigen::Vector3d c = p_[4] + t * w_[4];
  // The plane across u.
  e2_ = w_[0].cross(u_).normalized();
  eb_ = u_.cross(e2_);
  auto planar = [&](const Eigen::Vector3d& x) { return Eigen::Vector2d(x.dot(e2_), x.dot(eb_)); };
  if ((planar(p_[2]) - planar(p_[1])).norm() < 1e-6 ||
      (planar(p_[3]) - planar(p_[2])).norm() < 1e-6) {
    return fail("joints 2, 3 and 4 do not span two links");
  }
  a2_ = planar(p_[1]);
  v_ = planar(p_[2]) - a2_;
  w2_ = planar(p_[3]) - planar(p_[2]);
  l1_ = v_.norm();
  l2_ = w2_.norm();
  angle_vw_ = Angle2(v_) - Angle2(w2_);
  d_ = u_.dot(c - p_[0]);
  c_t_ = m_.rot.transpose() * (c - m_.pos);
  w6_t_ = m_.rot.transpose() * w_[5];
  const double a = u_.dot(w_[5]), b = u_.dot(w_[4].cross(w_[5]));
  h5_ = std::hypot(a, b);
  if (h5_ < 0.5) return fail("joint 6 is (nearly) along joint 5's plane normal");
  phi5_ = std::atan2(b, a);
  closed_form_ = true;
}

Pose InverseKinematics::Turn(int i, double angle) const {
  const double s = std::sin(angle), c = std::cos(angle);
  Pose out;
  out.rot = Eigen::Matrix3d::Identity() + s * k_[i] + (1.0 - c) * k2_[i];
  out.pos = p_[i] - out.rot * p_[i];
  return out;
}

Pose InverseKinematics::Forward(const JointVector& q) const {
  // Rodrigues with each axis's cross-product matrix K and K^2 computed once: R = I + s K +
  // (1 - c) K^2, and the turn about an axis through p moves p - R p.
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  for (int i = 0; i < kArmJoints; ++i) {
    const Pose e = Turn(i, q[i]);
    pos += rot * e.pos;
    rot = rot * e.rot;
  }
  return {pos + rot * m_.pos, rot * m_.rot};
}

int InverseKinematics::ClosedFormBranches(const Pose& target, const JointVector& near,
                                          std::array<JointVector, 8>* out,
                                          std::array<int, 8>* branches,
                                          std::array<bool, 8>* reproduces,
                                          std::vector<std::string>* singular,
                                          std::string* message) const {
  auto mark = [&](const char* what) {
    if (std::find(singular->begin(), singular->end(), what) == singular->end()) {
      singular->push_back(what);
    }
  };
  const Eigen::Matrix3d rm_rt = m_.rot * target.rot.transpose();
  const Pose tm_inv = target * m_.Inverse();
  // The wrist centre and joint 6's axis where the target puts them.
  const Eigen::Vector3d c = target.rot * c_t_ + target.pos;
  const Eigen::Vector3d w6 = target.rot * w6_t_;
  // Joint 1: joint 5's axis lies at u-offset d from joint 1's, so u1 . (c - p1) = d with
  // u1 = cos(q1) u + sin(q1) e2.
  const Eigen::Vector3d r = c - p_[0];
  const double A = r.dot(u_), B = r.dot(e2_), rho = std::hypot(A, B);
  std::array<double, 2> q1s;
  int n1 = 2;
  if (rho < 1e-12) {
    if (std::abs(d_) > 1e-12) {
      *message = "the wrist centre is on joint 1's axis, and the shoulder offset (" +
                 Num(std::abs(d_)) + " m) keeps it off";
      return 0;
    }
    mark("shoulder");
    q1s = {near[0], near[0]};
    n1 = 1;
  } else {
    const double ratio = d_ / rho;
    if (std::abs(ratio) > 1.0 + kSingularTolerance) {
      *message = "out of reach: the wrist centre is " + Num(rho) +
                 " m from joint 1's axis, less than the shoulder offset " + Num(std::abs(d_)) +
                 " m";
      return 0;
    }
    const double base = std::atan2(B, A), spread = std::acos(std::clamp(ratio, -1.0, 1.0));
    q1s = {base + spread, base - spread};
    if (Merged(spread)) mark("shoulder");
  }
  int count = 0;
  std::string why;
  for (int i1 = 0; i1 < n1; ++i1) {
    const double q1 = q1s[i1];
    const Eigen::Vector3d u1 = std::cos(q1) * u_ + std::sin(q1) * e2_;
    // Joint 5: u . Rot(w5, q5) w6 = h5 cos(q5 - phi5) must equal u1 . w6(target).
    const double x = u1.dot(w6) / h5_;
    if (std::abs(x) > 1.0 + kSingularTolerance) {
      why = "the tool axis cannot be reached from joint 5";
      continue;
    }
    const double spread5 = std::acos(std::clamp(x, -1.0, 1.0));
    // At the singularity joint 6 turns about u's direction: its angle and joints 2-4's are
    // one sum, and joint 6 is held at near's value.
    const bool wrist_singular = Merged(spread5);
    if (wrist_singular) mark("wrist");
    const Pose e1_inv = Turn(0, -q1);
    const Eigen::Vector3d z = rm_rt * u1;
    for (int i5 = 0; i5 < 2; ++i5) {
      const double q5 = phi5_ + (i5 == 0 ? spread5 : -spread5);
      const Pose e5_inv = Turn(4, -q5);
      // Joint 6: Rot(w6, q6) z = t, z = R_M R^T u1, t = Rot(w5, -q5) u.
      const Eigen::Vector3d tv = e5_inv.rot * u_;
      const Eigen::Vector3d zp = z - z.dot(w_[5]) * w_[5], tp = tv - tv.dot(w_[5]) * w_[5];
      double q6 = near[5];
      if (!wrist_singular && zp.norm() > 1e-12 && tp.norm() > 1e-12) {
        q6 = std::atan2(w_[5].dot(zp.cross(tp)), zp.dot(tp));
      }
      // Joints 2-4: G = E2 E3 E4 = E1^-1 T M^-1 E6^-1 E5^-1; its rotation is Rot(u, theta234).
      const Pose e6_inv = Turn(5, -q6);
      const Pose g = e1_inv * tm_inv * e6_inv * e5_inv;
      const double lever = (e5_inv.Inverse() * e6_inv.Inverse() * m_).pos.norm();
      const Eigen::Vector3d ge = g.rot * e2_;
      const double theta234 = std::atan2(u_.dot(e2_.cross(ge)), e2_.dot(ge));
      // Joints 2 and 3: E2 E3 p4 = G p4, in the plane across u.
      const Eigen::Vector3d qpt = g.pos + g.rot * p_[3];
      const Eigen::Vector2d dv = Eigen::Vector2d(qpt.dot(e2_), qpt.dot(eb_)) - a2_;
      const Eigen::Vector2d& v = v_;
      const Eigen::Vector2d& w = w2_;
      const double l1 = l1_, l2 = l2_, dist = dv.norm();
      const double cos3 = (dist * dist - l1 * l1 - l2 * l2) / (2 * l1 * l2);
      if (std::abs(cos3) > 1.0 + kSingularTolerance) {
        why = cos3 > 0 ? "out of reach: the wrist is " + Num(dist) +
                             " m from the shoulder axis, the arm reaches " + Num(l1 + l2) + " m"
                       : "too close: the wrist is " + Num(dist) +
                             " m from the shoulder axis, the arm folds to " +
                             Num(std::abs(l1 - l2)) + " m";
        continue;
      }
      const double spread3 = std::acos(std::clamp(cos3, -1.0, 1.0));
      if (Merged(spread3)) mark("elbow");
      for (int i3 = 0; i3 < 2; ++i3) {
        const double phi3 = angle_vw_ + (i3 == 0 ? spread3 : -spread3);
        const double phi2 = Angle2(dv) - Angle2(v + Rot2(phi3, w));
        const double phi4 = theta234 - phi2 - phi3;
        JointVector q;
        q << q1, s_[0] * phi2, s_[1] * phi3, s_[2] * phi4, q5, q6;
        for (int k = 0; k < kArmJoints; ++k) q[k] = Wrap(q[k]);
        // The forward kinematics of q is E1 H B with H = E2 E3 E4 from q's values; the target is
        // E1 G B. Orthogonal factors keep |R - R*|_F, and a position moves by at most the
        // rotation's error times |B.pos| more than H's: H against G bounds T against the target.
        const Pose h = Turn(1, q[1]) * Turn(2, q[2]) * Turn(3, q[3]);
        const double dp = (h.pos - g.pos).norm(), dr = (h.rot - g.rot).norm();
        const double pos_err = dp + dr * lever;
        (*reproduces)[count] = pos_err <= kIkPositionTolerance &&
                               dr * dr <= 1.9 * kIkRotationTolerance * kIkRotationTolerance;
        (*out)[count] = q;
        (*branches)[count] = i1 | (i5 << 1) | (i3 << 2);
        ++count;
      }
    }
  }
  if (count == 0) *message = why;
  return count;
}

bool InverseKinematics::Newton(const Pose& target, JointVector* q, std::int64_t* iterations,
                               int max_steps) {
  const mjModel* m = scene_->query_model();
  mjData* d = data_.get();
  const Pose& base = scene_->base_pose();
  const Pose target_world = base * target;
  std::vector<mjtNum> jacp(3 * m->nv), jacr(3 * m->nv);
  for (int step = 0; step < max_steps; ++step) {
    scene_->SetArmQpos(*q, d->qpos);
    mj_kinematics(m, d);
    const Pose now = frame_.WorldPose(d);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target_world.pos - now.pos;
    e.tail<3>() = RotationVector(target_world.rot * now.rot.transpose());
    if (e.head<3>().norm() < 0.1 * kIkPositionTolerance &&
        e.tail<3>().norm() < 0.1 * kIkRotationTolerance) {
      return true;
    }
    ++*iterations;
    mj_comPos(m, d);
    mj_jac(m, d, jacp.data(), jacr.data(), now.pos.data(), frame_.body);
    Eigen::Matrix<double, 6, 6> j;
    for (int i = 0; i < kArmJoints; ++i) {
      const int dof = m->jnt_dofadr[scene_->joint_ids()[i]];
      for (int r = 0; r < 3; ++r) {
        j(r, i) = jacp[r * m->nv + dof];
        j(3 + r, i) = jacr[r * m->nv + dof];
      }
    }
    const double lambda2 = 1e-4 * std::min(1.0, e.norm());
    const Eigen::Matrix<double, 6, 6> jjt =
        j * j.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    JointVector dq = j.transpose() * jjt.ldlt().solve(e);
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (!std::isfinite(biggest)) return false;
    if (biggest > 0.4) dq *= 0.4 / biggest;
    *q += dq;
  }
  return false;
}

IkOutcome InverseKinematics::Solve(const Pose& target, const IkOptions& options) {
  IkOutcome out;
  std::vector<IkSolution> roots;
  roots.reserve(8);
  auto finish = [&](JointVector q, int branch) {
    for (int k = 0; k < kArmJoints; ++k) q[k] = Wrap(q[k]);
    roots.push_back({q, branch});
  };
  if (closed_form_ && !options.force_numeric) {
    out.closed_form = true;
    std::array<JointVector, 8> qs;
    std::array<int, 8> branches;
    std::array<bool, 8> reproduces;
    const int n = ClosedFormBranches(target, options.near, &qs, &branches, &reproduces,
                                     &out.singular, &out.message);
    for (int i = 0; i < n; ++i) {
      JointVector q = qs[i];
      // A model that is UR-like only within kStructureTolerance, or a nearly singular pose,
      // leaves residuals the Newton steps remove.
      if (!reproduces[i] &&
          !(Newton(target, &q, &out.iterations, 20) && Residual(*this, target, q))) {
        continue;
      }
      // Branches coincide only at a singularity (a spread of 0).
      bool seen = false;
      if (!out.singular.empty()) {
        for (const IkSolution& r : roots) seen = seen || CircularGap(r.q, q) < 1e-6;
      }
      if (!seen) finish(q, branches[i]);
    }
    if (n > 0 && roots.empty()) out.message = "no branch of the closed form converged";
  } else {
    std::mt19937_64 rng(options.seed);
    const JointVector& lo = scene_->lower();
    const JointVector& hi = scene_->upper();
    for (int start = 0; start <= options.restarts; ++start) {
      JointVector q = options.near;
      if (start > 0) {
        for (int k = 0; k < kArmJoints; ++k) {
          q[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
        }
      }
      if (!Newton(target, &q, &out.iterations) || !Residual(*this, target, q)) continue;
      bool seen = false;
      for (const IkSolution& r : roots) seen = seen || CircularGap(r.q, q) < 1e-6;
      if (!seen) finish(q, static_cast<int>(roots.size()));
    }
    if (roots.empty()) {
      out.message = "no solution from " + std::to_string(options.restarts + 1) +
                    " starts of the numeric solver (the pose is probably out of reach)";
    }
  }
  // Within the limits: each joint's value and its 2 pi copies that fit.
  const JointVector& lo = scene_->lower();
  const JointVector& hi = scene_->upper();
  int outside = 0;
  out.solutions.reserve(options.copies ? 32 * roots.size() : roots.size());
  for (const IkSolution& root : roots) {
    std::array<Copies, kArmJoints> values;
    bool fits = true;
    for (int k = 0; k < kArmJoints; ++k) {
      Copies& c = values[k];
      // The turns that land within the limits (at most 7: limits of +-20 pi would need more).
      const int first =
          static_cast<int>(std::clamp(std::ceil((lo[k] - root.q[k]) / kTwoPi) - 1, -3.0, 3.0));
      const int last =
          static_cast<int>(std::clamp(std::floor((hi[k] - root.q[k]) / kTwoPi) + 1, -3.0, 3.0));
      for (int turns = first; turns <= last; ++turns) {
        const double v = root.q[k] + turns * kTwoPi;
        if (v < lo[k] || v > hi[k]) continue;
        if (options.copies) {
          c.v[c.n++] = v;
        } else if (c.n == 0 || std::abs(v - options.near[k]) < std::abs(c.v[0] - options.near[k])) {
          // Without copies, the value nearest `near`.
          c.v[0] = v;
          c.n = 1;
        }
      }
      fits = fits && c.n > 0;
    }
    if (!fits) {
      ++outside;
      continue;
    }
    std::array<int, kArmJoints> index{};
    while (true) {
      IkSolution s{JointVector::Zero(), root.branch};
      for (int k = 0; k < kArmJoints; ++k) s.q[k] = values[k].v[index[k]];
      out.solutions.push_back(s);
      int k = kArmJoints - 1;
      while (k >= 0 && ++index[k] == values[k].n) index[k--] = 0;
      if (k < 0) break;
    }
  }
  if (out.solutions.empty() && outside > 0) {
    out.message = "reachable only outside the joint limits (" + std::to_string(outside) +
                  (outside == 1 ? " solution" : " solutions") + " outside)";
  }
  return out;
}

}  // namespace urplan
