// A URDF arm (tests/data/urdf_arm/arm6.urdf), compiled by MuJoCo 2.2 itself: the arm is found,
// the base stays a body of its own (fusestatic="false") so that it does not collide with the
// shoulder, the obstacles are world geoms, and urplan plans, re-checks, verifies and exports on it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "src/collision/collision_checker.h"
#include "src/io/trajectory_file.h"
#include "src/model/problem.h"
#include "src/model/scene.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

const std::string kArm = SourcePath("tests/data/urdf_arm/arm6.urdf");

int Body(const Scene& scene, const char* name) {
  return mj_name2id(scene.model(), mjOBJ_BODY, name);
}

TEST(UrdfArm, LoadsTheChainBaseAndObstacles) {
  const auto scene = Scene::Load(kArm, testing::UrdfArmOptions());
  const std::array<std::string, kArmJoints> joints = {"shoulder_pan_joint", "shoulder_lift_joint",
                                                      "elbow_joint",        "wrist_1_joint",
                                                      "wrist_2_joint",      "wrist_3_joint"};
  EXPECT_EQ(scene->joint_names(), joints);
  for (int i = 0; i < kArmJoints; ++i) {
    const double limit = i == 2 ? kPi : 2 * kPi;
    EXPECT_NEAR(scene->lower()[i], -limit, 1e-12) << i;
    EXPECT_NEAR(scene->upper()[i], limit, 1e-12) << i;
  }
  EXPECT_FALSE(scene->has_tcp());  // no site 'tcp' in a URDF: --tcp BODY:X,Y,Z names one
  const mjModel* m = scene->model();
  ASSERT_GE(Body(*scene, "base_link"), 1);
  ASSERT_GE(Body(*scene, "tool0"), 1);  // fixed links stay bodies with fusestatic="false"
  int base = 0, arm = 0, environment = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    const GeomRole role = scene->geom_role(g);
    base += role == GeomRole::kBase;
    arm += role == GeomRole::kArm;
    environment += role == GeomRole::kEnvironment;
    if (role == GeomRole::kBase) {
      EXPECT_EQ(m->geom_bodyid[g], Body(*scene, "base_link"));
    }
    if (role == GeomRole::kEnvironment) {
      EXPECT_EQ(m->body_weldid[m->geom_bodyid[g]], 0);
    }
  }
  EXPECT_EQ(base, 1);
  EXPECT_EQ(arm, 8);
  EXPECT_EQ(environment, 4);  // table, post, shelf, beam
  // The base and the shoulder overlap at the joint (as MuJoCo's own mj_collision reports: its
  // parent filter skips bodies welded to the world); urplan pairs neither them nor the base
  // with the obstacles.
  for (const GeomPair& p : scene->collision_pairs()) {
    const int b1 = m->geom_bodyid[p.geom1], b2 = m->geom_bodyid[p.geom2];
    const bool has_base = b1 == Body(*scene, "base_link") || b2 == Body(*scene, "base_link");
    const bool has_shoulder =
        b1 == Body(*scene, "shoulder_link") || b2 == Body(*scene, "shoulder_link");
    EXPECT_FALSE(has_base && has_shoulder);
  }
  CollisionChecker checker(scene);
  EXPECT_TRUE(
      checker.IsValid((JointVector() << 0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0).finished()));
}

TEST(UrdfArm, FusedStaticLinksPutTheBaseOnTheWorld) {
  // Without the <mujoco><compiler fusestatic="false"/> extension MuJoCo fuses base_link into
  // the world: its geom becomes an obstacle like any other, touching the shoulder in every pose.
  // This is why the shipped URDF keeps it (docs/MANUAL.md: the URDF route).
  std::string text = testing::ReadFile(kArm);
  const std::string keep = "<compiler fusestatic=\"false\" ";
  ASSERT_NE(text.find(keep), std::string::npos);
  text.replace(text.find(keep), keep.size(), "<compiler ");
  testing::TempDir dir;
  const auto scene = Scene::Load(dir.Write("fused.urdf", text));
  EXPECT_EQ(mj_name2id(scene->model(), mjOBJ_BODY, "base_link"), -1);
  const auto r = RunCli({"check", "--scene", dir.path().string() + "/fused.urdf", "--q",
                         "0,-90,90,-90,-90,0", "--deg"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.out, HasSubstr("shoulder_link/geom0"));
}

// Every segment sampled at <= 0.1 degree on its fastest joint, with MuJoCo's contact test
// (margin 0): the first configuration in contact, or -1.
int FirstContact(CollisionChecker& checker, const Path& path, JointVector* where) {
  const double step = kPi / 1800;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const JointVector d = path[i + 1] - path[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.cwiseAbs().maxCoeff() / step)));
    for (int k = 0; k <= n; ++k) {
      const JointVector q = path[i] + d * (static_cast<double>(k) / n);
      if (!checker.IsValid(q)) {
        *where = q;
        return static_cast<int>(i);
      }
    }
  }
  return -1;
}

struct PlanningCase {
  const char* problem;
  std::vector<std::string> options;  // added to `urplan plan`
};

class UrdfPlanning : public ::testing::TestWithParam<PlanningCase> {};

TEST_P(UrdfPlanning, SolvesNineteenOfTwentySeedsAndEveryPathHolds) {
  const std::string problem_path =
      SourcePath(std::string("tests/data/urdf_arm/") + GetParam().problem);
  const Problem problem = LoadProblem(problem_path);
  const auto scene = Scene::Load(problem.scene_path, problem.scene_options);
  ASSERT_TRUE(scene->has_tcp());
  CollisionChecker checker(scene);
  // The problem needs a planner: start and goal are valid, the straight line between them is not.
  ASSERT_TRUE(checker.IsValid(problem.start));
  ASSERT_TRUE(checker.IsValid(problem.goal));
  JointVector where;
  ASSERT_GE(FirstContact(checker, {problem.start, problem.goal}, &where), 0);

  testing::TempDir dir;
  int solved = 0;
  for (int seed = 1; seed <= 20; ++seed) {
    const std::string out = (dir.path() / ("s" + std::to_string(seed) + ".json")).string();
    std::vector<std::string> args = {
        "plan", "--problem", problem_path, "--seed", std::to_string(seed), "--out", out};
    args.insert(args.end(), GetParam().options.begin(), GetParam().options.end());
    const auto plan = RunCli(args);
    if (plan.exit_code != 0) {
      EXPECT_EQ(plan.exit_code, 1) << plan.err;  // no path found, not an error
      continue;
    }
    ++solved;
    const Path path = LoadTrajectory(out, *scene);
    ASSERT_GE(path.size(), 2u);
    const int segment = FirstContact(checker, path, &where);
    EXPECT_EQ(segment, -1) << "seed " << seed << ": contact on segment " << segment << " at "
                           << where.transpose();
    const auto verify =
        RunCli({"verify", "--scene", problem.scene_path, out, "--problem", problem_path});
    EXPECT_EQ(verify.exit_code, 0) << "seed " << seed << ": " << verify.err;
    const auto exported =
        RunCli({"export", "--scene", problem.scene_path, out, "--exclude", testing::kUrdfArmExclude,
                "--out", (dir.path() / "p.script").string()});
    EXPECT_EQ(exported.exit_code, 0) << "seed " << seed << ": " << exported.err;
    // The program says what was not checked.
    EXPECT_THAT(testing::ReadFile((dir.path() / "p.script").string()),
                HasSubstr("not checked (--exclude): the body pairs base_link:shoulder_link"));
  }
  EXPECT_GE(solved, 19) << GetParam().problem;
  std::printf("[ urdf     ] %s: solved %d/20\n", GetParam().problem, solved);
}

INSTANTIATE_TEST_SUITE_P(Problems, UrdfPlanning,
                         ::testing::Values(PlanningCase{"around_post.json", {}},
                                           PlanningCase{"over_shelf.json", {}}),
                         [](const auto& info) {
                           const std::string name = info.param.problem;
                           return name.substr(0, name.find('.'));
                         });

}  // namespace
}  // namespace urplan
