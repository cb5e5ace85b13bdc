// The differential soundness harness for tasks (issue 35): random carried parts (a body with
// child bodies, random geom types, contype 0 with explicit <pair>s, <exclude>s of its bodies),
// held from the start (the task's first step is its attach), random obstacles about it, and
// random steps: lines in the tool or world frame (turns up to nearly pi, and within a hair of the
// refusal margin), and joint moves. Every step urplan certifies, and the start guard's box, is
// judged by MuJoCo itself on a model where the part is what MuJoCo would make of it, a body
// inside the TCP's body: mj_kinematics + mj_collision at margin 0, densely. MuJoCo's parent
// filter skips part vs the link above the TCP's, which urplan checks: the judge asks less, so a
// contact it finds is a false certificate. CI runs a slice; URPLAN_TASK_SOUNDNESS_MODELS and
// URPLAN_TASK_SOUNDNESS_STEPS run more (the closing note's long run), URPLAN_TASK_SOUNDNESS_SEED
// another set.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "src/app/task.h"
#include "src/certify/task_certifier.h"
#include "src/collision/collision_checker.h"
#include "src/edit/mjcf_file.h"
#include "src/kinematics/inverse_kinematics.h"
#include "src/kinematics/line_path.h"
#include "src/model/task_file.h"
#include "tests/harness_random.h"
#include "tests/mujoco_judge.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::Rng;
using Kind = TaskMotionStep::Kind;

using testing::Chance;
using testing::Pick;
using testing::Uniform;

std::string Vec(const Eigen::Vector3d& v) {
  return Number(v[0]) + " " + Number(v[1]) + " " + Number(v[2]);
}
std::string Quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return Number(q.w()) + " " + Number(q.x()) + " " + Number(q.y()) + " " + Number(q.z());
}
Eigen::Matrix3d RandomRotation(Rng& rng, double max_angle) {
  Eigen::Vector3d axis(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
  if (axis.norm() < 1e-6) axis = Eigen::Vector3d::UnitZ();
  return Eigen::AngleAxisd(Uniform(rng, 0, max_angle), axis.normalized()).toRotationMatrix();
}

// A random geom's XML (type, size, local pose) named `name`, with its collision masks.
std::string RandomGeom(Rng& rng, const std::string& name, const Eigen::Vector3d& pos,
                       bool collides) {
  const std::string masks =
      collides ? " contype=\"1\" conaffinity=\"1\"" : " contype=\"0\" conaffinity=\"0\"";
  const std::string where =
      " pos=\"" + Vec(pos) + "\" quat=\"" + Quat(RandomRotation(rng, kPi)) + "\"";
  switch (Pick(rng, 3)) {
    case 0:
      return "<geom name=\"" + name + "\" type=\"box\" size=\"" +
             Number(Uniform(rng, 0.006, 0.02)) + " " + Number(Uniform(rng, 0.006, 0.02)) + " " +
             Number(Uniform(rng, 0.006, 0.02)) + "\"" + where + masks + "/>";
    case 1:
      return "<geom name=\"" + name + "\" type=\"sphere\" size=\"" +
             Number(Uniform(rng, 0.006, 0.02)) + "\"" + where + masks + "/>";
    default:
      return "<geom name=\"" + name + "\" type=\"capsule\" size=\"" +
             Number(Uniform(rng, 0.004, 0.012)) + " " + Number(Uniform(rng, 0.005, 0.025)) + "\"" +
             where + masks + "/>";
  }
}

struct Tally {
  int models = 0, refused_models = 0;
  long long steps_certified = 0, steps_refused = 0, lines_certified = 0, moves_certified = 0;
  long long near_pi_refused = 0, near_pi_certified = 0, child_bodies = 0, explicit_pairs = 0;
  long long contype0 = 0, excludes = 0, boxes = 0, boxes_certified = 0, samples = 0;
  long long false_certificates = 0;
  std::vector<std::string> failures;
};

constexpr double kPadding = 0.0005;
// MuJoCo's narrow phase and urplan's bound agree to well below this at contact.
constexpr double kTolerance = 1e-6;

void RunModel(Rng& rng, int steps, Tally* t) {
  ++t->models;
  testing::TempDir dir;
  dir.Write("ur5_common.xml", testing::ReadSource("mjcf/ur5/ur5_common.xml"));
  const std::string arm = testing::ReadSource("mjcf/ur5/ur5_arm.xml");
  dir.Write("ur5_arm.xml", arm);
  std::string cell = testing::ReadSource("mjcf/scenes/pick_place.xml");
  cell.replace(cell.find("../ur5/ur5_common.xml"), 21, "ur5_common.xml");
  cell.replace(cell.find("../ur5/ur5_arm.xml"), 18, "ur5_arm.xml");
  {
    const std::size_t a = cell.find("    <body name=\"part\"");
    const std::size_t b = cell.find("</body>", a) + 7;
    cell.erase(a, b - a);
  }
  // The start: near the example's pose above the part, the tool down; valid without a part.
  const std::shared_ptr<const Scene> bare = Scene::Load(dir.Write("bare.xml", cell));
  InverseKinematics bare_ik(bare, bare->tcp());
  const JointVector above =
      (JointVector() << -263.1646, -85.4434, 82.5962, -87.1528, -90.0, -150.6646).finished() *
      (kPi / 180);
  JointVector q0 = above;
  {
    CollisionChecker checker(bare, CheckerOptions{0.02});
    for (int tries = 0; tries < 50; ++tries) {
      JointVector q = above;
      for (int i = 0; i < kArmJoints; ++i) q[i] += Uniform(rng, -0.4, 0.4);
      if (checker.IsValid(q)) {
        q0 = q;
        break;
      }
    }
  }
  // The part, held below the tool's capsule: its body's pose in the world and in tool0's frame.
  const DataPtr d = MakeData(bare->model());
  mju_copy(d->qpos, bare->model()->qpos0, bare->model()->nq);
  bare->SetArmQpos(q0, d->qpos);
  mj_kinematics(bare->model(), d.get());
  const int tool0 = mj_name2id(bare->model(), mjOBJ_BODY, "tool0");
  const Eigen::Vector3d tool_pos(d->xpos + 3 * tool0);
  const Eigen::Matrix3d tool_rot =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * tool0);
  const double hz = Uniform(rng, 0.01, 0.03);
  const Eigen::Vector3d local_pos(Uniform(rng, -0.01, 0.01), Uniform(rng, -0.01, 0.01),
                                  0.18 + 0.002 + hz + Uniform(rng, 0, 0.01));
  const Eigen::Matrix3d local_rot =
      Eigen::AngleAxisd(Uniform(rng, -kPi, kPi), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<std::string> part_geoms = {"part_main"}, part_bodies = {"part"};
  const bool main_collides = !Chance(rng, 0.3);
  t->contype0 += main_collides ? 0 : 1;
  std::string inner = "<geom name=\"part_main\" type=\"box\" size=\"" +
                      Number(Uniform(rng, 0.01, 0.03)) + " " + Number(Uniform(rng, 0.01, 0.03)) +
                      " " + Number(hz) + "\"" +
                      (main_collides ? "" : " contype=\"0\" conaffinity=\"0\"") + "/>";
  const int children = Pick(rng, 3);
  t->child_bodies += children;
  for (int c = 0; c < children; ++c) {
    const std::string body = "part_child" + std::to_string(c);
    const std::string geom = "part_fin" + std::to_string(c);
    const bool collides = !Chance(rng, 0.3);
    t->contype0 += collides ? 0 : 1;
    const Eigen::Vector3d at(Uniform(rng, -0.05, 0.05), Uniform(rng, -0.05, 0.05),
                             Uniform(rng, -0.02, 0.06));
    inner += "<body name=\"" + body + "\" pos=\"" + Vec(at) + "\" quat=\"" +
             Quat(RandomRotation(rng, kPi)) + "\">" +
             RandomGeom(rng, geom, Eigen::Vector3d::Zero(), collides) + "</body>";
    part_geoms.push_back(geom);
    part_bodies.push_back(body);
  }
  // Obstacles about the start's part: boxes and capsules, 5 to 25 cm away.
  const Eigen::Vector3d part_world = tool_pos + tool_rot * local_pos;
  std::string obstacles;
  std::vector<std::string> obstacle_names = {"obs_post", "obs_table", "pick_stand"};
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d dir3(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -0.5, 1));
    const Eigen::Vector3d at = part_world + dir3.normalized() * Uniform(rng, 0.05, 0.25);
    const std::string name = "rnd_" + std::to_string(k);
    obstacles += "    " + RandomGeom(rng, name, at, true) + "\n";
    obstacle_names.push_back(name);
  }
  std::string contact;
  if (Chance(rng, 0.6)) {
    ++t->explicit_pairs;
    contact += "<pair geom1=\"" + part_geoms[Pick(rng, static_cast<int>(part_geoms.size()))] +
               "\" geom2=\"" + obstacle_names[Pick(rng, static_cast<int>(obstacle_names.size()))] +
               "\"/>";
  }
  if (Chance(rng, 0.3)) {
    ++t->excludes;
    const char* others[] = {"world", "forearm_link", "upper_arm_link", "wrist_1_link"};
    contact += "<exclude body1=\"" + part_bodies[Pick(rng, static_cast<int>(part_bodies.size()))] +
               "\" body2=\"" + others[Pick(rng, 4)] + "\"/>";
  }
  if (!contact.empty()) contact = "  <contact>" + contact + "</contact>\n";
  const std::string part_world_xml = "    <body name=\"part\" pos=\"" + Vec(part_world) +
                                     "\" quat=\"" + Quat(tool_rot * local_rot) + "\">" + inner +
                                     "</body>\n";
  std::string scene_xml = cell;
  scene_xml.replace(scene_xml.rfind("  </worldbody>"), 0, obstacles + part_world_xml);
  scene_xml.replace(scene_xml.rfind("</mujoco>"), 0, contact);
  // The judge: the same cell with the part a body inside tool0.
  std::string judge_arm = arm;
  const std::string flange = "<site name=\"flange\" pos=\"0 0 0\"/>";
  judge_arm.replace(judge_arm.find(flange), 0,
                    "<body name=\"part\" pos=\"" + Vec(local_pos) + "\" quat=\"" + Quat(local_rot) +
                        "\">" + inner + "</body>");
  dir.Write("judge_arm.xml", judge_arm);
  std::string judge_xml = cell;
  judge_xml.replace(judge_xml.find("ur5_arm.xml"), 11, "judge_arm.xml");
  judge_xml.replace(judge_xml.rfind("  </worldbody>"), 0, obstacles);
  judge_xml.replace(judge_xml.rfind("</mujoco>"), 0, contact);

  std::shared_ptr<const Scene> scene, judge_scene;
  try {
    scene = Scene::Load(dir.Write("cell.xml", scene_xml));
    judge_scene = Scene::Load(dir.Write("judge.xml", judge_xml));
  } catch (const InputError& e) {
    ++t->refused_models;
    return;
  }
  testing::MujocoJudge judge(*judge_scene);
  InverseKinematics ik(scene, scene->tcp());

  TaskMotion motion;
  motion.start = q0;
  TaskMotionStep attach;
  attach.kind = Kind::kAttach;
  attach.index = 0;
  attach.object = "part";
  attach.gripper = {"tool0"};
  motion.steps.push_back(attach);
  TaskMotionStep placeholder;
  placeholder.kind = Kind::kLine;
  placeholder.index = 1;
  motion.steps.push_back(placeholder);
  TaskWorld world(scene, motion);
  world.Apply(0, q0);
  const std::shared_ptr<const Scene> carried = world.SceneFor(1);
  {
    CollisionChecker checker(carried, CheckerOptions{kPadding});
    if (!checker.IsValid(q0) || judge.Depth(q0) < std::numeric_limits<double>::infinity()) {
      ++t->refused_models;  // the start is not valid with the part held
      return;
    }
  }
  motion.steps.pop_back();
  auto report = [&](const std::string& what, double depth) {
    ++t->false_certificates;
    t->failures.push_back("model " + std::to_string(t->models) + ": " + what + " certified, " +
                          "MuJoCo finds contact " + Number(depth * 1e3) + " mm deep\n" + scene_xml);
  };
  TaskCertifyOptions options;
  options.padding = kPadding;
  JointVector q = q0;
  int accepted = 0;
  for (int attempt = 0; attempt < 4 * steps && accepted < steps; ++attempt) {
    TaskMotionStep step;
    step.index = static_cast<int>(motion.steps.size());
    bool near_pi = false;
    if (Chance(rng, 0.65)) {
      step.kind = Kind::kLine;
      step.a = 0.5;
      step.v = 0.1;
      TaskSpecStep spec;
      spec.kind = Kind::kLine;
      spec.frame = Chance(rng, 0.5) ? LineFrame::kTool : LineFrame::kWorld;
      spec.relative = true;
      Eigen::Vector3d turn(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
      double angle = Uniform(rng, 0, 0.8);
      if (Chance(rng, 0.2)) {
        near_pi = true;
        // Either side of the refusal margin, by up to 1 mrad.
        angle = kPi - kLineTurnTieMargin + Uniform(rng, -1e-3, 1e-3);
        if (Chance(rng, 0.5)) turn = Eigen::Vector3d::UnitZ();
      }
      turn = turn.normalized() * angle;
      const double reach = near_pi ? 0.0 : 0.08;
      spec.line = {Uniform(rng, -reach, reach),
                   Uniform(rng, -reach, reach),
                   Uniform(rng, -reach, reach),
                   turn[0],
                   turn[1],
                   turn[2]};
      step.target = ToPendant(LineTarget(*scene, spec, ik.Forward(q)));
    } else {
      step.kind = Kind::kMove;
      JointVector goal = q;
      for (int i = 0; i < kArmJoints; ++i) goal[i] += Uniform(rng, -0.3, 0.3);
      step.path = {q, goal};
    }
    const TaskStepCertificate c = CertifyTaskStep(carried, step, q, options);
    if (!c.certified) {
      ++t->steps_refused;
      if (near_pi && c.refusal.find("of pi") != std::string::npos) ++t->near_pi_refused;
      continue;
    }
    ++t->steps_certified;
    ++accepted;
    if (near_pi) ++t->near_pi_certified;
    double worst = std::numeric_limits<double>::infinity();
    if (step.kind == Kind::kMove) {
      ++t->moves_certified;
      worst = judge.SegmentDepth(q, c.end);
    } else {
      ++t->lines_certified;
      const Pose from = ik.Forward(q), to = FromPendant(step.target);
      const double length = (to.pos - from.pos).norm();
      const double rot = RotationVector(from.rot.transpose() * to.rot).norm();
      const int n = 50 + static_cast<int>(std::ceil(length / 2e-4 + rot / 3e-4));
      JointVector near = q;
      for (int k = 0; k <= n; ++k) {
        JointVector at;
        if (!LineJoints(ik, from, to, c.branch, near, static_cast<double>(k) / n, &at)) {
          t->failures.push_back("a certified line has no joints at s = " +
                                Number(static_cast<double>(k) / n));
          ++t->false_certificates;
          break;
        }
        worst = std::min(worst, judge.Depth(at));
        near = at;
      }
      // The end the next step starts from is the certified path's, on every joint.
      if ((near - c.end).cwiseAbs().maxCoeff() > 1e-6) {
        ++t->false_certificates;
        t->failures.push_back("a line's certified end differs from its path's end by " +
                              Number((near - c.end).cwiseAbs().maxCoeff()) + " rad");
      }
    }
    if (worst < -kTolerance) report(std::string(TaskStepKindName(step.kind)) + " step", worst);
    motion.steps.push_back(step);
    q = c.end;
  }
  // The whole task again, as task verify runs it, with its start guard's box: every box point
  // judged with the part held.
  const TaskCertificate whole = CertifyTask(scene, motion, options);
  if (!whole.certified) {
    ++t->false_certificates;
    t->failures.push_back("the task of accepted steps is refused: " + whole.refusal);
    return;
  }
  const double tolerance = Uniform(rng, 0.002, 0.02);
  ++t->boxes;
  const TaskVerification v = VerifyTask(scene, motion, kPadding, tolerance);
  if (v.guard_certified) {
    ++t->boxes_certified;
    const double h = tolerance + 1e-4;
    for (int k = 0; k < 300; ++k) {
      JointVector p = q0;
      for (int i = 0; i < kArmJoints; ++i)
        p[i] += k < 64 ? ((k >> i) & 1 ? h : -h) : Uniform(rng, -h, h);
      const double depth = judge.Depth(p);
      if (depth < -kTolerance) report("start guard box of " + Number(tolerance) + " rad", depth);
    }
  }
  t->samples = judge.samples();
}

TEST(TaskSoundnessHarness, NoTaskCertificateMuJoCoContradictsWithRandomCarriedParts) {
  const int models = testing::CaseCount("URPLAN_TASK_SOUNDNESS_MODELS", 4, 1);
  const int steps = testing::CaseCount("URPLAN_TASK_SOUNDNESS_STEPS", 6, 3);
  const char* seed_env = std::getenv("URPLAN_TASK_SOUNDNESS_SEED");
  Rng rng(seed_env ? std::strtoull(seed_env, nullptr, 10) : 35);
  Tally t;
  long long samples = 0;
  // Models refused at load or start (a random start can put the part in an obstacle) do not
  // count: as many are generated as it takes for `models` to be judged.
  for (int i = 0; t.models - t.refused_models < models && i < 10 * models; ++i) {
    RunModel(rng, steps, &t);
    samples += t.samples;
    t.samples = 0;
  }
  std::printf(
      "[ task soundness] %d models (%d refused at load or start), %lld child bodies, %lld "
      "contype-0 geoms, %lld explicit pairs, %lld excludes; steps certified %lld (lines %lld, "
      "moves %lld), refused %lld; turns near pi refused %lld, certified %lld; start boxes "
      "%lld/%lld; %lld MuJoCo samples; false certificates: %lld\n",
      t.models, t.refused_models, t.child_bodies, t.contype0, t.explicit_pairs, t.excludes,
      t.steps_certified, t.lines_certified, t.moves_certified, t.steps_refused, t.near_pi_refused,
      t.near_pi_certified, t.boxes_certified, t.boxes, samples, t.false_certificates);
  for (const std::string& f : t.failures) ADD_FAILURE() << f;
  EXPECT_EQ(t.false_certificates, 0);
  EXPECT_GT(t.steps_certified, 0);
}

}  // namespace
}  // namespace urplan
