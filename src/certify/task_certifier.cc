#include "src/certify/task_certifier.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "src/collision/collision_checker.h"
#include "src/kinematics/inverse_kinematics.h"
#include "src/kinematics/line_path.h"

namespace urplan {
namespace {

using Kind = TaskMotionStep::Kind;

bool IsMotion(Kind k) { return k == Kind::kMove || k == Kind::kLine; }

std::string StepName(const TaskMotionStep& step) {
  return "step " + std::to_string(step.index) + " (" + TaskStepKindName(step.kind) + ")";
}

Pose BodyPose(const mjData* d, int body) {
  Pose p;
  p.pos = Eigen::Vector3d(d->xpos + 3 * body);
  p.rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
  return p;
}

Pose GeomPose(const mjData* d, int geom) {
  Pose p;
  p.pos = Eigen::Vector3d(d->geom_xpos + 3 * geom);
  p.rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * geom);
  return p;
}

// The geom's pose in its original body's frame, as the model has it.
Pose ModelLocal(const mjModel* m, int geom) {
  Pose p;
  p.pos = Eigen::Vector3d(m->geom_pos + 3 * geom);
  mjtNum mat[9];
  mju_quat2Mat(mat, m->geom_quat + 4 * geom);
  p.rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return p;
}

double Ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

}  // namespace

TaskWorld::Object TaskWorld::Resolve(const std::string& name, const std::string& where) const {
  const mjModel* m = base_->model();
  Object object;
  std::vector<bool> inside;
  const int body = mj_name2id(m, mjOBJ_BODY, name.c_str());
  if (body > 0) {
    // The body and every body below it: one rigid object.
    inside.assign(m->nbody, false);
    for (int b = 1; b < m->nbody; ++b) inside[b] = b == body || IsInSubtree(m, b, body);
    for (int g = 0; g < m->ngeom; ++g) {
      if (inside[base_->original_body(g)]) object.geoms.push_back(g);
    }
  } else {
    const int geom = mj_name2id(m, mjOBJ_GEOM, name.c_str());
    if (geom >= 0) object.geoms.push_back(geom);
  }
  if (object.geoms.empty()) {
    throw InputError(where + "no body with geoms or geom named '" + name + "' in the scene " +
                     base_->path());
  }
  for (const int g : object.geoms) {
    if (base_->geom_role(g) != GeomRole::kEnvironment) {
      throw InputError(where + "'" + name + "' is part of the robot (geom '" + base_->GeomName(g) +
                       "'); attach a scene object");
    }
  }
  if (body > 0) {
    // One rigid object: no body of it may have a joint of its own (the part's body may be free:
    // that is how a loose part is modelled), nor be held by an equality.
    for (int b = 1; b < m->nbody; ++b) {
      if (!inside[b]) continue;
      for (int j = m->body_jntadr[b]; j < m->body_jntadr[b] + m->body_jntnum[b]; ++j) {
        if (b == body && m->body_jntnum[b] == 1 && m->jnt_type[j] == mjJNT_FREE) continue;
        const char* jn = mj_id2name(m, mjOBJ_JOINT, j);
        throw InputError(where + "'" + name + "' has a joint" +
                         (jn ? " '" + std::string(jn) + "'" : "") + " in body '" +
                         base_->BodyName(b) +
                         "': urplan carries rigid parts only (a body and the bodies below it with "
                         "no joint, or one free joint of the part's own body); attach a rigid "
                         "body or make the joint a weld");
      }
    }
    for (int e = 0; e < m->neq; ++e) {
      if (m->eq_type[e] != mjEQ_CONNECT && m->eq_type[e] != mjEQ_WELD) continue;
      const int o1 = m->eq_obj1id[e], o2 = m->eq_obj2id[e];
      if ((o1 > 0 && inside[o1]) || (o2 > 0 && inside[o2])) {
        const char* en = mj_id2name(m, mjOBJ_EQUALITY, e);
        throw InputError(where + "'" + name + "' is held by the equality " +
                         (en ? "'" + std::string(en) + "'" : "#" + std::to_string(e)) +
                         " (a connect or weld of its body to another): a part held elsewhere "
                         "cannot be carried; remove the equality");
      }
    }
  }
  return object;
}

TaskWorld::TaskWorld(std::shared_ptr<const Scene> base, const TaskMotion& motion)
    : base_(std::move(base)), motion_(motion), grasp_(motion.steps.size()) {
  const mjModel* m = base_->model();
  const int arm_root = m->jnt_bodyid[base_->joint_ids()[0]];
  // Resolve every object and gripper once, and check the attach/detach order.
  std::map<std::string, bool> attached;
  for (const TaskMotionStep& step : motion.steps) {
    if (step.kind != Kind::kAttach && step.kind != Kind::kDetach) continue;
    const std::string where = StepName(step) + ": ";
    if (!objects_.count(step.object)) objects_[step.object] = Resolve(step.object, where);
    bool& is_attached = attached[step.object];
    if (step.kind == Kind::kAttach) {
      if (is_attached) throw InputError(where + "'" + step.object + "' is already attached");
      is_attached = true;
      Object& object = objects_[step.object];
      object.gripper.clear();
      const int tcp_body = base_->tcp().body;
      for (const std::string& name : step.gripper) {
        const int body = mj_name2id(m, mjOBJ_BODY, name.c_str());
        if (body <= 0 || !IsInSubtree(m, body, arm_root)) {
          throw InputError(where + "gripper link '" + name +
                           "' is not a body of the arm (the links the part may touch)");
        }
        if (m->body_weldid[body] != m->body_weldid[tcp_body]) {
          throw InputError(where + "gripper link '" + name +
                           "' is not rigid with the TCP's body '" + base_->BodyName(tcp_body) +
                           "' (a joint lies between them): the part it holds would not keep its "
                           "place relative to the TCP; name links welded to the TCP's body");
        }
        object.gripper.push_back(body);
      }
    } else {
      if (!is_attached) throw InputError(where + "'" + step.object + "' is not attached");
      is_attached = false;
    }
  }
  // The approach (the motion step just before an attach) and the retreat (just after a detach).
  for (std::size_t k = 0; k < motion.steps.size(); ++k) {
    const TaskMotionStep& step = motion.steps[k];
    if (step.kind == Kind::kAttach) {
      for (std::size_t i = k; i-- > 0;) {
        if (IsMotion(motion.steps[i].kind)) {
          grasp_[i].push_back({step.object, true});
          break;
        }
      }
    } else if (step.kind == Kind::kDetach) {
      for (std::size_t i = k + 1; i < motion.steps.size(); ++i) {
        if (IsMotion(motion.steps[i].kind)) {
          grasp_[i].push_back({step.object, false});
          break;
        }
      }
    }
  }
}

std::size_t TaskWorld::FirstMotionStep() const {
  for (std::size_t i = 0; i < motion_.steps.size(); ++i) {
    if (IsMotion(motion_.steps[i].kind)) return i;
  }
  return motion_.steps.size();
}

void TaskWorld::Apply(std::size_t i, const JointVector& q) {
  const TaskMotionStep& step = motion_.steps[i];
  if (step.kind != Kind::kAttach && step.kind != Kind::kDetach) return;
  // Where everything is now, at q.
  const std::shared_ptr<const Scene> now = SceneFor(i);
  const mjModel* m = now->query_model();
  const DataPtr data = MakeData(m);
  now->SetArmQpos(q, data->qpos);
  mj_kinematics(m, data.get());
  Object& object = objects_.at(step.object);
  object.local.clear();
  if (step.kind == Kind::kAttach) {
    const Pose body = BodyPose(data.get(), now->tcp().body);
    for (const int g : object.geoms)
      object.local.push_back(body.Inverse() * GeomPose(data.get(), g));
    object.state = Object::State::kCarried;
  } else {
    for (const int g : object.geoms) object.local.push_back(GeomPose(data.get(), g));
    object.state = Object::State::kReleased;
  }
}

std::vector<GeomPlacement> TaskWorld::Placements(std::size_t step) const {
  std::vector<GeomPlacement> out;
  const mjModel* m = base_->model();
  for (const auto& [name, object] : objects_) {
    bool in_grasp = false;
    if (step < grasp_.size()) {
      for (const Grasp& g : grasp_[step]) in_grasp = in_grasp || g.object == name;
    }
    if (object.state == Object::State::kHome && !in_grasp) continue;
    for (std::size_t k = 0; k < object.geoms.size(); ++k) {
      GeomPlacement p;
      p.geom = object.geoms[k];
      p.object = name;
      // Carried, the part is one rigid group with the TCP's body and the gripper (welded to it):
      // the rules never pair them. About a grasp, the gripper is exempt (bounded when certified).
      if (in_grasp) p.exempt_bodies = object.gripper;
      switch (object.state) {
        case Object::State::kHome:
          p.body = base_->original_body(p.geom);
          p.local = ModelLocal(m, p.geom);
          break;
        case Object::State::kCarried:
          p.body = base_->tcp().body;
          p.attached = true;
          p.local = object.local[k];
          break;
        case Object::State::kReleased:
          p.body = 0;
          p.local = object.local[k];
          break;
      }
      out.push_back(p);
    }
  }
  return out;
}

std::shared_ptr<const Scene> TaskWorld::SceneFor(std::size_t i) {
  std::vector<GeomPlacement> placements = Placements(i);
  if (placements.empty()) return base_;
  return Scene::Derive(*base_, std::move(placements));
}

std::shared_ptr<const Scene> TaskWorld::BoundedSceneFor(std::size_t i, const JointVector& start,
                                                        const JointVector& end,
                                                        std::string* refusal) {
  std::vector<GeomPlacement> placements = Placements(i);
  if (!IsGrasp(i)) return placements.empty() ? base_ : Scene::Derive(*base_, std::move(placements));
  const double cap = 1.0;  // metres: farther than any padding
  for (const Grasp& grasp : grasp_[i]) {
    // The object's pairs with its gripper as the rules collide them, measured at the grasp.
    std::vector<GeomPlacement> measure = placements;
    for (GeomPlacement& p : measure) {
      if (p.object == grasp.object) p.exempt_bodies.clear();
    }
    const std::shared_ptr<const Scene> open = Scene::Derive(*base_, std::move(measure));
    CollisionChecker checker(open);
    std::vector<double> distances;
    const JointVector& q = grasp.at_end ? end : start;
    checker.PairDistances(q, cap, &distances);
    const Object& object = objects_.at(grasp.object);
    const mjModel* m = open->model();
    const auto& pairs = open->collision_pairs();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      for (const auto& [mine, other] :
           {std::pair{pairs[k].geom1, pairs[k].geom2}, std::pair{pairs[k].geom2, pairs[k].geom1}}) {
        if (std::find(object.geoms.begin(), object.geoms.end(), mine) == object.geoms.end())
          continue;
        if (std::find(object.gripper.begin(), object.gripper.end(), m->geom_bodyid[other]) ==
            object.gripper.end())
          continue;
        const double least = distances[k] - kGraspSlack;
        if (!(least >= 0.0)) {
          char buf[96];
          std::snprintf(buf, sizeof buf, "%.3f mm %s", std::abs(distances[k]) * 1e3,
                        distances[k] < 0 ? "deep" : "apart");
          *refusal = "at the grasp of '" + grasp.object + "' (the " +
                     (grasp.at_end ? "end of the approach" : "start of the retreat") +
                     "), its geom '" + open->GeomName(mine) + "' and the gripper's geom '" +
                     open->GeomName(other) + "' are " + buf +
                     ": about a grasp a part may come only as close to the gripper as it is "
                     "there, and there they must be at least 0.01 mm apart; model the part and "
                     "the gripper as they would touch, not one inside the other";
          return nullptr;
        }
        for (GeomPlacement& p : placements) {
          if (p.geom != mine || p.object != grasp.object) continue;
          p.grasp_bounded = true;
          p.grasp_least.emplace_back(other, least);
        }
      }
    }
    for (GeomPlacement& p : placements) {
      if (p.object == grasp.object) p.grasp_bounded = true;
    }
  }
  return Scene::Derive(*base_, std::move(placements));
}

std::vector<std::string> TaskWorld::Carried() const {
  std::vector<std::string> out;
  for (const auto& [name, object] : objects_) {
    if (object.state == Object::State::kCarried) out.push_back(name);
  }
  return out;
}

bool TaskStepEnd(const std::shared_ptr<const Scene>& scene, const TaskMotionStep& step,
                 const JointVector& q, JointVector* end, std::string* why) {
  if (step.kind == Kind::kMove) {
    if (step.path.empty()) {
      *why = "the move has no waypoints";
      return false;
    }
    *end = step.path.size() == 1 ? q : step.path.back();
    return true;
  }
  if (step.kind == Kind::kLine) {
    InverseKinematics ik(scene, scene->tcp());
    LineOptions lo;
    lo.tool_speed = step.v > 0 ? step.v : 0.1;
    const LinePath line = BuildLine(ik, *scene, q, FromPendant(step.target), lo);
    if (!line.ok) {
      *why = line.refusal;
      return false;
    }
    *end = line.q.back();
    return true;
  }
  *end = q;
  return true;
}

std::shared_ptr<const Scene> CertificationScene(TaskWorld& world, std::size_t i,
                                                const TaskMotionStep& step, const JointVector& q,
                                                std::string* refusal) {
  if (!world.IsGrasp(i)) return world.SceneFor(i);
  JointVector end = q;
  if (!TaskStepEnd(world.base_scene(), step, q, &end, refusal)) return nullptr;
  return world.BoundedSceneFor(i, q, end, refusal);
}

TaskStepCertificate CertifyTaskStep(const std::shared_ptr<const Scene>& scene,
                                    const TaskMotionStep& step, const JointVector& q,
                                    const TaskCertifyOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  TaskStepCertificate out;
  out.end = q;
  CollisionChecker checker(scene, CheckerOptions{o.padding});
  out.min_clearance = std::numeric_limits<double>::infinity();
  if (step.kind == Kind::kMove) {
    if (step.path.empty()) {
      out.refusal = "the move has no waypoints";
      return out;
    }
    // From where the step before really ended (a line ends on its target's inverse kinematics).
    Path path = step.path;
    path.front() = q;
    for (std::size_t k = 0; k < path.size(); ++k) {
      const auto violations = scene->LimitViolations(path[k]);
      if (!violations.empty()) {
        out.refusal =
            "waypoint " + std::to_string(k) + ": " + scene->DescribeViolation(violations[0], true);
        return out;
      }
    }
    Certifier certifier(checker, o.padding);
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const SegmentCertificate c = certifier.Certify(path[k], path[k + 1]);
      out.checks += c.checks;
      out.min_clearance = std::min(out.min_clearance, c.min_clearance);
      if (!c.certified) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "segment %zu at s = %.4f: ", k, c.s);
        out.refusal =
            std::string(buf) + (c.geom1 >= 0 ? "geoms '" + scene->GeomName(c.geom1) + "' and '" +
                                                   scene->GeomName(c.geom2) + "' come within " +
                                                   std::to_string(c.min_clearance * 1e3) + " mm"
                                             : std::string("not certified"));
        return out;
      }
    }
    if (path.size() == 1) out.min_clearance = checker.Clearance(q);
    out.end = path.back();
  } else if (step.kind == Kind::kLine) {
    if (!(step.v > 0) || !(step.a > 0)) {
      out.refusal = "a line needs a positive tool speed and acceleration";
      return out;
    }
    InverseKinematics ik(scene, scene->tcp());
    LineOptions lo;
    lo.tool_speed = step.v;
    lo.max_joint_speed = o.max_joint_speed;
    lo.min_singular_value = o.min_singular_value;
    const Pose target = FromPendant(step.target);
    const LinePath line = BuildLine(ik, *scene, q, target, lo);
    out.length = line.length;
    out.branch = line.branch;
    if (!line.ok) {
      out.refusal = line.refusal;
      return out;
    }
    LineCertifyOptions co;
    co.padding = o.padding;
    co.min_singular_value = o.min_singular_value;
    co.tool_speed = step.v;
    co.max_joint_speed = o.max_joint_speed;
    out.line = CertifyLine(checker, ik, ik.Forward(q), target, line, co);
    out.checks = out.line.checks;
    if (!out.line.certified) {
      out.refusal = out.line.refusal;
      return out;
    }
    out.min_clearance = out.line.min_clearance;
    out.end = out.line.q.back();
  }
  out.certified = true;
  out.certify_ms = Ms(t0);
  return out;
}

TaskCertificate CertifyTask(const std::shared_ptr<const Scene>& base, const TaskMotion& motion,
                            const TaskCertifyOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  TaskCertificate out;
  TaskWorld world(base, motion);
  JointVector q = motion.start;
  {
    // The start in the world the program starts in: parts attached before the first motion are
    // held there.
    const std::size_t first = world.FirstMotionStep();
    for (std::size_t i = 0; i < first; ++i) world.Apply(i, q);
    CollisionChecker checker(world.SceneFor(first), CheckerOptions{o.padding});
    if (!checker.IsValid(q)) {
      out.refusal = "the start is in collision or outside the joint limits";
      return out;
    }
  }
  for (std::size_t i = 0; i < motion.steps.size(); ++i) {
    const TaskMotionStep& step = motion.steps[i];
    if (!IsMotion(step.kind)) {
      if (i >= world.FirstMotionStep()) world.Apply(i, q);
      continue;
    }
    std::string refusal;
    const std::shared_ptr<const Scene> here = CertificationScene(world, i, step, q, &refusal);
    if (!here) {
      TaskStepCertificate c;
      c.refusal = refusal;
      c.carried = world.Carried();
      out.steps.push_back(c);
      out.failed_step = step.index;
      out.refusal = StepName(step) + ": " + refusal;
      return out;
    }
    TaskStepCertificate c = CertifyTaskStep(here, step, q, o);
    c.carried = world.Carried();
    out.steps.push_back(c);
    if (!c.certified) {
      out.failed_step = step.index;
      out.refusal = StepName(step) + ": " + c.refusal;
      return out;
    }
    q = c.end;
  }
  out.end = q;
  out.certified = true;
  out.certify_ms = Ms(t0);
  return out;
}

}  // namespace urplan
