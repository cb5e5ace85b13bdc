// The UR5 model's forward kinematics against the published DH table, computed independently here.
#include "src/kinematics/kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "tests/test_util.h"

namespace urplan {
namespace {

// UR5 (CB3) standard DH: T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
Eigen::Isometry3d DhFlange(const JointVector& q) {
  const double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  const double alpha[6] = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    t = t * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(a[i], 0, d[i]) * Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX());
  }
  return t;
}

class Ur5Kinematics : public ::testing::Test {
 protected:
  // mjcf/ur5.xml mounts the robot at the world origin with no rotation: the base transform is
  // the identity, so world coordinates are DH base coordinates.
  std::shared_ptr<const Scene> scene_ = Scene::Load(testing::SourcePath("mjcf/ur5.xml"));
  Kinematics kinematics_{scene_};
};

TEST_F(Ur5Kinematics, ZeroConfigurationIsTheDhZero) {
  const Pose flange = kinematics_.SitePose(JointVector::Zero(), scene_->FindSite("flange"));
  // a2 + a3 along x, -(d4 + d6) along y, d1 - d5 along z.
  EXPECT_NEAR(flange.pos.x(), -0.81725, 1e-12);
  EXPECT_NEAR(flange.pos.y(), -0.19145, 1e-12);
  EXPECT_NEAR(flange.pos.z(), 0.089159 - 0.09465, 1e-12);
}

TEST_F(Ur5Kinematics, FlangeMatchesDhTableOnRandomConfigurations) {
  std::mt19937_64 rng(42);
  const int flange = scene_->FindSite("flange");
  double worst_pos = 0, worst_rot = 0;
  for (int n = 0; n < 2000; ++n) {
    JointVector q;
    for (int i = 0; i < kArmJoints; ++i) {
      q[i] = std::uniform_real_distribution<double>(scene_->lower()[i], scene_->upper()[i])(rng);
    }
    const Pose pose = kinematics_.SitePose(q, flange);
    const Eigen::Isometry3d dh = DhFlange(q);
    worst_pos = std::max(worst_pos, (pose.pos - dh.translation()).norm());
    worst_rot = std::max(worst_rot, (pose.rot - dh.rotation()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_pos, 1e-9);
  EXPECT_LT(worst_rot, 1e-9);
}

TEST_F(Ur5Kinematics, TcpIsTheToolLengthAlongFlangeZ) {
  std::mt19937_64 rng(7);
  for (int n = 0; n < 200; ++n) {
    JointVector q;
    for (int i = 0; i < kArmJoints; ++i) q[i] = std::uniform_real_distribution<double>(-3, 3)(rng);
    const Pose tcp = kinematics_.TcpPose(q);
    const Eigen::Isometry3d dh = DhFlange(q);
    const Eigen::Vector3d expected = dh * Eigen::Vector3d(0, 0, 0.15);
    EXPECT_LT((tcp.pos - expected).norm(), 1e-9);
  }
}

TEST_F(Ur5Kinematics, QuaternionIsUnitWithNonNegativeW) {
  const Pose pose =
      kinematics_.TcpPose((JointVector() << 0.3, -1.2, 1.0, -0.5, 0.7, 2.0).finished());
  const Eigen::Vector4d quat = pose.quat();
  EXPECT_NEAR(quat.norm(), 1.0, 1e-12);
  EXPECT_GE(quat[0], 0.0);
  const Eigen::Quaterniond q(quat[0], quat[1], quat[2], quat[3]);
  EXPECT_LT((q.toRotationMatrix() - pose.rot).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace urplan
