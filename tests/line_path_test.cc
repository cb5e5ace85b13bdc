// Straight TCP lines (src/kinematics/line_path.h): the joint path follows the line exactly on the
// start's branch, and a line the controller could not run is refused with where.
#include "src/kinematics/line_path.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;

class Line : public ::testing::Test {
 protected:
  Problem problem_ = LoadProblem(testing::SourcePath("mjcf/problems/seed.json"));
  std::shared_ptr<const Scene> scene_ = Scene::Load(problem_.scene_path);
  InverseKinematics ik_{scene_, scene_->tcp()};
  JointVector q0_ = problem_.start;
};

TEST_F(Line, FollowsTheLineOnItsBranch) {
  const Pose from = ik_.Forward(q0_);
  Pose to = from;
  to.pos.z() -= 0.05;                                   // 5 cm down
  to.rot = from.rot * RotationFromVector({0, 0, 0.2});  // and 0.2 rad about the tool axis
  const LinePath line = BuildLine(ik_, *scene_, q0_, to);
  ASSERT_TRUE(line.ok) << line.refusal;
  EXPECT_EQ(line.q.front(), q0_);
  EXPECT_NEAR(line.length, 0.05, 1e-12);
  ASSERT_GE(line.q.size(), 101u);  // 0.5 mm samples
  for (std::size_t i = 0; i < line.q.size(); ++i) {
    const Pose want = LinePose(from, to, line.s[i]), got = ik_.Forward(line.q[i]);
    EXPECT_LT((got.pos - want.pos).norm(), 1e-9) << i;  // on the line, not near it
    EXPECT_LT(RotationDistance(got.rot, want.rot), 1e-9) << i;
    if (i > 0) {
      EXPECT_LE((ik_.Forward(line.q[i]).pos - ik_.Forward(line.q[i - 1]).pos).norm(),
                0.0005 + 1e-9);
      EXPECT_LT((line.q[i] - line.q[i - 1]).cwiseAbs().maxCoeff(), 0.01) << i;
    }
  }
  EXPECT_LT((ik_.Forward(line.q.back()).pos - to.pos).norm(), 1e-9);
  EXPECT_GT(line.min_singular_value, 0.01);
  EXPECT_GT(line.max_joint_speed, 0.0);
  EXPECT_LT(line.max_joint_speed, kPi);
}

TEST_F(Line, OutOfReachIsRefusedWhereItLeaves) {
  const Pose from = ik_.Forward(q0_);
  Pose to = from;
  to.pos += 2.0 * Eigen::Vector3d(from.pos.x(), from.pos.y(), 0).normalized();  // 2 m outward
  // As the arm stretches out the elbow speeds up: refused there, before the reach ends.
  const LinePath line = BuildLine(ik_, *scene_, q0_, to);
  ASSERT_FALSE(line.ok);
  EXPECT_THAT(line.refusal, HasSubstr("elbow_joint turns at"));
  EXPECT_GT(line.refused_s, 0.0);
  EXPECT_LT(line.refused_s, 0.5);  // a UR5 reaches ~0.85 m
  // With no speed or singularity limits, the end of the reach itself.
  LineOptions unlimited;
  unlimited.max_joint_speed = 1e12;
  unlimited.min_singular_value = 0;
  const LinePath far = BuildLine(ik_, *scene_, q0_, to, unlimited);
  ASSERT_FALSE(far.ok);
  EXPECT_THAT(far.refusal, HasSubstr("leaves the arm's reach on its branch"));
  EXPECT_GT(far.refused_s, line.refused_s);
  EXPECT_LT(far.refused_s, 0.5);
}

TEST_F(Line, AWristSingularityIsRefusedOnTheWay) {
  // A pose at the wrist singularity (wrist 2 at 0), and a line through it from a start 4 cm away
  // where the arm is not singular: refused near the middle.
  JointVector singular = q0_;
  singular[4] = 0.0;
  const Pose at = ik_.Forward(singular);
  int tried = 0;
  const std::array<Eigen::Vector3d, 3> directions = {
      Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  for (const Eigen::Vector3d& direction : directions) {
    Pose a = at, b = at;
    a.pos -= 0.04 * direction;
    b.pos += 0.04 * direction;
    std::array<JointVector, 8> qs;
    std::array<int, 8> branches;
    std::array<bool, 8> reproduces;
    std::vector<std::string> names;
    std::string message;
    const int n =
        ik_.ClosedFormBranches(a, singular, &qs, &branches, &reproduces, &names, &message);
    // The start on the branch nearest the singular configuration, if it is not singular itself.
    int best = -1;
    for (int k = 0; k < n; ++k) {
      if (reproduces[k] && (best < 0 || (qs[k] - singular).norm() < (qs[best] - singular).norm())) {
        best = k;
      }
    }
    if (best < 0 || std::abs(std::sin(qs[best][4])) < 0.05) continue;
    ++tried;
    const LinePath line = BuildLine(ik_, *scene_, qs[best], b);
    ASSERT_FALSE(line.ok) << direction.transpose();
    EXPECT_THAT(line.refusal, HasSubstr("singularity")) << direction.transpose();
    EXPECT_GT(line.refused_s, 0.2) << direction.transpose();
    EXPECT_LT(line.refused_s, 0.8) << direction.transpose();
  }
  EXPECT_GT(tried, 0) << "no direction leaves the singularity";
  // A line that starts at the singularity is refused at its start.
  Pose away = at;
  away.pos.z() += 0.03;
  const LinePath from_singular = BuildLine(ik_, *scene_, singular, away);
  EXPECT_FALSE(from_singular.ok);
  EXPECT_EQ(from_singular.refused_s, 0.0);
  EXPECT_THAT(from_singular.refusal, HasSubstr("the line starts near a singularity"));
}

TEST_F(Line, NoLengthAndOtherArmsAreRefused) {
  const LinePath none = BuildLine(ik_, *scene_, q0_, ik_.Forward(q0_));
  EXPECT_FALSE(none.ok);
  EXPECT_THAT(none.refusal, HasSubstr("no length"));
  // A joint speed limit the line exceeds at its tool speed.
  LineOptions fast;
  fast.tool_speed = 5.0;
  fast.max_joint_speed = 0.5;
  Pose to = ik_.Forward(q0_);
  to.pos.z() -= 0.05;
  const LinePath quick = BuildLine(ik_, *scene_, q0_, to, fast);
  EXPECT_FALSE(quick.ok);
  EXPECT_THAT(quick.refusal, HasSubstr("at the tool speed 5 m/s, above 0.500"));
  // An arm without the UR structure: no closed form to follow, refused saying so.
  const auto offset = Scene::Load(testing::SourcePath("tests/data/offset_arm/offset_arm.xml"));
  InverseKinematics other(offset, offset->tcp());
  ASSERT_FALSE(other.closed_form());
  Pose there = other.Forward(JointVector::Zero());
  there.pos.z() -= 0.01;
  const LinePath refused = BuildLine(other, *offset, JointVector::Zero(), there);
  EXPECT_FALSE(refused.ok);
  EXPECT_THAT(refused.refusal, HasSubstr("needs an arm with the UR structure"));
}

}  // namespace
}  // namespace urplan
