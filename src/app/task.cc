#include "src/app/task.h"

#include <chrono>

#include "src/app/ik.h"
#include "src/app/plan.h"
#include "src/certify/certifier.h"
#include "src/certify/verifier.h"
#include "src/collision/collision_checker.h"
#include "src/core/timing.h"
#include "src/io/script_stamp.h"
#include "src/kinematics/inverse_kinematics.h"
#include "src/kinematics/line_path.h"
#include "src/platform/sha256.h"

namespace urplan {
namespace {

using Kind = TaskMotionStep::Kind;

double Ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

std::string StepName(int index, Kind kind) {
  return "step " + std::to_string(index) + " (" + TaskStepKindName(kind) + ")";
}

Pose GeomPoseIn(const mjData* d, int g) {
  Pose p;
  p.pos = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
  p.rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
  return p;
}

// The part's payload at its attach, with the arm at q in `now` (the scene as the task has it
// then, the part where it is): the task's, else the part body's MJCF subtree mass and centre of
// mass, carried to where the part is now and put in the tool flange frame (the site 'flange',
// else the body 'tool0').
void PartPayload(const Scene& base, const Scene& now, const TaskSpecStep& spec,
                 const JointVector& q, TaskMotionStep* step) {
  const std::string where = StepName(spec.index, spec.kind) + ": '" + spec.object + "': ";
  if (spec.payload_mass) {
    step->payload_mass = *spec.payload_mass;
    step->payload_cog = spec.payload_cog;
    return;
  }
  const mjModel* m = base.model();
  const int body = mj_name2id(m, mjOBJ_BODY, spec.object.c_str());
  if (body <= 0) {
    throw InputError(where +
                     "a geom has no inertial of its own: give the attach a \"payload\": "
                     "{\"mass\": KG, \"cog\": [x, y, z]} (the flange frame)");
  }
  const double mass = m->body_subtreemass[body];
  if (!(mass > 0)) {
    throw InputError(where + "its body has no mass in the model: give the attach a \"payload\"");
  }
  // The flange frame, at q, in `now` (the arm's bodies are the same in every scene of the task).
  const mjModel* qm = now.query_model();
  const int site = mj_name2id(qm, mjOBJ_SITE, "flange");
  const int tool0 = mj_name2id(qm, mjOBJ_BODY, "tool0");
  if (site < 0 && tool0 <= 0) {
    throw InputError(where +
                     "the model has neither a site 'flange' nor a body 'tool0' to place "
                     "the part's centre of gravity in: give the attach a \"payload\"");
  }
  const DataPtr home = MakeData(m);
  mj_kinematics(m, home.get());
  mj_comPos(m, home.get());
  const Eigen::Vector3d com_home = Eigen::Map<const Eigen::Vector3d>(home->subtree_com + 3 * body);
  const DataPtr d = MakeData(qm);
  now.SetArmQpos(q, d->qpos);
  mj_kinematics(qm, d.get());
  // Where the part is now relative to its home (rigid: any of its geoms tells).
  int geom = -1;
  for (int g = 0; g < m->ngeom && geom < 0; ++g) {
    if (base.original_body(g) == body ||
        (base.original_body(g) > 0 && IsInSubtree(m, base.original_body(g), body))) {
      geom = g;
    }
  }
  Pose moved;  // home -> now
  if (geom >= 0) moved = GeomPoseIn(d.get(), geom) * GeomPoseIn(home.get(), geom).Inverse();
  Pose flange;
  if (site >= 0) {
    flange.pos = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site);
    flange.rot =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
  } else {
    flange.pos = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * tool0);
    flange.rot =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * tool0);
  }
  const Eigen::Vector3d com_now = moved.rot * com_home + moved.pos;
  step->payload_mass = mass;
  // To the micrometre: what the kinematics adds below it is noise, not the part.
  step->payload_cog = (flange.rot.transpose() * (com_now - flange.pos) * 1e6).array().round() / 1e6;
}

}  // namespace

Pose LineTarget(const Scene& scene, const TaskSpecStep& step, const Pose& from) {
  const Pose offset = FromPendant(step.line);
  Pose to;
  switch (step.frame) {
    case LineFrame::kTool:
      to = from * offset;
      break;
    case LineFrame::kBase:
      to = step.relative ? Pose{from.pos + offset.pos, offset.rot * from.rot} : offset;
      break;
    case LineFrame::kWorld: {
      const Eigen::Matrix3d b = scene.base_pose().rot;
      to = step.relative ? Pose{from.pos + b.transpose() * offset.pos,
                                b.transpose() * offset.rot * b * from.rot}
                         : WorldToBase(scene, offset);
      break;
    }
  }
  return to;
}

TaskPlan PlanTask(const TaskSpec& task, const std::shared_ptr<const Scene>& scene,
                  const TaskPlanOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  TaskPlan out;
  PlannerOptions planner = options.planner;
  if (!options.padding_given) planner.padding = task.padding;
  TaskCertifyOptions certify;
  certify.padding = planner.padding;
  out.padding = planner.padding;
  const std::string default_planner =
      options.planner_name.empty() ? task.planner : options.planner_name;
  // Unknown planners are bad input before any work.
  for (const TaskSpecStep& s : task.steps) {
    if (s.kind == Kind::kMove) MakeSearchAlgorithm(s.planner.empty() ? default_planner : s.planner);
  }
  scene->RequireWithinLimits(task.start, task.path + ": the start", task.degrees);
  // The skeleton: every step's kind, outputs, sleeps and objects; moves and lines are filled in.
  out.motion.start = task.start;
  for (const TaskSpecStep& s : task.steps) {
    TaskMotionStep m;
    m.kind = s.kind;
    m.index = s.index;
    m.a = s.a;
    m.v = s.v;
    m.tool = s.tool;
    m.pin = s.pin;
    m.value = s.value;
    m.seconds = s.seconds;
    m.object = s.object;
    m.gripper = s.gripper;
    out.motion.steps.push_back(m);
  }
  TaskWorld world(scene, out.motion);
  JointVector q = task.start;
  // The world the program starts in: parts attached before the first motion are held.
  const std::size_t first_motion = world.FirstMotionStep();
  // One part carried at a time: the program sets the tool's payload with that part's.
  std::string carried;
  auto apply = [&](std::size_t i) {
    const TaskSpecStep& spec = task.steps[i];
    if (spec.kind == Kind::kAttach) {
      if (!carried.empty()) {
        throw InputError(task.path + ": " + StepName(spec.index, spec.kind) + ": '" + spec.object +
                         "' is attached while '" + carried +
                         "' is carried: the program sets the payload of one part at a time; "
                         "detach it first");
      }
      carried = spec.object;
      PartPayload(*scene, *world.SceneFor(i), spec, q, &out.motion.steps[i]);
    } else if (spec.kind == Kind::kDetach) {
      carried.clear();
    }
    world.Apply(i, q);
  };
  for (std::size_t i = 0; i < first_motion; ++i) apply(i);
  {
    CollisionChecker checker(world.SceneFor(first_motion), CheckerOptions{certify.padding});
    const std::vector<Contact> contacts = checker.Contacts(q);
    if (!contacts.empty()) {
      throw InputError(task.path + ": the start is in collision or within the padding: '" +
                       scene->GeomName(contacts[0].geom1) + "' and '" +
                       scene->GeomName(contacts[0].geom2) + "' are " +
                       std::to_string(contacts[0].dist * 1e3) + " mm apart");
    }
  }
  InverseKinematics ik(scene, scene->tcp());
  for (std::size_t i = 0; i < task.steps.size(); ++i) {
    const TaskSpecStep& spec = task.steps[i];
    TaskMotionStep& step = out.motion.steps[i];
    if (spec.kind != Kind::kMove && spec.kind != Kind::kLine) {
      if (i >= first_motion) apply(i);
      continue;
    }
    const std::shared_ptr<const Scene> here = world.SceneFor(i);
    TaskStepReport report;
    report.index = spec.index;
    report.kind = spec.kind;
    const auto plan_start = std::chrono::steady_clock::now();
    if (spec.kind == Kind::kMove) {
      PlanRequest request;
      request.planner = spec.planner.empty() ? default_planner : spec.planner;
      request.options = planner;
      JointVector goal = JointVector::Zero();
      if (spec.goal_pose) {
        request.goal_pose = GoalPoseRequest{*spec.goal_pose, spec.branch};
      } else {
        goal = *spec.goal;
        here->RequireWithinLimits(
            goal, task.path + ": steps[" + std::to_string(spec.index) + "] (move): the goal", true);
      }
      const PlanOutcome plan = Plan(here, q, goal, request);
      report.plan_ms = Ms(plan_start);
      report.planner = PlannerJson(request.planner, request.options);
      report.planner["stats"] = ToJson(plan.result);
      if (plan.result.status != PlanStatus::kSolved) {
        out.failure = StepName(spec.index, spec.kind) + ": " + ToString(plan.result.status) +
                      (plan.result.message.empty() ? "" : ": " + plan.result.message) +
                      (world.Carried().empty() ? "" : " (carrying the part)");
        out.reports.push_back(report);
        return out;
      }
      step.path = plan.result.path;
    } else {
      step.target = ToPendant(LineTarget(*here, spec, ik.Forward(q)));
      report.plan_ms = Ms(plan_start);
    }
    std::string refusal;
    const std::shared_ptr<const Scene> bounded = CertificationScene(world, i, step, q, &refusal);
    TaskStepCertificate c;
    if (bounded) {
      c = CertifyTaskStep(bounded, step, q, certify);
    } else {
      c.refusal = refusal;
    }
    report.certify_ms = c.certify_ms;
    out.reports.push_back(report);
    TaskStepCertificate recorded = c;
    recorded.carried = world.Carried();
    out.certificate.steps.push_back(recorded);
    if (!c.certified) {
      out.failure = StepName(spec.index, spec.kind) + ": " + c.refusal;
      out.certificate.failed_step = spec.index;
      out.certificate.refusal = out.failure;
      return out;
    }
    q = c.end;
  }
  out.certificate.certified = true;
  out.certificate.end = q;
  out.ok = true;
  out.total_ms = Ms(t0);
  out.certificate.certify_ms = 0;
  for (const TaskStepReport& r : out.reports) out.certificate.certify_ms += r.certify_ms;
  return out;
}

nlohmann::ordered_json StepCertificateJson(const TaskStepCertificate& c, const TaskStepReport& r) {
  nlohmann::ordered_json j;
  j["certified"] = c.certified;
  j["carried"] = c.carried;
  j["min_clearance"] = c.min_clearance;
  j["checks"] = c.checks;
  if (r.kind == Kind::kLine) {
    j["length_m"] = c.length;
    j["branch"] = c.branch;
    j["pieces"] = static_cast<int>(c.line.s.size()) - 1;
    j["max_deviation_rad"] = c.line.max_deviation;
    j["max_distance_deviation_m"] = c.line.max_distance_deviation;
    j["min_singular_value"] = c.line.min_singular_value;
    j["max_joint_speed"] = c.line.max_joint_speed;
    nlohmann::ordered_json end = nlohmann::ordered_json::array();
    for (int i = 0; i < kArmJoints; ++i) end.push_back(c.end[i]);
    j["end"] = end;
  } else {
    j["planner"] = r.planner;
  }
  return j;
}

TaskResultFile TaskResultOf(const TaskSpec& task, const Scene& scene, const TaskPlan& plan) {
  TaskResultFile f;
  f.task = task.path;
  f.scene = scene.path();
  f.scene_options = scene.options();
  f.padding = plan.padding;  // what was certified (a --padding override included)
  f.motion = plan.motion;
  // A move that could not be planned has a report but no certificate (PlanTask stops there).
  std::size_t next = 0;
  for (const TaskMotionStep& s : plan.motion.steps) {
    if ((s.kind == Kind::kMove || s.kind == Kind::kLine) && next < plan.certificate.steps.size() &&
        next < plan.reports.size()) {
      f.steps_extra.push_back(
          StepCertificateJson(plan.certificate.steps[next], plan.reports[next]));
      ++next;
    } else {
      f.steps_extra.push_back(nullptr);
    }
  }
  f.summary = {{"certified", plan.ok}, {"steps", plan.motion.steps.size()}};
  return f;
}

TaskVerification VerifyTask(const std::shared_ptr<const Scene>& scene, const TaskMotion& motion,
                            double padding, double start_tolerance) {
  TaskVerification out;
  TaskCertifyOptions o;
  o.padding = padding;
  out.certificate = CertifyTask(scene, motion, o);
  if (!out.certificate.certified) {
    out.refusal = out.certificate.refusal;
    return out;
  }
  if (start_tolerance > 0) {
    // The box in the world as the program starts: parts attached before the first motion are
    // held, and about a grasp bounded as the first step is certified.
    TaskWorld world(scene, motion);
    const std::size_t first = world.FirstMotionStep();
    for (std::size_t i = 0; i < first; ++i) world.Apply(i, motion.start);
    std::string refusal;
    std::shared_ptr<const Scene> start_scene =
        first < motion.steps.size()
            ? CertificationScene(world, first, motion.steps[first], motion.start, &refusal)
            : world.SceneFor(first);
    if (!start_scene) {
      out.refusal = refusal;
      return out;
    }
    CollisionChecker checker(start_scene, CheckerOptions{padding});
    const BoxCertificate box =
        CertifyBox(checker, motion.start, start_tolerance + kStartGuardMargin, padding);
    out.guard_certified = box.certified;
    if (!box.certified) {
      out.refusal = "the start guard's box (" + std::to_string(start_tolerance) +
                    " rad about the start) is not certified collision-free: lower the tolerance";
    }
  }
  return out;
}

ExportedTask ExportTask(const std::shared_ptr<const Scene>& scene, const TaskResultFile& result,
                        const std::string& name, double start_tolerance) {
  ExportedTask out;
  out.verification = VerifyTask(scene, result.motion, result.padding, start_tolerance);
  if (!out.verification.verified()) {
    out.refusal = out.verification.refusal;
    return out;
  }
  char padding[64];
  std::snprintf(padding, sizeof padding, "%.6g", result.padding);
  std::vector<std::string> header = {
      "urplan task program: certified collision-free with " + std::string(padding) +
          " m padding, lines continuously, carried parts included",
      "task: " + result.task,
      "scene: " + result.scene,
      "the TCP of the controller must match the model's TCP '" + result.scene_options.tcp +
          "' for the lines to be what was certified",
      std::string(kStartGuardHeader) + ScriptNumber(start_tolerance) + " rad",
      "movel: the TCP moves on the straight line to the target, its orientation turning about "
      "one fixed axis, at a (m/s^2) and v (m/s); t=0, r=0 (it stops at the target)"};
  // The files it was certified in (the model's identity): send --scene and task verify compare.
  const std::vector<std::string> identity = IdentityComments(scene->identity());
  header.insert(header.begin() + 3, identity.begin(), identity.end());
  const UrProgram program = TaskProgram(result.motion, name, start_tolerance, header);
  // The stamp binds the text to the scene it was certified in (send checks both).
  const std::string text = InsertStamp(WriteUrScript(program), "# the TCP of the controller");
  // Read back: what the controller will read is what was certified.
  double tolerance = 0.0;
  const TaskMotion back =
      TaskMotionOf(ParseUrScript(text, "the written program"), "the written program", &tolerance);
  if (!SameTaskMotion(back, result.motion) || tolerance != start_tolerance) {
    out.refusal = "the program read back differs from the certified motion";
    return out;
  }
  out.text = text;
  return out;
}

namespace {

// Distance along a trapezoid (accelerate at a to v, cruise, decelerate) of length `length` at
// time t, and its duration.
double TrapezoidDuration(double length, double a, double v) {
  if (length <= 0) return 0.0;
  if (length >= v * v / a) return v / a + length / v;
  return 2.0 * std::sqrt(length / a);
}
double TrapezoidDistance(double length, double a, double v, double t) {
  const double total = TrapezoidDuration(length, a, v);
  if (t <= 0) return 0.0;
  if (t >= total) return length;
  if (length >= v * v / a) {
    const double ta = v / a;
    if (t < ta) return 0.5 * a * t * t;
    if (t > total - ta) return length - 0.5 * a * (total - t) * (total - t);
    return 0.5 * v * ta + v * (t - ta);
  }
  const double half = 0.5 * total;
  return t < half ? 0.5 * a * t * t : length - 0.5 * a * (total - t) * (total - t);
}

}  // namespace

TaskTimeline MakeTaskTimeline(const std::shared_ptr<const Scene>& scene, const TaskMotion& motion) {
  TaskTimeline out;
  out.base = scene;
  out.ik = std::make_shared<InverseKinematics>(scene, scene->tcp());
  TaskWorld world(scene, motion);
  JointVector q = motion.start;
  double t = 0.0;
  for (std::size_t i = 0; i < motion.steps.size(); ++i) {
    const TaskMotionStep& step = motion.steps[i];
    world.Apply(i, q);
    out.scenes.push_back(world.SceneFor(i));
    TaskTimeline::Run run;
    double duration = 0.0;
    switch (step.kind) {
      case Kind::kMove: {
        run.path = step.path;
        if (!run.path.empty()) run.path.front() = q;
        run.move = step.move;
        duration = TimePath(run.path, step.move).duration;
        q = run.path.back();
        break;
      }
      case Kind::kLine: {
        LineOptions lo;
        lo.tool_speed = step.v;
        run.from = out.ik->Forward(q);
        run.to = FromPendant(step.target);
        const LinePath line = BuildLine(*out.ik, *scene, q, run.to, lo);
        if (!line.ok) {
          throw InputError("step " + std::to_string(step.index) + " (line): " + line.refusal);
        }
        run.branch = line.branch;
        run.path = {q};
        run.length = line.length > 0 ? line.length
                                     : RotationVector(run.from.rot.transpose() * run.to.rot).norm();
        run.a = step.a;
        run.v = step.v;
        duration = TrapezoidDuration(run.length, run.a, run.v);
        q = line.q.back();
        break;
      }
      case Kind::kSleep:
        run.path = {q};
        duration = step.seconds;
        break;
      default:
        run.path = {q};
        break;
    }
    out.runs.push_back(run);
    out.pieces.push_back({i, t, duration});
    t += duration;
  }
  out.duration = t;
  return out;
}

JointVector TaskTimeline::At(double t, std::size_t* step) const {
  t = std::clamp(t, 0.0, duration);
  std::size_t k = 0;
  // The last piece that has started by t (zero-length pieces at t included: their state shows).
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (pieces[i].start <= t) k = i;
  }
  // Prefer a piece that is running at t over a zero-length one that starts at its end.
  while (k > 0 && pieces[k].duration == 0 && pieces[k].start == t && pieces[k - 1].start < t &&
         pieces[k - 1].start + pieces[k - 1].duration > t) {
    --k;
  }
  if (step) *step = pieces[k].step;
  const Run& run = runs[k];
  const double local = t - pieces[k].start;
  const Kind kind =
      run.branch >= 0 ? Kind::kLine : (run.path.size() > 1 ? Kind::kMove : Kind::kSleep);
  if (kind == Kind::kMove) {
    const Timing timing = TimePath(run.path, run.move);
    // The segment running at `local`, and where along it.
    for (std::size_t s = 0; s + 1 < run.path.size(); ++s) {
      const double t0 = timing.time_from_start[s], t1 = timing.time_from_start[s + 1];
      if (local <= t1 || s + 2 == run.path.size()) {
        const MoveProfile profile = ProfileMove(run.path[s], run.path[s + 1], run.move);
        const double fraction = MoveFraction(profile, std::clamp(local - t0, 0.0, t1 - t0));
        return run.path[s] + fraction * (run.path[s + 1] - run.path[s]);
      }
    }
    return run.path.back();
  }
  if (kind == Kind::kLine) {
    const double s =
        run.length > 0 ? TrapezoidDistance(run.length, run.a, run.v, local) / run.length : 1.0;
    JointVector q;
    if (LineJoints(*ik, run.from, run.to, run.branch, run.path.front(), s, &q)) return q;
    return run.path.front();
  }
  return run.path.front();
}

}  // namespace urplan
