// Users' own arms end to end (issue 14): an arm of our own with mesh collision geoms among boxes,
// cylinders, an ellipsoid and a mesh post (tests/data/mesh_arm), and MuJoCo Menagerie's UR5e among
// capsules (../shared/models). Each problem is planned from the command line for twenty seeds;
// every solved path is re-checked on MuJoCo's contact test, verified, exported and verified again
// as a program. The UR5e's clearances are held to an independent reference from surface samples.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "src/certify/motion_validator.h"
#include "src/collision/collision_checker.h"
#include "src/io/trajectory_file.h"
#include "src/model/problem.h"
#include "src/model/scene.h"
#include "tests/test_util.h"
#include "tests/user_arm_problems.h"

namespace urplan {
namespace {

using testing::RunCli;
using testing::SourcePath;
using testing::UserProblem;

constexpr int kSeeds = 20;
constexpr int kMinSolved = 19;

const std::string kMeshArm = SourcePath("tests/data/mesh_arm/mesh_arm.xml");
const std::string kMeshCell = SourcePath("tests/data/mesh_arm/mesh_cell.xml");

// Every segment at samples `resolution` apart on every joint: the first sample MuJoCo's contact
// test (margin 0) or the limits refuse, if any.
std::optional<std::string> FirstInvalidSample(CollisionChecker& checker, const Path& path,
                                              double resolution) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int n = SegmentPieces(path[i - 1], path[i], resolution);
    for (int k = 0; k <= n; ++k) {
      const JointVector q = path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(k) / n);
      if (!checker.IsValid(q)) {
        return "segment " + std::to_string(i - 1) + " sample " + std::to_string(k) + "/" +
               std::to_string(n);
      }
    }
  }
  return std::nullopt;
}

// "urplan plan: rrt-connect solved in 12.3 ms (...": the milliseconds, or -1.
double SolvedMs(const std::string& err) {
  const auto at = err.find(" solved in ");
  if (at == std::string::npos) return -1;
  return std::stod(err.substr(at + 11));
}

class UserArmsProblem : public ::testing::TestWithParam<UserProblem> {
 protected:
  void SetUp() override {
    if (!GetParam().shared_scene.empty()) {
      URPLAN_REQUIRE_SHARED(testing::SharedModel(GetParam().shared_scene));
    }
    problem_path_ = testing::UserProblemFile(GetParam(), dir_);
    problem_ = LoadProblem(problem_path_);
    scene_ = Scene::Load(problem_.scene_path, problem_.scene_options);
    scene_args_ = {"--scene", problem_.scene_path};
    if (!problem_.scene_options.tcp.empty()) {
      scene_args_.insert(scene_args_.end(), {"--tcp", problem_.scene_options.tcp});
    }
  }
  std::vector<std::string> WithScene(std::vector<std::string> args) const {
    args.insert(args.begin() + 1, scene_args_.begin(), scene_args_.end());
    return args;
  }
  std::string Out(const std::string& name) const { return (dir_.path() / name).string(); }

  testing::TempDir dir_;
  std::string problem_path_;
  Problem problem_;
  std::shared_ptr<const Scene> scene_;
  std::vector<std::string> scene_args_;
};

// The problem makes the planner work: start and goal are valid, the straight joint-space line
// between them is not.
TEST_P(UserArmsProblem, StartAndGoalAreValidAndTheStraightLineCollides) {
  CollisionChecker checker(scene_);
  Contact nearest;
  EXPECT_TRUE(checker.IsValid(problem_.start));
  EXPECT_TRUE(checker.IsValid(problem_.goal));
  const auto hit = FirstInvalidSample(checker, {problem_.start, problem_.goal}, DegToRad(0.5));
  ASSERT_TRUE(hit.has_value()) << "the straight line is free: the problem is too easy";
  // Close to obstacles at both ends: within 0.15 m of something.
  EXPECT_LT(checker.Clearance(problem_.start, 1.0, &nearest), 0.15);
  EXPECT_LT(checker.Clearance(problem_.goal, 1.0, &nearest), 0.15);
}

// Runs the commands, two processes at a time (the checks are single-threaded; process start and
// scene loading dominate), and returns their results in order.
std::vector<testing::CliResult> RunAll(const std::vector<std::vector<std::string>>& commands) {
  std::vector<testing::CliResult> results(commands.size());
  for (std::size_t i = 0; i < commands.size(); i += 2) {
    testing::CliProcess first(commands[i]);
    std::unique_ptr<testing::CliProcess> second;
    if (i + 1 < commands.size()) second = std::make_unique<testing::CliProcess>(commands[i + 1]);
    results[i] = first.Wait();
    if (second) results[i + 1] = second->Wait();
  }
  return results;
}

// Twenty seeds of the default planner from the command line; each solved path is free at 0.1°
// on MuJoCo's contact test, verifies, and exports a program that verifies. A seed may fail
// (status uncertified: the search's sampled checks passed a segment the certifier refused).
TEST_P(UserArmsProblem, PlansTwentySeedsWhosePathsVerifyAndExport) {
  std::vector<std::vector<std::string>> plans;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    plans.push_back({"plan", "--problem", problem_path_, "--seed", std::to_string(seed), "--out",
                     Out("t" + std::to_string(seed) + ".json")});
  }
  const auto planned = RunAll(plans);

  CollisionChecker checker(scene_);
  std::vector<double> solved_ms;
  std::vector<std::vector<std::string>> checks;  // verify, export for each solved seed
  std::vector<int> solved_seeds;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto& plan = planned[seed - 1];
    ASSERT_TRUE(plan.exit_code == 0 || plan.exit_code == 1) << plan.err;
    if (plan.exit_code != 0) {
      std::printf("[ user arm ] %s seed %d not solved: %s", GetParam().name.c_str(), seed,
                  plan.err.c_str());
      std::fflush(stdout);  // before the next fork, which would copy the buffer
      continue;
    }
    solved_ms.push_back(SolvedMs(plan.err));
    solved_seeds.push_back(seed);
    const std::string trajectory = Out("t" + std::to_string(seed) + ".json");
    const Path path = LoadTrajectory(trajectory, *scene_);
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path.front(), problem_.start);
    EXPECT_EQ(path.back(), problem_.goal);
    const auto bad = FirstInvalidSample(checker, path, DegToRad(0.1));
    EXPECT_FALSE(bad.has_value()) << *bad;
    checks.push_back(WithScene({"verify", trajectory, "--problem", problem_path_}));
    checks.push_back(
        WithScene({"export", trajectory, "--out", Out("p" + std::to_string(seed) + ".script"),
                   "--problem", problem_path_}));
  }
  const auto checked = RunAll(checks);
  std::vector<std::vector<std::string>> script_checks;
  for (std::size_t i = 0; i < solved_seeds.size(); ++i) {
    SCOPED_TRACE("seed " + std::to_string(solved_seeds[i]));
    const auto& verify = checked[2 * i];
    EXPECT_EQ(verify.exit_code, 0) << verify.out << verify.err;
    const auto& exported = checked[2 * i + 1];
    EXPECT_EQ(exported.exit_code, 0) << exported.out << exported.err;
    script_checks.push_back(
        WithScene({"verify", Out("p" + std::to_string(solved_seeds[i]) + ".script"), "--problem",
                   problem_path_}));
  }
  const auto scripts = RunAll(script_checks);
  for (std::size_t i = 0; i < solved_seeds.size(); ++i) {
    EXPECT_EQ(scripts[i].exit_code, 0)
        << "seed " << solved_seeds[i] << ": " << scripts[i].out << scripts[i].err;
  }

  const int solved = static_cast<int>(solved_ms.size());
  EXPECT_GE(solved, kMinSolved);
  std::sort(solved_ms.begin(), solved_ms.end());
  const double median = solved == 0 ? 0 : solved_ms[solved / 2];
  std::printf("[ user arm ] %s: %d/%d solved, median plan %.1f ms\n", GetParam().name.c_str(),
              solved, kSeeds, median);
  std::fflush(stdout);
  RecordProperty("solved", solved);
  RecordProperty("median_plan_ms", std::to_string(median));
}

INSTANTIATE_TEST_SUITE_P(UserArms, UserArmsProblem, ::testing::ValuesIn(testing::kUserProblems),
                         [](const auto& info) { return info.param.name; });

// The fixture is what it claims: every arm geom a mesh, and an obstacle of each other type.
TEST(UserArmsFixtures, MeshArmCollidesThroughMeshesAmongEveryConvexType) {
  const auto scene = Scene::Load(kMeshCell);
  const mjModel* m = scene->model();
  std::multiset<int> obstacle_types;
  int arm_geoms = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
    if (scene->geom_role(g) == GeomRole::kEnvironment) {
      obstacle_types.insert(m->geom_type[g]);
    } else {
      EXPECT_EQ(m->geom_type[g], mjGEOM_MESH) << scene->GeomName(g);
      ++arm_geoms;
    }
  }
  EXPECT_EQ(arm_geoms, 9);
  EXPECT_GE(obstacle_types.count(mjGEOM_BOX), 3u);  // the table, a block, a rotated wall
  EXPECT_EQ(obstacle_types.count(mjGEOM_CYLINDER), 2u);
  EXPECT_EQ(obstacle_types.count(mjGEOM_ELLIPSOID), 1u);
  EXPECT_EQ(obstacle_types.count(mjGEOM_MESH), 1u);
  EXPECT_EQ(obstacle_types.count(mjGEOM_CAPSULE), 0u);
  // The arm alone loads as a scene of its own, with the same chain and TCP.
  const auto arm = Scene::Load(kMeshArm);
  EXPECT_EQ(arm->joint_names(), scene->joint_names());
  EXPECT_TRUE(arm->has_tcp());
}

// --- clearance against an independent reference ---------------------------------------------

// A geom as placed: its MuJoCo type, centre, axes (columns) and sizes.
struct PlacedGeom {
  int type = -1;
  Eigen::Vector3d pos;
  Eigen::Matrix3d rot;
  Eigen::Vector3d size;
};

PlacedGeom PlaceGeom(const mjModel* m, const mjData* d, int g) {
  PlacedGeom p;
  p.type = m->geom_type[g];
  p.pos = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
  p.rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
  p.size = Eigen::Map<const Eigen::Vector3d>(m->geom_size + 3 * g);
  return p;
}

bool IsRounded(const PlacedGeom& g) { return g.type == mjGEOM_SPHERE || g.type == mjGEOM_CAPSULE; }

// A sphere or capsule is the set of points within size[0] of a segment (a point for a sphere).
struct Rounded {
  Eigen::Vector3d a, b;
  double radius;
};

Rounded RoundedOf(const PlacedGeom& g) {
  const double half = g.type == mjGEOM_CAPSULE ? g.size[1] : 0.0;
  return {g.pos - half * g.rot.col(2), g.pos + half * g.rot.col(2), g.size[0]};
}

double PointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Points on a cylinder's surface (side and both discs) no more than `spacing` apart along each
// grid direction, so that every surface point is within `spacing` of one.
std::vector<Eigen::Vector3d> CylinderSurface(const PlacedGeom& g, double spacing) {
  const double r = g.size[0], h = g.size[1];
  std::vector<Eigen::Vector3d> local;
  const int rows = static_cast<int>(std::ceil(2 * h / spacing));
  const int around = static_cast<int>(std::ceil(2 * kPi * r / spacing));
  for (int i = 0; i <= rows; ++i) {
    const double z = -h + 2 * h * i / rows;
    for (int j = 0; j < around; ++j) {
      const double a = 2 * kPi * j / around;
      local.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  const int rings = static_cast<int>(std::ceil(r / spacing));
  for (int k = 0; k <= rings; ++k) {
    const double rho = r * k / rings;
    const int n = std::max(1, static_cast<int>(std::ceil(2 * kPi * rho / spacing)));
    for (int j = 0; j < n; ++j) {
      const double a = 2 * kPi * j / n;
      local.emplace_back(rho * std::cos(a), rho * std::sin(a), h);
      local.emplace_back(rho * std::cos(a), rho * std::sin(a), -h);
    }
  }
  std::vector<Eigen::Vector3d> world;
  world.reserve(local.size());
  for (const auto& p : local) world.push_back(g.pos + g.rot * p);
  return world;
}

// An upper bound on the distance of two geoms, and how far above the true distance it can be:
// the least exact distance from sample points of one geom to the other (a sphere or capsule,
// whose point distance is exact). Capsule pairs sample one core segment every 0.05 mm;
// a cylinder's whole surface is sampled every 1 mm.
struct Reference {
  double distance;
  double resolution;
};

std::optional<Reference> ReferenceDistance(const PlacedGeom& g1, const PlacedGeom& g2) {
  const PlacedGeom* sampled = &g1;
  const PlacedGeom* exact = &g2;
  if (!IsRounded(*exact)) std::swap(sampled, exact);
  if (!IsRounded(*exact)) return std::nullopt;
  const Rounded target = RoundedOf(*exact);
  double best = std::numeric_limits<double>::infinity();
  if (IsRounded(*sampled)) {
    const Rounded core = RoundedOf(*sampled);
    constexpr double kStep = 5e-5;
    const int n = std::max(1, static_cast<int>(std::ceil((core.b - core.a).norm() / kStep)));
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d p = core.a + (core.b - core.a) * (static_cast<double>(i) / n);
      best = std::min(best, PointSegmentDistance(p, target.a, target.b));
    }
    return Reference{best - core.radius - target.radius, kStep};
  }
  if (sampled->type != mjGEOM_CYLINDER) return std::nullopt;
  constexpr double kSpacing = 1e-3;
  for (const auto& p : CylinderSurface(*sampled, kSpacing)) {
    best = std::min(best, PointSegmentDistance(p, target.a, target.b));
  }
  return Reference{best - target.radius, kSpacing};
}

TEST(UserArmsClearance, MenagerieUr5eAgreesWithSurfaceSamplesAt200Configurations) {
  const std::string path = testing::SharedModel(testing::kUr5eScene);
  URPLAN_REQUIRE_SHARED(path);
  SceneOptions options;
  options.tcp = testing::kUr5eTcp;
  const auto scene = Scene::Load(path, options);
  CollisionChecker checker(scene);
  const mjModel* m = scene->query_model();
  const auto& pairs = scene->collision_pairs();

  std::mt19937_64 rng(14);
  int configurations = 0, compared = 0, cylinder_pairs = 0;
  double worst_gap = 0;  // reference - checker
  std::vector<double> distances;
  // 200 configurations (80 in sanitizer builds, where the reference distances are slow).
  const int want = testing::CaseCount("URPLAN_UR5E_CONFIGS", 200, 80);
  while (configurations < want) {
    JointVector q;
    for (int i = 0; i < kArmJoints; ++i) {
      q[i] = std::uniform_real_distribution<double>(scene->lower()[i], scene->upper()[i])(rng);
    }
    if (!checker.IsValid(q)) continue;
    ++configurations;
    checker.PairDistances(q, 1.0, &distances);
    const mjData* d = checker.data();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const PlacedGeom g1 = PlaceGeom(m, d, pairs[k].geom1);
      const PlacedGeom g2 = PlaceGeom(m, d, pairs[k].geom2);
      // Only pairs that can be within 0.1 m (bounding spheres, independent of the checker).
      const double spheres = (g1.pos - g2.pos).norm() - m->geom_rbound[pairs[k].geom1] -
                             m->geom_rbound[pairs[k].geom2];
      if (spheres >= 0.1) continue;
      const auto reference = ReferenceDistance(g1, g2);
      ASSERT_TRUE(reference.has_value()) << "no reference for " << scene->GeomName(pairs[k].geom1)
                                         << " vs " << scene->GeomName(pairs[k].geom2);
      if (reference->distance >= 0.1) continue;
      ++compared;
      if (g1.type == mjGEOM_CYLINDER || g2.type == mjGEOM_CYLINDER) ++cylinder_pairs;
      const std::string what = scene->GeomName(pairs[k].geom1) + " vs " +
                               scene->GeomName(pairs[k].geom2) + " at configuration " +
                               std::to_string(configurations);
      // A lower bound: never above the sampled distance, which is above the true one.
      EXPECT_LE(distances[k], reference->distance + 1e-6) << what;
      // And a close one: within 1 mm of the truth (the reference is within its resolution).
      EXPECT_LE(reference->distance - distances[k], 1e-3 + reference->resolution) << what;
      worst_gap = std::max(worst_gap, reference->distance - distances[k]);
    }
  }
  std::printf(
      "[ user arm ] UR5e clearance: %d pairs within 0.1 m compared (%d with the cylinder), "
      "largest reference - checker %.3g m\n",
      compared, cylinder_pairs, worst_gap);
  EXPECT_GE(compared, want);
  EXPECT_GE(cylinder_pairs, want / 20);
}

}  // namespace
}  // namespace urplan
