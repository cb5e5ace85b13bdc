// Inverse kinematics: poses as the pendant writes them, the closed form on every arm with the UR
// structure, the numeric solver on one without, singular and unreachable poses.
#include "src/app/ik.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "planners/planner.h"
#include "src/core/joint_input.h"
#include "src/kinematics/inverse_kinematics.h"
#include "src/kinematics/kinematics.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::SourcePath;

JointVector Random(const Scene& scene, std::mt19937_64& rng) { return SampleUniform(scene, rng); }

double Gap(const JointVector& a, const JointVector& b) {
  double gap = 0;
  for (int i = 0; i < kArmJoints; ++i) {
    gap = std::max(gap, std::abs(std::remainder(a[i] - b[i], 2 * kPi)));
  }
  return gap;
}

// The frame's base-frame pose by MuJoCo's own kinematics (not the solver's product of
// exponentials).
Pose MujocoPose(const std::shared_ptr<const Scene>& scene, Kinematics& k, const Tcp& frame,
                const JointVector& q) {
  return WorldToBase(*scene, frame.site >= 0 ? k.SitePose(q, frame.site) : k.TcpPose(q));
}

struct Hunt {
  int poses = 0;
  int original_found = 0;
  int solutions = 0;
  double worst_pos = 0, worst_rot = 0;
  int closed_form_poses = 0;
};

// FK -> IK -> FK on random configurations within the limits.
Hunt RoundTrip(const std::string& path, const std::string& tcp, int count, bool numeric,
               std::uint64_t seed = 7) {
  SceneOptions options =
      path.find("arm6.urdf") != std::string::npos ? testing::UrdfArmOptions(tcp) : SceneOptions{};
  options.tcp = tcp;
  auto scene = Scene::Load(path, options);
  Kinematics kinematics(scene);
  InverseKinematics ik(scene, scene->tcp());
  std::mt19937_64 rng(seed);
  Hunt h;
  IkOptions o;
  o.force_numeric = numeric;
  o.copies = false;
  for (int n = 0; n < count; ++n) {
    const JointVector q = Random(*scene, rng);
    const Pose target = MujocoPose(scene, kinematics, scene->tcp(), q);
    o.near = numeric ? Random(*scene, rng) : JointVector::Zero();
    const IkOutcome out = ik.Solve(target, o);
    ++h.poses;
    h.closed_form_poses += out.closed_form ? 1 : 0;
    bool found = false;
    for (const IkSolution& s : out.solutions) {
      ++h.solutions;
      EXPECT_TRUE(scene->WithinLimits(s.q));
      const Pose got = MujocoPose(scene, kinematics, scene->tcp(), s.q);
      h.worst_pos = std::max(h.worst_pos, (got.pos - target.pos).norm());
      h.worst_rot = std::max(h.worst_rot, RotationDistance(got.rot, target.rot));
      found = found || Gap(s.q, q) < 1e-7;
    }
    h.original_found += found ? 1 : 0;
  }
  return h;
}

// The closed form on every pose, the original among the solutions, all within 1e-9.
void ExpectClosedFormRoundTrips(const Hunt& h, const std::string& what) {
  EXPECT_EQ(h.closed_form_poses, h.poses) << what;
  EXPECT_EQ(h.original_found, h.poses) << what;
  EXPECT_LT(h.worst_pos, 1e-9) << what;
  EXPECT_LT(h.worst_rot, 1e-9) << what;
}

int Poses(int plain) { return testing::CaseCount("URPLAN_IK_POSES", plain, plain / 20); }

TEST(PendantPose, ParsesThePendantsFormAndMillimetres) {
  const PendantPose p = ParsePendantPose(" p[0.1, -0.2 ,0.3, 0, 3.14159, 0] ", false, "--pose");
  EXPECT_DOUBLE_EQ(p[0], 0.1);
  EXPECT_DOUBLE_EQ(p[1], -0.2);
  EXPECT_DOUBLE_EQ(p[4], 3.14159);
  const PendantPose mm = ParsePendantPose("100,-200,300,0.1,0.2,0.3", true, "--pose");
  EXPECT_DOUBLE_EQ(mm[0], 0.1);
  EXPECT_DOUBLE_EQ(mm[2], 0.3);
  EXPECT_DOUBLE_EQ(mm[5], 0.3);  // the rotation stays radians
  EXPECT_DOUBLE_EQ(ParsePendantPose("[1,2,3,0,0,0]", false, "x")[2], 3.0);
}

TEST(PendantPose, RefusesBadText) {
  auto message = [](const std::string& text) {
    try {
      ParsePendantPose(text, false, "--pose");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message("p[1,2,3,4,5]"), ::testing::HasSubstr("has 5 values; expected 6"));
  EXPECT_THAT(message("p[1,2,3,4,5,6,7]"), ::testing::HasSubstr("has 7 values"));
  EXPECT_THAT(message("p[1,nan,3,0,0,0]"), ::testing::HasSubstr("value 2 is not a finite"));
  EXPECT_THAT(message("p[1,2,3,0,0,inf]"), ::testing::HasSubstr("value 6 is not a finite"));
  EXPECT_THAT(message("p[1,2,3,0,0,63]"), ::testing::HasSubstr("rotation vector"));
  EXPECT_THAT(message("p[1,2,3,0,0,0"), ::testing::HasSubstr("without its ']'"));
  EXPECT_THAT(message("q[1,2,3,0,0,0]"), ::testing::HasSubstr("expected p[x, y, z"));
  EXPECT_THAT(message("p[1,,3,0,0,0]"), ::testing::HasSubstr("value 2 is empty"));
  EXPECT_THAT(message("p[a,2,3,0,0,0]"), ::testing::HasSubstr("'a') is not a number"));
  EXPECT_EQ(message("p[1,2,3,0,0,62.8]"), "accepted");  // 20 pi = 62.83
  EXPECT_THROW(ParsePoseFrame("tool", "--frame"), InputError);
  EXPECT_EQ(ParsePoseFrame("world", "--frame"), PoseFrame::kWorld);
}

TEST(PendantPose, RotationVectorsRoundTripAtEveryAngle) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n;
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3d axis(n(rng), n(rng), n(rng));
    axis.normalize();
    // Angles across [0, pi], both ends included.
    const double angle = i == 0 ? 0.0 : i == 1 ? kPi : kPi * (i % 100) / 99.0;
    const Eigen::Matrix3d r = RotationFromVector(axis * angle);
    EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-14);
    const Eigen::Vector3d back = RotationVector(r);
    EXPECT_NEAR(RotationDistance(RotationFromVector(back), r), 0, 1e-12);
    EXPECT_LE(back.norm(), kPi + 1e-12);
    if (angle > 1e-9 && angle < kPi - 1e-6) {
      EXPECT_NEAR((back - axis * angle).norm(), 0, 1e-12);
    }
  }
  // Longer vectors are the same rotations as their shorter equivalents.
  const Eigen::Vector3d r(0, 0, 2 * kPi + 0.5);
  EXPECT_NEAR(
      RotationDistance(RotationFromVector(r), RotationFromVector(Eigen::Vector3d(0, 0, 0.5))), 0,
      1e-12);
}

TEST(InverseKinematics, OurUr5HasTheClosedFormAndTheOffsetArmHasNot) {
  auto ur5 = Scene::Load(SourcePath("mjcf/ur5.xml"));
  EXPECT_TRUE(InverseKinematics(ur5, ur5->tcp()).closed_form());
  auto offset = Scene::Load(SourcePath("tests/data/offset_arm/offset_arm.xml"));
  InverseKinematics ik(offset, offset->tcp());
  EXPECT_FALSE(ik.closed_form());
  EXPECT_EQ(ik.structure_note(), "joints 2, 3 and 4 are not parallel");
  auto urdf = Scene::Load(SourcePath("tests/data/urdf_arm/arm6.urdf"),
                          testing::UrdfArmOptions("wrist_3_link:0,0,0.15"));
  EXPECT_TRUE(InverseKinematics(urdf, urdf->tcp()).closed_form());
}

// The product of exponentials read from the model is MuJoCo's kinematics.
TEST(InverseKinematics, ForwardIsMujocosKinematics) {
  for (const char* path :
       {"mjcf/ur5.xml", "mjcf/scenes/seed_workspace.xml", "tests/data/offset_arm/offset_arm.xml"}) {
    auto scene = Scene::Load(SourcePath(path));
    Kinematics k(scene);
    InverseKinematics ik(scene, scene->tcp());
    std::mt19937_64 rng(11);
    for (int n = 0; n < 500; ++n) {
      const JointVector q = Random(*scene, rng);
      const Pose a = ik.Forward(q), b = MujocoPose(scene, k, scene->tcp(), q);
      ASSERT_NEAR((a.pos - b.pos).norm(), 0, 1e-12) << path;
      ASSERT_NEAR(RotationDistance(a.rot, b.rot), 0, 1e-12) << path;
    }
  }
}

TEST(InverseKinematics, ClosedFormRoundTripsOnTheSeedWorkspace) {
  // The seed workspace mounts the UR5 at 22.5 degrees on the table: the base frame is not the
  // world's.
  const Hunt h =
      RoundTrip(SourcePath("mjcf/scenes/seed_workspace.xml"), "tcp", Poses(10000), false);
  ExpectClosedFormRoundTrips(h, "");
  EXPECT_GE(h.solutions, 4 * h.poses);  // most poses have all 8 branches
  std::printf("seed workspace: %d poses, %d solutions, worst %.2e m %.2e rad\n", h.poses,
              h.solutions, h.worst_pos, h.worst_rot);
}

TEST(InverseKinematics, ClosedFormRoundTripsOnTheUrdfArmAndTheFlange) {
  const Hunt urdf = RoundTrip(SourcePath("tests/data/urdf_arm/arm6.urdf"), "wrist_3_link:0,0,0.15",
                              Poses(5000), false);
  ExpectClosedFormRoundTrips(urdf, "urdf arm");
  const Hunt flange = RoundTrip(SourcePath("mjcf/ur5.xml"), "flange", Poses(5000), false);
  ExpectClosedFormRoundTrips(flange, "flange");
}

// The mesh arm (inline mesh hulls) among boxes, cylinders, an ellipsoid and a mesh post.
TEST(InverseKinematics, ClosedFormRoundTripsOnTheMeshArm) {
  const Hunt h =
      RoundTrip(SourcePath("tests/data/mesh_arm/mesh_cell.xml"), "tcp", Poses(2000), false);
  ExpectClosedFormRoundTrips(h, "");
}

TEST(InverseKinematics, ClosedFormRoundTripsOnMenageriesUr5e) {
  const std::string path = testing::SharedModel("menagerie_ur5e/scene_capsules.xml");
  URPLAN_REQUIRE_SHARED(path);
  const Hunt h = RoundTrip(path, "attachment_site", Poses(10000), false);
  ExpectClosedFormRoundTrips(h, "");
}

TEST(InverseKinematics, NumericSolverOnAnArmWithoutTheUrStructure) {
  const Hunt h =
      RoundTrip(SourcePath("tests/data/offset_arm/offset_arm.xml"), "tcp", Poses(200), false);
  EXPECT_EQ(h.closed_form_poses, 0);
  EXPECT_LT(h.worst_pos, 1e-9);
  EXPECT_LT(h.worst_rot, 1e-9);
  // Restarts from random configurations find the original nearly always (it is one of the
  // distinct solutions, and the first start is random here).
  EXPECT_GE(h.original_found, h.poses * 9 / 10);
  EXPECT_GE(h.solutions, 2 * h.poses);
}

// The closed form and the numeric solver agree: every numeric solution is a closed-form one.
TEST(InverseKinematics, ClosedFormAgreesWithTheNumericSolver) {
  auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  Kinematics k(scene);
  InverseKinematics ik(scene, scene->tcp());
  std::mt19937_64 rng(5);
  int numeric_total = 0, closed_total = 0;
  for (int n = 0; n < Poses(200); ++n) {
    const JointVector q = Random(*scene, rng);
    const Pose target = MujocoPose(scene, k, scene->tcp(), q);
    IkOptions o;
    o.copies = false;
    const IkOutcome closed = ik.Solve(target, o);
    o.force_numeric = true;
    const IkOutcome numeric = ik.Solve(target, o);
    ASSERT_FALSE(numeric.closed_form);
    for (const IkSolution& s : numeric.solutions) {
      bool among = false;
      for (const IkSolution& c : closed.solutions) among = among || Gap(c.q, s.q) < 1e-7;
      EXPECT_TRUE(among) << "a numeric solution the closed form lacks, pose " << n;
    }
    numeric_total += static_cast<int>(numeric.solutions.size());
    closed_total += static_cast<int>(closed.solutions.size());
  }
  // 49 starts find most of the closed form's branches.
  EXPECT_GE(numeric_total, closed_total / 2);
}

TEST(InverseKinematics, CopiesWithinTheLimits) {
  auto scene = Scene::Load(SourcePath("mjcf/ur5.xml"));
  Kinematics k(scene);
  InverseKinematics ik(scene, scene->tcp());
  const JointVector q = (JointVector() << 0.3, -1.2, 1.0, -1.3, -1.5, 0.4).finished();
  const IkOutcome out = ik.Solve(MujocoPose(scene, k, scene->tcp(), q));
  // UR5: every joint but the elbow (+-pi) turns +-2 pi: each branch has 2^5 copies, less where a
  // copy leaves the limits.
  int copies_of_q = 0;
  std::set<int> branches;
  for (const IkSolution& s : out.solutions) {
    copies_of_q += Gap(s.q, q) < 1e-9 ? 1 : 0;
    branches.insert(s.branch);
  }
  EXPECT_EQ(copies_of_q, 32);
  // Here the wrist flip of each shoulder leaves the wrist beyond the elbow's reach: 4 branches.
  EXPECT_EQ(branches.size(), 4u);
  EXPECT_EQ(out.solutions.size(), branches.size() * 32u);
}

TEST(InverseKinematics, WristSingularPosesGiveFiniteSolutionsThatReproduceThePose) {
  auto scene = Scene::Load(SourcePath("mjcf/ur5.xml"));
  Kinematics k(scene);
  InverseKinematics ik(scene, scene->tcp());
  // Joint 5 at 0: joint 6 turns about the same direction as joints 2-4.
  const JointVector q = (JointVector() << 0.3, -1.2, 1.0, -1.3, 0.0, 0.4).finished();
  const Pose target = MujocoPose(scene, k, scene->tcp(), q);
  IkOptions o;
  o.near = q;
  const IkOutcome out = ik.Solve(target, o);
  ASSERT_FALSE(out.solutions.empty());
  EXPECT_NE(std::find(out.singular.begin(), out.singular.end(), "wrist"), out.singular.end());
  bool found = false;
  for (const IkSolution& s : out.solutions) {
    ASSERT_TRUE(s.q.allFinite());
    const Pose got = MujocoPose(scene, k, scene->tcp(), s.q);
    EXPECT_LT((got.pos - target.pos).norm(), 1e-9);
    EXPECT_LT(RotationDistance(got.rot, target.rot), 1e-9);
    found = found || Gap(s.q, q) < 1e-7;  // joint 6 held at near's value
  }
  EXPECT_TRUE(found);
}

// Near (not at) the wrist singularity every branch is still there, and the pose is not called
// singular: joint 6 comes from vectors of length ~|sin(q5)|, not from `near`.
TEST(InverseKinematics, NearlySingularWristsKeepEveryBranch) {
  auto scene = Scene::Load(SourcePath("mjcf/ur5.xml"));
  Kinematics k(scene);
  InverseKinematics ik(scene, scene->tcp());
  const JointVector regular = (JointVector() << 0.3, -1.2, 1.0, -0.5, 0.4, 0.7).finished();
  IkOptions o;
  o.copies = false;
  const std::size_t branches =
      ik.Solve(MujocoPose(scene, k, scene->tcp(), regular), o).solutions.size();
  for (const double q5 : {1e-6, 3e-5, 1e-4, kPi - 1e-6, -2e-6}) {
    JointVector q = regular;
    q[4] = q5;
    const Pose target = MujocoPose(scene, k, scene->tcp(), q);
    const IkOutcome out = ik.Solve(target, o);
    EXPECT_TRUE(out.singular.empty()) << q5;
    EXPECT_EQ(out.solutions.size(), branches) << q5;
    std::set<int> seen;
    bool found = false;
    for (const IkSolution& s : out.solutions) {
      EXPECT_TRUE(seen.insert(s.branch).second) << q5;
      const Pose got = MujocoPose(scene, k, scene->tcp(), s.q);
      EXPECT_LT((got.pos - target.pos).norm(), 1e-9) << q5;
      EXPECT_LT(RotationDistance(got.rot, target.rot), 1e-9) << q5;
      found = found || Gap(s.q, q) < 1e-7;
    }
    EXPECT_TRUE(found) << q5;
  }
}

TEST(InverseKinematics, ElbowAndShoulderSingularitiesAreNamed) {
  auto scene = Scene::Load(SourcePath("mjcf/ur5.xml"));
  Kinematics k(scene);
  InverseKinematics ik(scene, scene->tcp());
  // The elbow stretched: joint 3 at 0.
  const JointVector stretched = (JointVector() << 0.3, -1.2, 0.0, -1.3, -1.5, 0.4).finished();
  const IkOutcome elbow = ik.Solve(MujocoPose(scene, k, scene->tcp(), stretched));
  EXPECT_NE(std::find(elbow.singular.begin(), elbow.singular.end(), "elbow"), elbow.singular.end());
  for (const IkSolution& s : elbow.solutions) ASSERT_TRUE(s.q.allFinite());
  bool found = false;
  for (const IkSolution& s : elbow.solutions) found = found || Gap(s.q, stretched) < 1e-6;
  EXPECT_TRUE(found);
}

TEST(InverseKinematics, UnreachablePosesSayWhy) {
  auto scene = Scene::Load(SourcePath("mjcf/ur5.xml"));
  InverseKinematics ik(scene, scene->tcp());
  Pose far;
  far.pos = Eigen::Vector3d(2.0, 0.0, 0.5);
  IkOutcome out = ik.Solve(far);
  EXPECT_TRUE(out.solutions.empty());
  EXPECT_THAT(out.message, ::testing::HasSubstr("out of reach"));
  Pose inside;  // the wrist centre on the base axis
  inside.pos = Eigen::Vector3d(0.0, 0.0, 0.3);
  out = ik.Solve(inside);
  EXPECT_TRUE(out.solutions.empty());
  EXPECT_FALSE(out.message.empty());
  // The numeric solver: none found, said so.
  IkOptions numeric;
  numeric.force_numeric = true;
  numeric.restarts = 5;
  out = ik.Solve(far, numeric);
  EXPECT_TRUE(out.solutions.empty());
  EXPECT_THAT(out.message, ::testing::HasSubstr("no solution from 6 starts"));
}

TEST(InverseKinematics, RefusesAFrameTheArmDoesNotMove) {
  auto scene = Scene::Load(SourcePath("mjcf/ur5.xml"), [] {
    SceneOptions o;
    o.tcp = "wrist_2_link";
    return o;
  }());
  try {
    InverseKinematics ik(scene, scene->tcp());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("is not moved by the arm joint 'wrist_3_joint'"));
  }
}

TEST(InverseKinematics, WorldFrameTargetsGoThroughTheMount) {
  auto scene = Scene::Load(SourcePath("mjcf/scenes/seed_workspace.xml"));
  CollisionChecker checker(scene);
  Kinematics k(scene);
  const JointVector q = (JointVector() << -2.6, -1.4, 1.3, -1.5, -1.57, 0.0).finished();
  const Pose world = k.TcpPose(q);
  PoseTarget target;
  target.pose = ToPendant(world);
  target.frame = PoseFrame::kWorld;
  IkOptions o;
  o.near = q;
  const IkReport report = SolvePose(scene, target, checker, o);
  ASSERT_FALSE(report.candidates.empty());
  EXPECT_LT(Gap(report.candidates[0].q, q), 1e-7);
  EXPECT_LT((report.candidates[0].q - q).norm(), 1e-7);  // nearest first, no copy
  // Valid ones first.
  bool seen_invalid = false;
  for (const IkCandidate& c : report.candidates) {
    if (!c.valid) seen_invalid = true;
    EXPECT_FALSE(seen_invalid && c.valid);
    EXPECT_EQ(c.valid, checker.IsValid(c.q));
  }
  // The same pose in the base frame differs from the world's: the mount is turned 22.5 degrees.
  const PendantPose base = ToPendant(WorldToBase(*scene, world));
  EXPECT_GT(std::abs(base[0] - target.pose[0]) + std::abs(base[1] - target.pose[1]), 0.01);
}

}  // namespace
}  // namespace urplan
