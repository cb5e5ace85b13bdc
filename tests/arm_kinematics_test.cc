// The checker's arm-only kinematics must place every geom where mj_kinematics does.
#include "src/model/arm_kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "planners/planner.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

void ExpectSameAsMujoco(const std::string& path) {
  const auto scene = Scene::Load(path);
  const mjModel* m = scene->query_model();
  ASSERT_TRUE(scene->arm_kinematics().supported());
  const DataPtr ours = MakeData(m);
  const DataPtr theirs = MakeData(m);
  mj_kinematics(m, ours.get());  // static parts
  std::mt19937_64 rng(17);
  double worst = 0;
  for (int n = 0; n < 1000; ++n) {
    // Every joint moves, the arm's and any other (the slide of the last model).
    for (int i = 0; i < m->nq; ++i) {
      ours->qpos[i] = theirs->qpos[i] = std::uniform_real_distribution<double>(-1, 1)(rng);
    }
    const JointVector q = SampleUniform(*scene, rng);
    scene->SetArmQpos(q, ours->qpos);
    scene->SetArmQpos(q, theirs->qpos);
    scene->arm_kinematics().Update(m, ours.get());
    mj_kinematics(m, theirs.get());
    for (int i = 0; i < 3 * m->ngeom; ++i) {
      worst = std::max(worst, std::abs(ours->geom_xpos[i] - theirs->geom_xpos[i]));
    }
    for (int i = 0; i < 9 * m->ngeom; ++i) {
      worst = std::max(worst, std::abs(ours->geom_xmat[i] - theirs->geom_xmat[i]));
    }
  }
  EXPECT_LT(worst, 1e-12) << path;
}

TEST(ArmKinematics, SeedWorkspace) {
  ExpectSameAsMujoco(testing::SourcePath("mjcf/scenes/seed_workspace.xml"));
}

TEST(ArmKinematics, MenagerieUr5e) {
  const std::string path = testing::SharedModel("menagerie_ur5e/scene_capsules.xml");
  URPLAN_REQUIRE_SHARED(path);
  ExpectSameAsMujoco(path);
}

TEST(ArmKinematics, ArmWithJointOffsetsAndSlides) {
  // Joints away from their body origins, non-unit axes, a slide in the chain, a non-zero qpos0.
  testing::TempDir dir;
  ExpectSameAsMujoco(dir.Write("arm.xml", R"(<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <body name="b1" pos="0.1 0.2 0.3" quat="0.9 0.1 0.3 0.2">
      <joint name="j1" axis="0 0 2" pos="0.05 0 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 0.2" size="0.04"/>
      <body name="b2" pos="0 0 0.2" euler="0.3 0.2 0.1">
        <joint name="j2" axis="0 1 1" pos="0 0.02 0.03" ref="0.4"/>
        <geom type="box" size="0.1 0.02 0.03" pos="0.1 0 0" euler="0.1 0.2 0.3"/>
        <body name="b3" pos="0.3 0 0">
          <joint name="s" type="slide" axis="1 0 0"/>
          <joint name="j3" axis="0 1 0"/>
          <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03"/>
          <body name="b4" pos="0.3 0 0"><joint name="j4" axis="1 0 0"/>
            <geom type="sphere" size="0.03"/>
            <body name="b5"><joint name="j5" axis="0 1 0"/>
              <geom type="sphere" size="0.02" pos="0.02 0 0"/>
              <body name="b6"><joint name="j6" axis="1 0 0"/>
                <geom type="cylinder" size="0.03 0.02" pos="0.05 0 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <!-- The wrist's geoms overlap in every pose. -->
  <contact><exclude body1="b3" body2="b5"/><exclude body1="b3" body2="b6"/>
    <exclude body1="b4" body2="b6"/></contact>
</mujoco>)"));
}

}  // namespace
}  // namespace urplan
