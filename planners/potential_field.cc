#include "planners/potential_field.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <limits>

#include "src/kinematics/jacobian.h"

namespace urplan {
namespace {

// Progress: the potential must drop by this fraction within a window of steps.
constexpr double kProgress = 0.01;

// A point fixed on a body: world position xpos + xmat * offset.
struct ControlPoint {
  int body = 0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();  // its world position at the goal
};

Eigen::Vector3d WorldPoint(const mjData* d, const ControlPoint& p) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(d->xmat + 9 * p.body);
  return Eigen::Vector3d(d->xpos + 3 * p.body) + rot * p.offset;
}

// The link frame origins, the TCP and a point 0.1 m off the tool axis (so that the last joint's
// rotation is pulled too); without a TCP, two points off the last body's axes.
std::vector<ControlPoint> MakeControlPoints(const Scene& scene) {
  const mjModel* m = scene.query_model();
  std::vector<ControlPoint> points;
  for (int j : scene.joint_ids()) points.push_back({m->jnt_bodyid[j], Eigen::Vector3d::Zero()});
  if (scene.has_tcp()) {
    const Tcp& tcp = scene.tcp();
    points.push_back({tcp.body, tcp.pos});
    points.push_back({tcp.body, tcp.pos + tcp.rot * Eigen::Vector3d(0.1, 0, 0)});
  } else {
    const int last = m->jnt_bodyid[scene.joint_ids().back()];
    points.push_back({last, Eigen::Vector3d(0.1, 0, 0)});
    points.push_back({last, Eigen::Vector3d(0, 0.1, 0)});
  }
  return points;
}

class Field {
 public:
  Field(const SearchContext& context, const PotentialFieldSettings& settings)
      : context_(context),
        scene_(context.motion.checker().scene()),
        p_(settings),
        points_(MakeControlPoints(scene_)) {
    PrepareJacobians(scene_, context.goal, data_);
    for (ControlPoint& p : points_) p.goal = WorldPoint(data_, p);
  }

  // The joint-space force at q and the potential there; `workspace_error` gets the largest
  // distance of a control point from its goal position.
  JointVector Force(const JointVector& q, bool joint_space, double* potential,
                    double* workspace_error) {
    PrepareJacobians(scene_, q, data_);
    JointVector tau = JointVector::Zero();
    double u = 0.0, worst = 0.0;
    for (const ControlPoint& p : points_) {
      const Eigen::Vector3d x = WorldPoint(data_, p), e = x - p.goal;
      const double dist = e.norm();
      worst = std::max(worst, dist);
      if (joint_space || dist < 1e-12) continue;
      Eigen::Vector3d f;
      if (dist <= p_.d_star) {
        f = -p_.zeta * e;
        u += 0.5 * p_.zeta * dist * dist;
      } else {
        f = -p_.zeta * p_.d_star * e / dist;
        u += p_.zeta * p_.d_star * dist - 0.5 * p_.zeta * p_.d_star * p_.d_star;
      }
      tau += ArmJacobian(scene_, data_, x, p.body).transpose() * f;
    }
    // Joint-space attraction: all of it near the goal, a little of it before (it removes the
    // workspace potential's minima at other inverse-kinematics branches and at turns of 2 pi).
    const double weight = joint_space ? 1.0 : p_.joint_weight;
    if (weight > 0) {
      const JointVector e = q - context_.goal;
      const double dist = e.norm();
      u += weight * 0.5 * p_.zeta * dist * dist;
      if (dist > 1e-12) tau -= weight * p_.zeta * e / std::max(dist, 1.0);
    }
    u += Repulsion(q, &tau);
    u += JointLimits(q, &tau);
    *potential = u;
    *workspace_error = worst;
    return tau;
  }

  const Scene& scene() const { return scene_; }
  // The field's data with the kinematics of q.
  const mjData* Place(const JointVector& q) {
    PrepareJacobians(scene_, q, data_);
    return data_;
  }

 private:
  // Forces eta (1/rho - 1/rho0) / rho^2 along the separating normal, at the nearest points of the
  // arm's geoms, from every pair MuJoCo finds within rho0.
  double Repulsion(const JointVector& q, JointVector* tau) {
    const mjModel* m = scene_.query_model();
    double u = 0.0;
    for (const Contact& c : context_.motion.checker().Within(q, p_.rho0)) {
      const double rho = std::max(c.dist, 1e-4);
      const double magnitude = p_.eta * (1.0 / rho - 1.0 / p_.rho0) / (rho * rho);
      u += 0.5 * p_.eta * std::pow(1.0 / rho - 1.0 / p_.rho0, 2);
      const Eigen::Vector3d n(c.normal.data()), mid(c.pos.data());
      // The normal points from geom1 to geom2; each arm geom is pushed away from the other.
      if (scene_.geom_role(c.geom1) == GeomRole::kArm) {
        const Eigen::Vector3d point = mid - 0.5 * c.dist * n;
        *tau += ArmJacobian(scene_, data_, point, m->geom_bodyid[c.geom1]).transpose() *
                (-magnitude * n);
      }
      if (scene_.geom_role(c.geom2) == GeomRole::kArm) {
        const Eigen::Vector3d point = mid + 0.5 * c.dist * n;
        *tau += ArmJacobian(scene_, data_, point, m->geom_bodyid[c.geom2]).transpose() *
                (magnitude * n);
      }
    }
    return u;
  }

  // Joint limits push back within kLimitMargin of either end.
  double JointLimits(const JointVector& q, JointVector* tau) const {
    constexpr double kLimitMargin = 0.1, kLimitGain = 0.01;
    double u = 0.0;
    for (int i = 0; i < kArmJoints; ++i) {
      const double below = q[i] - scene_.lower()[i], above = scene_.upper()[i] - q[i];
      if (below < kLimitMargin) {
        const double b = std::max(below, 1e-6);
        (*tau)[i] += kLimitGain * (1.0 / b - 1.0 / kLimitMargin);
        u += 0.5 * kLimitGain * std::pow(1.0 / b - 1.0 / kLimitMargin, 2);
      }
      if (above < kLimitMargin) {
        const double a = std::max(above, 1e-6);
        (*tau)[i] -= kLimitGain * (1.0 / a - 1.0 / kLimitMargin);
        u += 0.5 * kLimitGain * std::pow(1.0 / a - 1.0 / kLimitMargin, 2);
      }
    }
    return u;
  }

  const SearchContext& context_;
  const Scene& scene_;
  const PotentialFieldSettings& p_;
  std::vector<ControlPoint> points_;
  const DataPtr owner_ = MakeData(scene_.query_model());  // made after scene_, freed with Field
  mjData* const data_ = owner_.get();
};

JointVector Clamp(const Scene& scene, const JointVector& q) {
  return q.cwiseMax(scene.lower()).cwiseMin(scene.upper());
}

std::string Describe(Field& field, const JointVector& q, double potential, std::int64_t iteration,
                     std::int64_t escapes) {
  char buf[512];
  const Scene& scene = field.scene();
  std::string where = "stuck at q = [";
  for (int i = 0; i < kArmJoints; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.1f", i ? ", " : "", RadToDeg(q[i]));
    where += buf;
  }
  where += "] deg";
  if (scene.has_tcp()) {
    const Eigen::Vector3d p = scene.tcp().WorldPoint(field.Place(q));
    std::snprintf(buf, sizeof buf, ", TCP at (%.3f, %.3f, %.3f) m", p[0], p[1], p[2]);
    where += buf;
  }
  std::snprintf(buf, sizeof buf, ", potential %.4g, iteration %lld, %lld escapes tried", potential,
                static_cast<long long>(iteration), static_cast<long long>(escapes));
  return where + buf;
}

}  // namespace

SearchOutcome PotentialField::Search(const SearchContext& context) {
  const auto& p = settings_;
  MotionValidator& motion = context.motion;
  Field field(context, settings_);
  const Scene& scene = field.scene();
  SearchOutcome out;
  JointVector q = context.start;
  out.path.push_back(q);
  bool joint_space = false;
  double best = std::numeric_limits<double>::infinity(), potential = 0.0, error = 0.0;
  std::int64_t last_drop = 0;
  int stuck_in_a_row = 0;  // escapes that did not lead below the minimum they left
  double minimum_left = std::numeric_limits<double>::infinity();
  std::normal_distribution<double> normal(0.0, 1.0);

  auto finish = [&](PlanStatus status) {
    out.status = status;
    out.nodes = static_cast<std::int64_t>(out.path.size());
    if (status != PlanStatus::kSolved) {
      out.message = Describe(field, q, potential, out.iterations, out.escapes);
    }
    return out;
  };

  for (out.iterations = 0;; ++out.iterations) {
    if (out.iterations >= context.options.max_iterations) return finish(PlanStatus::kMaxIterations);
    if (context.TimeUp()) return finish(PlanStatus::kTimeout);
    const double to_goal = (q - context.goal).norm();
    // Close enough in joint space: try the straight motion to the goal itself.
    if (to_goal < p.connect_radius && (joint_space || out.iterations % 10 == 0)) {
      if (to_goal < 1e-12 || motion.Valid(q, context.goal)) {
        if (to_goal >= 1e-12) out.path.push_back(context.goal);
        return finish(PlanStatus::kSolved);
      }
    }
    const JointVector tau = field.Force(q, joint_space, &potential, &error);
    if (!joint_space && error < p.arrival) {
      joint_space = true;  // the arm is in place: now make the configuration the goal's
      best = std::numeric_limits<double>::infinity();
      last_drop = out.iterations;
      continue;
    }
    if (potential < best * (1.0 - kProgress) - 1e-12) {
      best = potential;
      last_drop = out.iterations;
      if (potential < minimum_left) stuck_in_a_row = 0;
    }
    bool moved = false;  // a blocked step counts against the window like a step without progress
    const double norm = tau.norm();
    if (norm > 1e-12) {
      double step = std::min(p.step, joint_space ? to_goal : p.step);
      for (int halving = 0; halving < 3 && !moved; ++halving, step /= 2) {
        const JointVector next = Clamp(scene, q + tau * (step / norm));
        if ((next - q).norm() > 1e-12 && motion.Valid(q, next)) {
          q = next;
          out.path.push_back(q);
          moved = true;
        }
      }
    }
    if (out.iterations - last_drop <= p.window) continue;  // moved or not: still in the window
    // A local minimum: the potential has not dropped for a window of steps. Random walk: steps
    // in a random direction, kept while free (a fresh one when blocked); walks grow longer
    // while they keep falling back into the same minimum.
    ++out.escapes;
    minimum_left = best;
    ++stuck_in_a_row;
    const int length = p.walk_length << std::min(5, stuck_in_a_row - 1);
    JointVector dir = JointVector::Zero();
    for (int k = 0; k < length && !context.TimeUp(); ++k) {
      bool stepped = false;
      for (int attempt = 0; attempt < 10 && !stepped; ++attempt) {
        if (attempt > 0 || dir.isZero()) {
          for (int i = 0; i < kArmJoints; ++i) dir[i] = normal(context.rng);
          dir /= dir.norm();
        }
        const JointVector next = Clamp(scene, q + dir * p.step);
        if ((next - q).norm() > 1e-12 && motion.Valid(q, next)) {
          q = next;
          out.path.push_back(q);
          stepped = true;
        }
      }
    }
    best = std::numeric_limits<double>::infinity();
    last_drop = out.iterations;
  }
}

void DescribePotentialFieldSettings(PotentialFieldSettings& pf, SettingsVisitor& v) {
  v.Real({"zeta", "--pf-zeta", "pf: attractive gain", 0.0, 1e12, true}, pf.zeta);
  v.Real({"eta", "--pf-eta", "pf: repulsive gain", 0.0, 1e12}, pf.eta);
  v.Real({"rho0", "--pf-rho0", "pf: influence distance of obstacles [m]", 1e-4, 2.0}, pf.rho0);
  v.Real({"d_star", "--pf-dstar", "pf: parabolic-to-conic switch distance [m]", 0.0, 1e3, true},
         pf.d_star);
  v.Real({"step", "--pf-step", "pf: largest step [rad]", 1e-5, 1.0}, pf.step);
  v.Integer(
      {"window", "--pf-window", "pf: steps without progress that mean a local minimum", 1, 1000000},
      pf.window);
  v.Integer({"walk_length", "--pf-walk", "pf: random steps of an escape", 1, 1000000},
            pf.walk_length);
  v.Real({"joint_weight", "--pf-joint-weight", "pf: share of joint-space attraction before arrival",
          0.0, 1.0},
         pf.joint_weight);
}

}  // namespace urplan
