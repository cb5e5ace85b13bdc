// Tasks (issue 26): lines certified continuously, parts carried and released, the program read
// back, and bad task files refused naming the step.
#include "src/app/task.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "src/certify/task_certifier.h"
#include "src/collision/collision_checker.h"
#include "src/io/task_program.h"
#include "src/kinematics/line_path.h"
#include "src/model/task_file.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using Kind = TaskMotionStep::Kind;
using testing::CliResult;
using testing::RunCli;

JointVector Deg(std::initializer_list<double> d) {
  JointVector q;
  int i = 0;
  for (const double x : d) q[i++] = DegToRad(x);
  return q;
}

class Task : public ::testing::Test {
 protected:
  std::string task_path_ = testing::SourcePath("mjcf/tasks/pick_place.json");
  TaskSpec spec_ = LoadTask(task_path_);
  std::shared_ptr<const Scene> scene_ = Scene::Load(spec_.scene_path, spec_.scene_options);
  InverseKinematics ik_{scene_, scene_->tcp()};
  // Above the part, the tool pointing down (the example's first goal).
  JointVector above_part_ = Deg({-263.1646, -85.4434, 82.5962, -87.1528, -90.0, -150.6646});

  // The line steps of a motion get their targets from where the arm is: resolve them in order.
  TaskMotion Resolve(const JointVector& start, const std::vector<TaskSpecStep>& specs) const {
    TaskMotion m;
    m.start = start;
    JointVector q = start;
    for (const TaskSpecStep& spec : specs) {
      TaskMotionStep s;
      s.kind = spec.kind;
      s.index = static_cast<int>(m.steps.size());
      s.object = spec.object;
      s.gripper = spec.gripper;
      if (spec.kind == Kind::kLine) {
        s.a = 0.5;
        s.v = 0.1;
        s.target = ToPendant(LineTarget(*scene_, spec, ik_.Forward(q)));
        LineOptions lo;
        lo.tool_speed = s.v;
        const LinePath line =
            BuildLine(const_cast<InverseKinematics&>(ik_), *scene_, q, FromPendant(s.target), lo);
        EXPECT_TRUE(line.ok) << line.refusal;
        if (line.ok) q = line.q.back();
      }
      m.steps.push_back(s);
    }
    return m;
  }
  static TaskSpecStep WorldLine(double x, double y, double z) {
    TaskSpecStep s;
    s.kind = Kind::kLine;
    s.frame = LineFrame::kWorld;
    s.relative = true;
    s.line = {x, y, z, 0, 0, 0};
    return s;
  }
  static TaskSpecStep Attach() {
    TaskSpecStep s;
    s.kind = Kind::kAttach;
    s.object = "part";
    s.gripper = {"tool0"};
    return s;
  }
};

TEST_F(Task, TheExamplePlansAndCertifiesEveryStepWithThePartCarried) {
  TaskPlanOptions options;
  options.planner.seed = spec_.seed;
  const TaskPlan plan = PlanTask(spec_, scene_, options);
  ASSERT_TRUE(plan.ok) << plan.failure;
  ASSERT_EQ(plan.motion.steps.size(), spec_.steps.size());
  // Motion steps: 0 move, 1 line, 5 line (part), 6 move (part), 7 line (part), 11 line, 12 move.
  ASSERT_EQ(plan.certificate.steps.size(), 7u);
  const std::vector<bool> carried = {false, false, true, true, true, false, false};
  for (std::size_t i = 0; i < carried.size(); ++i) {
    EXPECT_TRUE(plan.certificate.steps[i].certified) << i;
    EXPECT_EQ(plan.certificate.steps[i].carried.size(), carried[i] ? 1u : 0u) << i;
  }
  // The whole motion re-certifies from scratch, and the same seed gives the same result.
  const TaskVerification v = VerifyTask(scene_, plan.motion, spec_.padding, 0.01);
  EXPECT_TRUE(v.verified()) << v.refusal;
  const TaskPlan again = PlanTask(spec_, scene_, options);
  EXPECT_EQ(TaskResultJson(TaskResultOf(spec_, *scene_, plan)).dump(),
            TaskResultJson(TaskResultOf(spec_, *scene_, again)).dump());
}

TEST_F(Task, ALineIsCertifiedContinuouslyAndItsJointPathChecksDensely) {
  CollisionChecker checker(scene_, CheckerOptions{0.001});
  const Pose from = ik_.Forward(above_part_);
  Pose to = from;
  to.pos.z() -= 0.10;  // down, stopping 36 mm above the part's top
  to.rot = from.rot * RotationFromVector({0, 0, 0.3});
  const LinePath line = BuildLine(ik_, *scene_, above_part_, to);
  ASSERT_TRUE(line.ok) << line.refusal;
  const LineCertificate c = CertifyLine(checker, ik_, from, to, line, {});
  ASSERT_TRUE(c.certified) << c.refusal;
  EXPECT_GT(c.max_deviation, 0.0);
  EXPECT_LT(c.max_distance_deviation, 0.001);
  // Densely: <= 0.05 degrees in joints and <= 0.5 mm along the TCP between samples, MuJoCo's
  // margin-0 test at every one, the TCP on the line, and the curve inside each piece's tube.
  CollisionChecker exact(scene_, CheckerOptions{0.0});
  int samples = 0;
  for (std::size_t p = 0; p + 1 < c.s.size(); ++p) {
    const double sa = c.s[p], sb = c.s[p + 1];
    const double joint_step = (c.q[p + 1] - c.q[p]).cwiseAbs().maxCoeff();
    const int n = std::max(2, static_cast<int>(std::ceil(std::max(
                                  joint_step / DegToRad(0.05), (sb - sa) * line.length / 0.0005))));
    for (int k = 0; k <= n; ++k) {
      const double s = sa + (sb - sa) * k / n;
      JointVector q;
      ASSERT_TRUE(LineJoints(ik_, from, to, line.branch, c.q[p], s, &q));
      ASSERT_TRUE(exact.IsValid(q)) << "s = " << s;
      const Pose want = LinePose(from, to, s), got = ik_.Forward(q);
      ASSERT_LT((got.pos - want.pos).norm(), 1e-4);
      const JointVector chord = c.q[p] + (c.q[p + 1] - c.q[p]) * ((s - sa) / (sb - sa));
      ASSERT_LE((q - chord).norm(), c.max_deviation + 1e-12) << "s = " << s;
      ++samples;
    }
  }
  EXPECT_GT(samples, 200);
}

TEST_F(Task, LinesIntoASingularityOrOutOfReachAreRefusedWithWhere) {
  // Wrist 2 turned to 0: the wrist's axes align at the line's end.
  JointVector singular = above_part_;
  singular[4] = 0.0;
  TaskMotionStep step;
  step.kind = Kind::kLine;
  step.a = 0.5;
  step.v = 0.1;
  step.target = ToPendant(ik_.Forward(singular));
  const TaskStepCertificate c = CertifyTaskStep(scene_, step, above_part_, {});
  ASSERT_FALSE(c.certified);
  EXPECT_THAT(c.refusal, HasSubstr("singular"));
  EXPECT_THAT(c.refusal, HasSubstr("at s = "));
  // 2 m outward: out of reach (or too fast as the arm stretches), where it happens.
  Pose far = ik_.Forward(above_part_);
  far.pos += 2.0 * Eigen::Vector3d(far.pos.x(), far.pos.y(), 0).normalized();
  step.target = ToPendant(far);
  const TaskStepCertificate d = CertifyTaskStep(scene_, step, above_part_, {});
  ASSERT_FALSE(d.certified);
  EXPECT_THAT(d.refusal, HasSubstr("at s = "));
}

TEST_F(Task, ThePartIsCheckedWhereItIsCarriedAndReleased) {
  // Approach the part, grasp it, lift it, then go over the post at a height where the tool
  // clears the post but the part, 60 mm below the TCP, does not.
  const double over = 0.575 - 0.30;
  std::vector<TaskSpecStep> specs = {WorldLine(0, 0, -0.1059), Attach(), WorldLine(0, 0, 0.1059),
                                     WorldLine(0.10, 0.20, over), WorldLine(0, 0.40, 0)};
  const TaskMotion through = Resolve(above_part_, specs);
  const TaskCertificate refused = CertifyTask(scene_, through);
  ASSERT_FALSE(refused.certified);
  EXPECT_EQ(refused.failed_step, 4);
  EXPECT_THAT(refused.refusal, HasSubstr("part_block"));
  EXPECT_THAT(refused.refusal, HasSubstr("obs_post"));
  // Without the part the arm passes: it is the part that collides.
  std::vector<TaskSpecStep> arm_only = {WorldLine(0, 0, -0.05), WorldLine(0, 0, 0.05),
                                        WorldLine(0.10, 0.20, over), WorldLine(0, 0.40, 0)};
  const TaskCertificate arm = CertifyTask(scene_, Resolve(above_part_, arm_only));
  EXPECT_TRUE(arm.certified) << arm.refusal;
  // Around the post (a detour) the part passes too.
  specs[3] = WorldLine(-0.12, 0.20, over);  // around the post, nearer the base
  const TaskCertificate detour = CertifyTask(scene_, Resolve(above_part_, specs));
  EXPECT_TRUE(detour.certified) << detour.refusal;

  // The carried scene: the part pairs with the post and the arm, never with the gripper (tool0).
  TaskWorld world(scene_, through);
  world.Apply(1, refused.steps[0].end);  // attach where the approach ends
  const std::shared_ptr<const Scene> carried = world.SceneFor(2);
  const int part = mj_name2id(carried->model(), mjOBJ_GEOM, "part_block");
  const int tool0 = mj_name2id(carried->model(), mjOBJ_BODY, "tool0");
  bool with_post = false, with_arm = false, with_gripper = false;
  for (const GeomPair& p : carried->collision_pairs()) {
    if (p.geom1 != part && p.geom2 != part) continue;
    const int other = p.geom1 == part ? p.geom2 : p.geom1;
    const std::string name = carried->GeomName(other);
    with_post |= name == "obs_post";
    with_arm |= name == "forearm_col";
    with_gripper |= carried->model()->geom_bodyid[other] == tool0;
  }
  EXPECT_TRUE(with_post);
  EXPECT_TRUE(with_arm);
  EXPECT_FALSE(with_gripper);
}

TEST_F(Task, AfterDetachThePartIsAnObstacleWhereItWasReleased) {
  TaskPlanOptions options;
  const TaskPlan plan = PlanTask(spec_, scene_, options);
  ASSERT_TRUE(plan.ok) << plan.failure;
  TaskWorld world(scene_, plan.motion);
  JointVector q = plan.motion.start;
  std::size_t next = 0;
  for (std::size_t i = 0; i < plan.motion.steps.size(); ++i) {
    if (plan.motion.steps[i].kind == Kind::kMove || plan.motion.steps[i].kind == Kind::kLine) {
      q = plan.certificate.steps[next++].end;
    } else {
      world.Apply(i, q);
    }
  }
  // After the last step (home): the part on the place stand, 4 mm above its top, checked
  // against the arm again (tool0 included: the retreat is over).
  const std::shared_ptr<const Scene> after = world.SceneFor(plan.motion.steps.size());
  const int part = mj_name2id(after->model(), mjOBJ_GEOM, "part_block");
  EXPECT_EQ(after->geom_role(part), GeomRole::kEnvironment);
  CollisionChecker checker(after);
  checker.Place(q);
  const double* pos = checker.data()->geom_xpos + 3 * part;
  EXPECT_NEAR(pos[0], 0.35, 2e-3);
  EXPECT_NEAR(pos[1], 0.40, 2e-3);
  EXPECT_NEAR(pos[2], 0.134, 2e-3);
  const int tool0 = mj_name2id(after->model(), mjOBJ_BODY, "tool0");
  bool with_tool = false;
  for (const GeomPair& p : after->collision_pairs()) {
    if ((p.geom1 == part || p.geom2 == part) &&
        after->model()->geom_bodyid[p.geom1 == part ? p.geom2 : p.geom1] == tool0) {
      with_tool = true;
    }
  }
  EXPECT_TRUE(with_tool);
}

TEST_F(Task, TheProgramReadsBackAsCertifiedAndAnEditIsRefused) {
  TaskPlanOptions options;
  const TaskPlan plan = PlanTask(spec_, scene_, options);
  ASSERT_TRUE(plan.ok) << plan.failure;
  const TaskResultFile result = TaskResultOf(spec_, *scene_, plan);
  // The result file reads back to the same motion.
  const TaskResultFile back = ParseTaskResult(TaskResultJson(result).dump(), "result.json");
  EXPECT_TRUE(SameTaskMotion(back.motion, plan.motion));
  const ExportedTask exported = ExportTask(scene_, back, "urplan_task", 0.01);
  ASSERT_FALSE(exported.text.empty()) << exported.refusal;
  EXPECT_THAT(exported.text, HasSubstr("movel(p["));
  EXPECT_THAT(exported.text, HasSubstr("set_tool_digital_out(0, True)"));
  EXPECT_THAT(exported.text, HasSubstr("# urplan: step 4 attach part gripper tool0"));
  double tolerance = 0;
  const TaskMotion read =
      TaskMotionOf(ParseUrScript(exported.text, "p.script"), "p.script", &tolerance);
  EXPECT_TRUE(SameTaskMotion(read, plan.motion));
  EXPECT_EQ(tolerance, 0.01);
  // Every movel target and its parameters as certified.
  for (std::size_t i = 0; i < read.steps.size(); ++i) {
    if (read.steps[i].kind != Kind::kLine) continue;
    EXPECT_EQ(read.steps[i].target, plan.motion.steps[i].target);
    EXPECT_EQ(read.steps[i].v, 0.1);
    EXPECT_EQ(read.steps[i].a, 0.5);
  }
  // Edits: a movel's speed, a removed attach marker, a statement outside a step.
  std::string faster = exported.text;
  faster.replace(faster.find("v=0.1,"), 6, "v=0.2,");
  EXPECT_FALSE(SameTaskMotion(
      TaskMotionOf(ParseUrScript(faster, "p.script"), "p.script", &tolerance), plan.motion));
  // The attach's marker alone removed: its payload line is then a statement the sleep before
  // does not hold. Marker and payload removed: a detach of a part never attached.
  std::string no_marker = exported.text;
  const std::size_t marker = no_marker.find("  # urplan: step 4 attach");
  no_marker.erase(marker, no_marker.find('\n', marker) + 1 - marker);
  EXPECT_THROW(TaskMotionOf(ParseUrScript(no_marker, "p.script"), "p.script", &tolerance),
               InputError);
  std::string no_attach = no_marker;
  const std::size_t payload = no_attach.find("  set_target_payload(urplan_tool_mass + (");
  ASSERT_NE(payload, std::string::npos);
  no_attach.erase(payload, no_attach.find('\n', payload) + 1 - payload);
  const TaskMotion without =
      TaskMotionOf(ParseUrScript(no_attach, "p.script"), "p.script", &tolerance);
  EXPECT_FALSE(SameTaskMotion(without, plan.motion));
  EXPECT_THROW(CertifyTask(scene_, without), InputError);  // a detach of a part never attached
  // The payload: the part's MJCF mass, its centre of gravity in the flange frame (the part sits
  // on the tool axis, beyond the TCP), added to the tool's read at the start, set back after.
  const TaskMotionStep& attach = plan.motion.steps[4];
  ASSERT_EQ(attach.kind, Kind::kAttach);
  EXPECT_GT(attach.payload_mass, 0.0);
  EXPECT_EQ(attach.payload_mass,
            scene_->model()->body_subtreemass[mj_name2id(scene_->model(), mjOBJ_BODY, "part")]);
  EXPECT_NEAR(attach.payload_cog.head<2>().norm(), 0.0, 1e-5);
  EXPECT_GT(attach.payload_cog.z(), 0.15);
  EXPECT_THAT(exported.text, HasSubstr("  urplan_tool_mass = get_target_payload()\n  "
                                       "urplan_tool_cog = get_target_payload_cog()\n"));
  EXPECT_THAT(exported.text, HasSubstr(PayloadLine(attach.payload_mass, attach.payload_cog)));
  EXPECT_THAT(exported.text, HasSubstr("set_target_payload(urplan_tool_mass, urplan_tool_cog)"));
  // An edited payload (another mass) is refused as a statement urplan did not write... unless
  // rewritten whole, which the stamp then refuses; its numbers alone change the motion.
  std::string heavier = exported.text;
  const std::string mass = "(" + ScriptNumber(attach.payload_mass) + ")";
  for (std::size_t k = heavier.find(mass); k != std::string::npos; k = heavier.find(mass, k)) {
    heavier.replace(k, mass.size(), "(2.5)");
  }
  EXPECT_FALSE(SameTaskMotion(
      TaskMotionOf(ParseUrScript(heavier, "p.script"), "p.script", &tolerance), plan.motion));
  std::string half_edited = exported.text;
  half_edited.replace(half_edited.find(mass), mass.size(), "(2.5)");
  EXPECT_THROW(ParseUrScript(half_edited, "p.script"), InputError);
  std::string stray = exported.text;
  stray.insert(stray.find("  # urplan: step 0 move"), "  sleep(1.0)\n");
  EXPECT_THROW(TaskMotionOf(ParseUrScript(stray, "p.script"), "p.script", &tolerance), InputError);
}

// The task's "payload" is the part's, as given, instead of the model's inertial.
TEST_F(Task, AGivenPayloadIsThePartsInTheProgram) {
  TaskSpec spec = spec_;
  for (TaskSpecStep& s : spec.steps) {
    if (s.kind != Kind::kAttach) continue;
    s.payload_mass = 1.25;
    s.payload_cog = Eigen::Vector3d(0, 0.01, 0.2);
  }
  const TaskPlan plan = PlanTask(spec, scene_, TaskPlanOptions{});
  ASSERT_TRUE(plan.ok) << plan.failure;
  EXPECT_EQ(plan.motion.steps[4].payload_mass, 1.25);
  EXPECT_EQ(plan.motion.steps[4].payload_cog, Eigen::Vector3d(0, 0.01, 0.2));
  const ExportedTask exported =
      ExportTask(scene_, TaskResultOf(spec, *scene_, plan), "urplan_task", 0.01);
  ASSERT_FALSE(exported.text.empty()) << exported.refusal;
  EXPECT_THAT(exported.text, HasSubstr("set_target_payload(urplan_tool_mass + (1.25), "));
}

TEST(TaskFile, BadStepsAreRefusedNamingTheStepAndField) {
  const std::string head =
      R"({"scene": "s.xml", "start_deg": [0, -90, 90, 0, 0, 0], "gripper": ["tool0"], "steps": )";
  auto refusal = [&](const std::string& steps) {
    try {
      ParseTask(head + steps + "}", "t.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(refusal(R"([{"jump": 1}])"), HasSubstr("steps[0]: give exactly one of move"));
  EXPECT_THAT(refusal(R"([{"attach": "p", "payload": {"mass": 0}}])"),
              HasSubstr("steps[0] (attach): 'payload': 'mass' must be in (0, 100] kg"));
  EXPECT_THAT(refusal(R"([{"attach": "p", "payload": {"mass": 1, "cog": [0, 0]}}])"),
              HasSubstr("'cog' must be 3 numbers"));
  EXPECT_THAT(refusal(R"([{"attach": "p", "payload": {"mass": 1}}])"),
              HasSubstr("'cog' is missing"));
  EXPECT_THAT(
      refusal(R"([{"attach": "p", "payload": {"mass": 1, "cog": [0, 0, 0], "inertia": 2}}])"),
      HasSubstr("unknown field 'inertia'"));
  EXPECT_EQ(refusal(R"([{"attach": "p", "payload": {"mass": 1.5, "cog": [0, 0, 0.2]}}])"),
            "accepted");
  EXPECT_THAT(refusal(R"([{"sleep": 1}, {"sleep": 1, "speed": 2}])"),
              HasSubstr("steps[1] (sleep): unknown field 'speed'"));
  EXPECT_THAT(refusal(R"([{"line": [0, 0, 0.1, 0, 0, 0], "v": 0}])"),
              HasSubstr("steps[0] (line): 'v' (m/s) must be positive"));
  EXPECT_THAT(refusal(R"([{"line": [0, 0, 0.1, 0, 0, 0], "v": -1}])"), HasSubstr("'v'"));
  EXPECT_THAT(refusal(R"([{"io": {"tool": 5, "value": true}}])"),
              HasSubstr("tool output 5 does not exist"));
  EXPECT_THAT(refusal(R"([{"move": [1, 2, 3]}])"), HasSubstr("steps[0] (move)"));
  EXPECT_THAT(refusal(R"([])"), HasSubstr("'steps' must be a non-empty array"));
  EXPECT_EQ(refusal(R"([{"move": {"pose": "p[0.4, 0.1, 0.3, 0, 3.14, 0]", "frame": "base"}}])"),
            "accepted");
}

TEST_F(Task, AttachAndDetachOfTheWrongObjectAreRefusedNamingTheStep) {
  auto world_refusal = [&](std::vector<std::pair<Kind, std::string>> steps) {
    TaskMotion m;
    m.start = above_part_;
    for (const auto& [kind, object] : steps) {
      TaskMotionStep s;
      s.kind = kind;
      s.index = static_cast<int>(m.steps.size());
      s.object = object;
      s.gripper = {"tool0"};
      m.steps.push_back(s);
    }
    try {
      TaskWorld world(scene_, m);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(world_refusal({{Kind::kAttach, "nothing"}}),
              HasSubstr("step 0 (attach): no body with geoms or geom named 'nothing'"));
  EXPECT_THAT(world_refusal({{Kind::kAttach, "part"}, {Kind::kAttach, "part"}}),
              HasSubstr("step 1 (attach): 'part' is already attached"));
  EXPECT_THAT(world_refusal({{Kind::kDetach, "part"}}),
              HasSubstr("step 0 (detach): 'part' is not attached"));
  EXPECT_THAT(world_refusal({{Kind::kAttach, "forearm_link"}}), HasSubstr("part of the robot"));
  EXPECT_EQ(world_refusal({{Kind::kAttach, "part"}, {Kind::kDetach, "part"}}), "accepted");
}

TEST(TaskCli, PlanExportVerifyAndBadInputWritesNothing) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "t.json").string();
  const std::string program = (dir.path() / "t.script").string();
  const std::string task = testing::SourcePath("mjcf/tasks/pick_place.json");
  CliResult r = RunCli({"task", "plan", task, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli({"task", "export", out, "--out", program});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli(
      {"task", "verify", program, "--scene", testing::SourcePath("mjcf/scenes/pick_place.xml")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = RunCli({"task", "verify", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // The result records the padding it was certified with, a --padding override included.
  const std::string padded = (dir.path() / "padded.json").string();
  r = RunCli({"task", "plan", task, "--out", padded, "--padding", "0.002"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadTaskResult(padded).padding, 0.002);
  EXPECT_EQ(ReadTaskResult(out).padding, 0.001);
  // The general commands take tasks too.
  const std::string scene = testing::SourcePath("mjcf/scenes/pick_place.xml");
  const std::string program2 = (dir.path() / "t2.script").string();
  r = RunCli({"export", "--scene", scene, out, "--out", program2});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(testing::ReadFile(program2), HasSubstr("def urplan_program():"));
  r = RunCli({"verify", "--scene", scene, program2});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"kind\": \"task program\""));
  r = RunCli({"verify", "--scene", scene, out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // Bad input: an unknown step field; exit 2, nothing written.
  std::string text = testing::ReadFile(task);
  text.replace(text.find("\"v\": 0.1"), 8, "\"speed\": 0.1");
  const std::string bad = dir.Write("bad.json", text);
  const std::string bad_out = (dir.path() / "bad_out.json").string();
  r = RunCli({"task", "plan", bad, "--out", bad_out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("steps[1] (line): unknown field 'speed'"));
  EXPECT_FALSE(std::filesystem::exists(bad_out));
  // A result whose first move does not start at its start; an attach of an object the scene
  // does not have: exit 2, nothing written.
  nlohmann::json doc = nlohmann::json::parse(testing::ReadFile(out));
  doc["start"][0] = doc["start"][0].get<double>() + 0.1;
  const std::string moved = dir.Write("moved.json", doc.dump());
  const std::string moved_out = (dir.path() / "moved.script").string();
  r = RunCli({"task", "export", moved, "--out", moved_out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err,
              HasSubstr("steps[0] (move): its path starts elsewhere than the task's 'start'"));
  EXPECT_FALSE(std::filesystem::exists(moved_out));
  std::string ghost = testing::ReadFile(task);
  ghost.replace(ghost.find("{\"attach\": \"part\"}"), 18, "{\"attach\": \"ghost\"}");
  ghost.replace(ghost.find("../scenes/pick_place.xml"), 24,
                testing::SourcePath("mjcf/scenes/pick_place.xml"));
  r = RunCli({"task", "plan", dir.Write("ghost.json", ghost), "--out", bad_out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("step 4 (attach): no body with geoms or geom named 'ghost'"));
  EXPECT_FALSE(std::filesystem::exists(bad_out));
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

TEST_F(Task, TheTimelineRunsLinesStraightAtMovelSpeedAndCarriesThePart) {
  TaskPlanOptions options;
  const TaskPlan plan = PlanTask(spec_, scene_, options);
  ASSERT_TRUE(plan.ok) << plan.failure;
  const TaskTimeline timeline = MakeTaskTimeline(scene_, plan.motion);
  ASSERT_EQ(timeline.pieces.size(), plan.motion.steps.size());
  // The lift (step 5): 105.9 mm at v = 0.1 m/s, a = 0.5 m/s^2: 0.2 s + 1.059 s.
  const TaskTimeline::Piece& lift = timeline.pieces[5];
  EXPECT_NEAR(lift.duration, 0.1 / 0.5 + 0.1059 / 0.1, 1e-9);
  // The sleeps hold for their seconds; outputs and attach take none.
  EXPECT_DOUBLE_EQ(timeline.pieces[3].duration, 0.5);
  EXPECT_DOUBLE_EQ(timeline.pieces[2].duration, 0.0);
  EXPECT_DOUBLE_EQ(timeline.pieces[4].duration, 0.0);
  const Pose from = ik_.Forward(timeline.At(lift.start, nullptr));
  const Pose to = ik_.Forward(timeline.At(lift.start + lift.duration, nullptr));
  EXPECT_NEAR((to.pos - from.pos).norm(), 0.1059, 1e-6);
  const DataPtr data = MakeData(scene_->model());
  const int part = mj_name2id(scene_->model(), mjOBJ_GEOM, "part_block");
  for (int k = 0; k <= 20; ++k) {
    std::size_t step = 0;
    const double t = lift.start + lift.duration * k / 20;
    const JointVector q = timeline.At(t, &step);
    EXPECT_TRUE(step == 5u || k == 20) << step;  // its end is where the next step starts
    const Pose p = ik_.Forward(q);
    // On the straight line between its ends.
    const Eigen::Vector3d d = (to.pos - from.pos).normalized();
    const Eigen::Vector3d off = (p.pos - from.pos) - d * d.dot(p.pos - from.pos);
    EXPECT_LT(off.norm(), 1e-4) << t;
    // The part rides at the TCP: its centre 60.1 mm beyond it along the tool axis (the
    // capsule's rounded end 30 mm, a 0.1 mm gap at the grasp, the block's 30 mm half height).
    const mjModel* m = timeline.scenes[step]->model();
    mju_copy(data->qpos, m->qpos0, m->nq);
    scene_->SetArmQpos(q, data->qpos);
    mj_kinematics(m, data.get());
    const Pose tcp = scene_->TcpPose(data.get());
    const Eigen::Vector3d centre(data->geom_xpos + 3 * part);
    EXPECT_LT((centre - (tcp.pos + tcp.rot * Eigen::Vector3d(0, 0, 0.0601))).norm(), 2e-3) << t;
  }
}

}  // namespace
}  // namespace urplan

#include "src/kinematics/kinematics.h"
#include "tests/fake_controller.h"

namespace urplan {
namespace {

TEST(TaskCli, AProgramForAModelWhoseTcpIsNotTcpVerifiesWithTcp) {
  // Menagerie's UR5e (../shared, not the team's model): its TCP is attachment_site.
  const std::filesystem::path scene = std::filesystem::path(testing::SourcePath("..")) /
                                      "shared/models/menagerie_ur5e/scene_capsules.xml";
  if (!std::filesystem::exists(scene)) GTEST_SKIP() << scene << " is absent";
  testing::TempDir dir;
  const std::string task = dir.Write(
      "ur5e.json", R"({"scene": ")" + scene.string() +
                       R"(", "start_deg": [0, -90, 90, -90, -90, 0], "tcp_site": "attachment_site",
      "steps": [{"line": [0, 0, 0.05, 0, 0, 0], "frame": "tool", "v": 0.1, "a": 0.5},
                {"move": [20, -90, 90, -90, -90, 0], "deg": true},
                {"line": [0.05, 0, 0, 0, 0, 0], "frame": "base", "relative": true, "v": 0.1}]})");
  const std::string result = (dir.path() / "r.json").string();
  const std::string program = (dir.path() / "p.script").string();
  ASSERT_EQ(RunCli({"task", "plan", task, "--out", result}).exit_code, 0);
  ASSERT_EQ(RunCli({"task", "verify", result}).exit_code, 0);
  ASSERT_EQ(RunCli({"task", "export", result, "--out", program}).exit_code, 0);
  CliResult r = RunCli({"task", "verify", program, "--scene", scene.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no site or body named 'tcp'"));
  r = RunCli({"task", "verify", program, "--scene", scene.string(), "--tcp", "attachment_site"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(TaskSend, ATaskProgramIsSentAndRunToItsEndButNotFollowed) {
  testing::TempDir dir;
  const std::string result = (dir.path() / "t.json").string();
  const std::string program = (dir.path() / "t.script").string();
  const std::string scene_path = testing::SourcePath("mjcf/scenes/pick_place.xml");
  ASSERT_EQ(
      RunCli({"task", "plan", testing::SourcePath("mjcf/tasks/pick_place.json"), "--out", result})
          .exit_code,
      0);
  ASSERT_EQ(RunCli({"task", "export", result, "--out", program}).exit_code, 0);
  const std::string text = testing::ReadFile(program);
  EXPECT_THAT(text, HasSubstr("# urplan-stamp: "));
  const auto scene = Scene::Load(scene_path);
  testing::FakeControllerOptions o;
  o.q = ReadTaskResult(result).motion.start;
  Kinematics kinematics(scene);
  o.tcp = ToPendant(scene->base_pose().Inverse() * kinematics.FramePose(o.q, scene->tcp()));
  testing::FakeController c(o);
  std::vector<std::string> args = {"send",
                                   program,
                                   "--host",
                                   "127.0.0.1",
                                   "--port",
                                   std::to_string(c.secondary_port()),
                                   "--rtde-port",
                                   std::to_string(c.rtde_port()),
                                   "--dashboard-port",
                                   std::to_string(c.dashboard_port()),
                                   "--timeout",
                                   "20",
                                   "--scene",
                                   scene_path};
  CliResult r = RunCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(c.programs().size(), 1u);
  EXPECT_EQ(c.programs()[0], text);
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["run"]["completed"], true);
  // The run is timed on the task's timeline (lines and sleeps included).
  EXPECT_NEAR(doc["run"]["planned_duration_s"].get<double>(),
              MakeTaskTimeline(scene, ReadTaskResult(result).motion).duration, 1e-9);
  // --follow measures movej segments only: refused before anything is sent.
  args.push_back("--follow");
  r = RunCli(args);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("movel lines; send it without --follow"));
  EXPECT_EQ(c.programs().size(), 1u);
}

}  // namespace
}  // namespace urplan

#include <random>

#include "tests/mujoco_judge.h"

namespace urplan {
namespace {

// MuJoCo's narrow phase at margin 0 for every pair of `scene` at q: the deepest contact's
// distance (negative: penetration), +inf when none touch.
double NarrowPhaseDepth(const Scene& scene, mjData* d, const JointVector& q) {
  const mjModel* m = scene.query_model();
  mju_copy(d->qpos, m->qpos0, m->nq);
  scene.SetArmQpos(q, d->qpos);
  mj_kinematics(m, d);
  std::array<mjContact, mjMAXCONPAIR> contacts;
  double deepest = std::numeric_limits<double>::infinity();
  for (const GeomPair& p : scene.collision_pairs()) {
    const int n = p.collide(m, d, contacts.data(), p.geom1, p.geom2, 0);
    for (int k = 0; k < n; ++k) deepest = std::min(deepest, contacts[k].dist);
  }
  return deepest;
}

// Every configuration of the line's IK curve, <= 0.05 degrees and <= 0.5 mm apart.
Path DenseLine(const InverseKinematics& ik, const LineCertificate& c, const Pose& from,
               const Pose& to, int branch, double length) {
  Path out;
  for (std::size_t p = 0; p + 1 < c.s.size(); ++p) {
    const double sa = c.s[p], sb = c.s[p + 1];
    const double joint_step = (c.q[p + 1] - c.q[p]).cwiseAbs().maxCoeff();
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(joint_step / DegToRad(0.05),
                                                                  (sb - sa) * length / 0.0005))));
    for (int k = 0; k < n; ++k) {
      JointVector q;
      if (LineJoints(ik, from, to, branch, c.q[p], sa + (sb - sa) * k / n, &q)) out.push_back(q);
    }
  }
  out.push_back(c.q.back());
  return out;
}

TEST(LineCertificate, RandomLinesCertifiedAreCollisionFreeAtEveryDenseSample) {
  // Lines in random directions from random valid configurations of the seed workspace, held to
  // MuJoCo's own mj_collision at margin 0 every 0.05 degrees and 0.5 mm along them.
  const auto scene = Scene::Load(testing::SourcePath("mjcf/scenes/seed_workspace.xml"));
  InverseKinematics ik(scene, scene->tcp());
  CollisionChecker checker(scene, CheckerOptions{0.001});
  testing::MujocoJudge judge(*scene);
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  // 25 lines (8 in sanitizer builds, where the dense judge is several times slower).
  const int want = testing::CaseCount("URPLAN_LINE_CASES", 25, 8);
  int certified = 0, refused = 0, tried = 0;
  while (tried < 16 * want && certified < want) {
    JointVector q0;
    for (int i = 0; i < kArmJoints; ++i) q0[i] = unit(rng) * kPi;
    if (!checker.IsValid(q0)) continue;
    ++tried;
    const Pose from = ik.Forward(q0);
    Pose to = from;
    const Eigen::Vector3d dir(unit(rng), unit(rng), unit(rng));
    to.pos += (0.02 + 0.10 * std::abs(unit(rng))) * dir.normalized();
    to.rot = from.rot * RotationFromVector(0.3 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    LineOptions lo;
    lo.tool_speed = 0.05;
    const LinePath line = BuildLine(ik, *scene, q0, to, lo);
    if (!line.ok) continue;
    LineCertifyOptions co;
    co.tool_speed = 0.05;
    const LineCertificate c = CertifyLine(checker, ik, from, to, line, co);
    if (!c.certified) {
      ++refused;
      continue;
    }
    ++certified;
    for (const JointVector& q : DenseLine(ik, c, from, to, line.branch, line.length)) {
      ASSERT_EQ(judge.Depth(q), std::numeric_limits<double>::infinity())
          << "a certified line touches at " << q.transpose();
      const Pose p = ik.Forward(q);
      const Eigen::Vector3d d = (to.pos - from.pos).normalized();
      const Eigen::Vector3d off = (p.pos - from.pos) - d * d.dot(p.pos - from.pos);
      ASSERT_LT(off.norm(), 1e-4);  // within 0.1 mm of the straight line
    }
  }
  EXPECT_GE(certified, want) << "tried " << tried << ", refused " << refused;
}

TEST_F(Task, EveryLineOfTheExampleIsCollisionFreeDenselyWithThePartWhereItIs) {
  TaskPlanOptions options;
  const TaskPlan plan = PlanTask(spec_, scene_, options);
  ASSERT_TRUE(plan.ok) << plan.failure;
  TaskWorld world(scene_, plan.motion);
  JointVector q = plan.motion.start;
  std::size_t next = 0;
  int lines = 0, samples = 0;
  const DataPtr data = MakeData(scene_->query_model());
  for (std::size_t i = 0; i < plan.motion.steps.size(); ++i) {
    const TaskMotionStep& step = plan.motion.steps[i];
    if (step.kind != Kind::kMove && step.kind != Kind::kLine) {
      world.Apply(i, q);
      continue;
    }
    const TaskStepCertificate& c = plan.certificate.steps[next++];
    if (step.kind == Kind::kLine) {
      ++lines;
      const std::shared_ptr<const Scene> here = world.SceneFor(i);
      const Pose from = ik_.Forward(q), to = FromPendant(step.target);
      for (const JointVector& x : DenseLine(ik_, c.line, from, to, c.branch, c.length)) {
        ASSERT_GE(NarrowPhaseDepth(*here, data.get(), x), 0.0) << "step " << i;
        ASSERT_LT((ik_.Forward(x).pos - from.pos).cross((to.pos - from.pos).normalized()).norm(),
                  1e-4);
        ++samples;
      }
    }
    q = c.end;
  }
  EXPECT_EQ(lines, 4);
  EXPECT_GT(samples, 4 * 272);
}

}  // namespace
}  // namespace urplan
