// Issue 35's task cases: carried parts judged by MuJoCo's rules (explicit <pair>s, welded child
// bodies), a task that starts holding its part, a bounded grasp, gripper links rigid with the TCP,
// and a line that turns by pi. Each case was certified before and is refused now.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "src/app/task.h"
#include "src/certify/task_certifier.h"
#include "src/collision/collision_checker.h"
#include "src/kinematics/line_path.h"
#include "src/model/task_file.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using Kind = TaskMotionStep::Kind;

JointVector Deg(std::initializer_list<double> d) {
  JointVector q;
  int i = 0;
  for (const double x : d) q[i++] = DegToRad(x);
  return q;
}

// The approach of the example task: the tool's capsule ends 0.1 mm above the part's top face.
constexpr double kApproach = 0.1059;

// A copy of the pick-and-place cell with the part's body replaced by `part` (and `extra` added to
// the model's end, e.g. a <contact> section), the UR5's files beside it.
class CellTask : public ::testing::Test {
 protected:
  std::shared_ptr<const Scene> Cell(const std::string& part, const std::string& extra = "") {
    dir_.Write("ur5_common.xml", testing::ReadSource("mjcf/ur5/ur5_common.xml"));
    dir_.Write("ur5_arm.xml", testing::ReadSource("mjcf/ur5/ur5_arm.xml"));
    std::string xml = testing::ReadSource("mjcf/scenes/pick_place.xml");
    for (const char* file : {"ur5_common.xml", "ur5_arm.xml"}) {
      const std::string from = std::string("../ur5/") + file;
      xml.replace(xml.find(from), from.size(), file);
    }
    const std::size_t a = xml.find("    <body name=\"part\"");
    const std::size_t b = xml.find("</body>", a) + std::string("</body>").size();
    xml.replace(a, b - a, part);
    xml.replace(xml.rfind("</mujoco>"), 9, extra + "\n</mujoco>");
    const std::string path = dir_.Write("cell.xml", xml);
    scene_ = Scene::Load(path);
    ik_ = std::make_unique<InverseKinematics>(scene_, scene_->tcp());
    return scene_;
  }

  static TaskSpecStep WorldLine(double x, double y, double z, double rz = 0.0) {
    TaskSpecStep s;
    s.kind = Kind::kLine;
    s.frame = LineFrame::kWorld;
    s.relative = true;
    s.line = {x, y, z, 0, 0, rz};
    return s;
  }
  static TaskSpecStep ToolLine(double rz) {
    TaskSpecStep s;
    s.kind = Kind::kLine;
    s.frame = LineFrame::kTool;
    s.line = {0, 0, 0, 0, 0, rz};
    return s;
  }
  static TaskSpecStep Attach(const std::string& object = "part",
                             std::vector<std::string> gripper = {"tool0"}) {
    TaskSpecStep s;
    s.kind = Kind::kAttach;
    s.object = object;
    s.gripper = std::move(gripper);
    return s;
  }
  static TaskSpecStep Detach() {
    TaskSpecStep s;
    s.kind = Kind::kDetach;
    s.object = "part";
    return s;
  }

  // The steps with their line targets resolved from where the arm is.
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
        s.target = ToPendant(LineTarget(*scene_, spec, ik_->Forward(q)));
        LineOptions lo;
        lo.tool_speed = s.v;
        const LinePath line = BuildLine(*ik_, *scene_, q, FromPendant(s.target), lo);
        if (line.ok) q = line.q.back();
      }
      m.steps.push_back(s);
    }
    return m;
  }

  // Down to the part, grasp, lift, then over the post at a height where the tool clears it but
  // a part below the tool does not (the carry of task_test's ThePartIsChecked...).
  std::vector<TaskSpecStep> Through() const {
    const double over = 0.575 - 0.30;
    return {WorldLine(0, 0, -kApproach), Attach(), WorldLine(0, 0, kApproach),
            WorldLine(0.10, 0.20, over), WorldLine(0, 0.40, 0)};
  }

  testing::TempDir dir_;
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<InverseKinematics> ik_;
  // Above the part, the tool pointing down (the example's first goal).
  JointVector above_part_ = Deg({-263.1646, -85.4434, 82.5962, -87.1528, -90.0, -150.6646});
};

constexpr char kPart[] = R"(    <body name="part" pos="0.35 -0.40 0.134">
      <geom name="part_block" type="box" size="0.02 0.02 0.03" contype="1" conaffinity="1"/>
    </body>)";

TEST_F(CellTask, ThePlainPartIsCarriedIntoThePostAndRefused) {
  Cell(kPart);
  const TaskCertificate c = CertifyTask(scene_, Resolve(above_part_, Through()));
  ASSERT_FALSE(c.certified);
  EXPECT_EQ(c.failed_step, 4);
  EXPECT_THAT(c.refusal, HasSubstr("part_block"));
  EXPECT_THAT(c.refusal, HasSubstr("obs_post"));
}

TEST_F(CellTask, APartThatCollidesOnlyThroughAnExplicitPairKeepsItWhenCarried) {
  // contype 0: the part collides with the post through its <pair> alone (MuJoCo collides an
  // explicit pair whatever the masks say).
  Cell(R"(    <body name="part" pos="0.35 -0.40 0.134">
      <geom name="part_block" type="box" size="0.02 0.02 0.03" contype="0" conaffinity="0"/>
    </body>)",
       R"(<contact><pair geom1="part_block" geom2="obs_post"/></contact>)");
  const TaskCertificate c = CertifyTask(scene_, Resolve(above_part_, Through()));
  ASSERT_FALSE(c.certified);
  EXPECT_EQ(c.failed_step, 4);
  EXPECT_THAT(c.refusal, HasSubstr("part_block"));
  EXPECT_THAT(c.refusal, HasSubstr("obs_post"));
}

TEST_F(CellTask, APartsWeldedChildBodyIsCarriedWithIt) {
  // The block itself never collides; its fin, a jointless child body beside it, does.
  Cell(R"(    <body name="part" pos="0.35 -0.40 0.134">
      <geom name="part_block" type="box" size="0.02 0.02 0.03" contype="0" conaffinity="0"/>
      <body name="fin" pos="0.03 0 0">
        <geom name="fin_plate" type="box" size="0.01 0.004 0.02" contype="1" conaffinity="1"/>
      </body>
    </body>)");
  const TaskMotion through = Resolve(above_part_, Through());  // TaskWorld keeps a reference
  TaskWorld world(scene_, through);
  const std::vector<int>& geoms = world.Geoms("part");
  EXPECT_EQ(geoms.size(), 2u);
  const TaskCertificate c = CertifyTask(scene_, Resolve(above_part_, Through()));
  ASSERT_FALSE(c.certified);
  EXPECT_EQ(c.failed_step, 4);
  EXPECT_THAT(c.refusal, HasSubstr("fin_plate"));
  EXPECT_THAT(c.refusal, HasSubstr("obs_post"));
}

TEST_F(CellTask, AnExcludeOfThePartsBodyHoldsWhenItIsCarried) {
  // MuJoCo's rules, as for a body of the scene: an <exclude> of the part's body and the world
  // (the post is a world geom) lets it pass the post.
  Cell(kPart, R"(<contact><exclude body1="part" body2="world"/></contact>)");
  const TaskCertificate c = CertifyTask(scene_, Resolve(above_part_, Through()));
  EXPECT_TRUE(c.certified) << c.refusal;
}

TEST_F(CellTask, APartWithAJointInsideOrHeldByAnEqualityIsRefused) {
  const std::vector<TaskSpecStep> steps = {Attach()};
  Cell(R"(    <body name="part" pos="0.35 -0.40 0.134">
      <geom name="part_block" type="box" size="0.02 0.02 0.03"/>
      <body name="lid" pos="0 0 0.03">
        <joint name="lid_hinge" type="hinge" axis="1 0 0"/>
        <geom name="lid" type="box" size="0.02 0.02 0.002"/>
      </body>
    </body>)");
  try {
    const TaskMotion motion = Resolve(above_part_, steps);
    TaskWorld world(scene_, motion);
    ADD_FAILURE() << "a part with a hinge inside was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'lid_hinge'"));
    EXPECT_THAT(e.what(), HasSubstr("rigid parts only"));
  }
  Cell(R"(    <body name="part" pos="0.35 -0.40 0.134">
      <freejoint/>
      <geom name="part_block" type="box" size="0.02 0.02 0.03"/>
    </body>)",
       R"(<equality><weld name="glue" body1="part"/></equality>)");
  try {
    const TaskMotion motion = Resolve(above_part_, steps);
    TaskWorld world(scene_, motion);
    ADD_FAILURE() << "a part welded to the world by an equality was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("equality 'glue'"));
  }
  // A free part (no equality) is a rigid part.
  Cell(R"(    <body name="part" pos="0.35 -0.40 0.134">
      <freejoint/>
      <geom name="part_block" type="box" size="0.02 0.02 0.03"/>
    </body>)");
  const TaskMotion free_part = Resolve(above_part_, steps);
  EXPECT_NO_THROW(TaskWorld(scene_, free_part));
}

TEST_F(CellTask, AGripperLinkMustBeRigidWithTheTcp) {
  Cell(kPart);
  try {
    const TaskMotion motion = Resolve(above_part_, {Attach("part", {"wrist_2_link"})});
    TaskWorld world(scene_, motion);
    ADD_FAILURE() << "a gripper link with a joint to the TCP was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("gripper link 'wrist_2_link' is not rigid with the TCP"));
  }
  const TaskMotion rigid = Resolve(above_part_, {Attach("part", {"wrist_3_link"})});
  EXPECT_NO_THROW(TaskWorld(scene_, rigid));
}

TEST_F(CellTask, TheGraspExemptsTheGripperOnlyAsDeepAsAtTheGrasp) {
  Cell(kPart);
  // Down, grasp, up, let go in the air; then the retreat goes back down 30 mm into the part.
  const std::vector<TaskSpecStep> into = {WorldLine(0, 0, -kApproach), Attach(),
                                          WorldLine(0, 0, 0.05), Detach(), WorldLine(0, 0, -0.03)};
  const TaskCertificate c = CertifyTask(scene_, Resolve(above_part_, into));
  ASSERT_FALSE(c.certified);
  EXPECT_EQ(c.failed_step, 4);
  EXPECT_THAT(c.refusal, HasSubstr("part_block"));
  EXPECT_THAT(c.refusal, HasSubstr("tool_col"));
  // Retreating up is certified, though the tool starts 0.1 mm from the part.
  std::vector<TaskSpecStep> away = into;
  away[4] = WorldLine(0, 0, 0.03);
  const TaskCertificate ok = CertifyTask(scene_, Resolve(above_part_, away));
  EXPECT_TRUE(ok.certified) << ok.refusal;
  // The bound is the grasp's distance: the retreat's pair keeps at least 0.09 mm.
  const TaskMotion motion = Resolve(above_part_, away);
  TaskWorld world(scene_, motion);  // it keeps a reference to the motion
  JointVector q = above_part_;
  for (std::size_t i = 0; i < 4; ++i) {
    if (motion.steps[i].kind == Kind::kLine) {
      std::string why;
      ASSERT_TRUE(TaskStepEnd(scene_, motion.steps[i], q, &q, &why)) << why;
    } else {
      world.Apply(i, q);
    }
  }
  std::string refusal;
  JointVector end;
  std::string why;
  ASSERT_TRUE(TaskStepEnd(scene_, motion.steps[4], q, &end, &why)) << why;
  const std::shared_ptr<const Scene> bounded = world.BoundedSceneFor(4, q, end, &refusal);
  ASSERT_TRUE(bounded) << refusal;
  const int part = mj_name2id(bounded->model(), mjOBJ_GEOM, "part_block");
  const int tool = mj_name2id(bounded->model(), mjOBJ_GEOM, "tool_col");
  bool found = false;
  for (const GeomPair& p : bounded->collision_pairs()) {
    if ((p.geom1 == part && p.geom2 == tool) || (p.geom1 == tool && p.geom2 == part)) {
      found = true;
      EXPECT_NEAR(p.least, 1e-4 - kGraspSlack, 2e-6);
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(CellTask, AGraspWithTheToolInsideThePartIsRefusedSayingSo) {
  Cell(kPart);
  // The approach of the old example: 136 mm, the tool's capsule 30 mm inside the part.
  const TaskCertificate c =
      CertifyTask(scene_, Resolve(above_part_, {WorldLine(0, 0, -0.136), Attach()}));
  ASSERT_FALSE(c.certified);
  EXPECT_EQ(c.failed_step, 0);
  EXPECT_THAT(c.refusal, HasSubstr("30.000 mm deep"));
  EXPECT_THAT(c.refusal, HasSubstr("as they would touch"));
}

TEST_F(CellTask, ATaskThatStartsWithAttachHasItsStartGuardBoxCertifiedHoldingThePart) {
  Cell(kPart);
  // The program starts holding the part (attach before any motion): held where it sits, 4 mm
  // above its stand, 106 mm below the tool. A box of 0.02 rad about the start puts the held part
  // into the stand; the part at home would be far from everything the box moves.
  const TaskMotion motion = Resolve(above_part_, {Attach(), WorldLine(0, 0, 0.05)});
  const TaskVerification held = VerifyTask(scene_, motion, 0.001, 0.02);
  EXPECT_TRUE(held.certificate.certified) << held.certificate.refusal;
  EXPECT_FALSE(held.guard_certified);
  EXPECT_THAT(held.refusal, HasSubstr("start guard"));
  // A small tolerance is certified: the refusal is the box's, not the task's.
  const TaskVerification small = VerifyTask(scene_, motion, 0.001, 0.0005);
  EXPECT_TRUE(small.guard_certified) << small.refusal;
}

TEST_F(CellTask, ALineThatTurnsByPiIsRefusedSayingToSplitIt) {
  Cell(kPart);
  const TaskCertificate c = CertifyTask(scene_, Resolve(above_part_, {ToolLine(kPi)}));
  ASSERT_FALSE(c.certified);
  EXPECT_THAT(c.refusal, HasSubstr("within 0.001 rad of pi"));
  EXPECT_THAT(c.refusal, HasSubstr("split the line"));
  // Just inside the margin too; outside it, and as two halves, it is certified.
  EXPECT_FALSE(CertifyTask(scene_, Resolve(above_part_, {ToolLine(kPi - 5e-4)})).certified);
  const TaskCertificate wide = CertifyTask(scene_, Resolve(above_part_, {ToolLine(kPi - 0.01)}));
  EXPECT_TRUE(wide.certified) << wide.refusal;
  const TaskCertificate halves =
      CertifyTask(scene_, Resolve(above_part_, {ToolLine(kPi / 2), ToolLine(kPi / 2)}));
  ASSERT_TRUE(halves.certified) << halves.refusal;
  // The end is the certified path's on every joint: the last joint turned by pi, not -pi.
  EXPECT_NEAR(halves.end[5] - above_part_[5], kPi, 1e-6);
}

}  // namespace
}  // namespace urplan
