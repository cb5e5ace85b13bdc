// The planners on the seed problem and on problems that must fail, and their post-processing.
#include "planners/planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::SourcePath;

struct Loaded {
  Problem problem;
  std::shared_ptr<const Scene> scene;
};

Loaded LoadSeed(const std::string& path = SourcePath("mjcf/problems/seed.json")) {
  Loaded l{LoadProblem(path), nullptr};
  l.scene = Scene::Load(l.problem.scene_path, l.problem.scene_options);
  return l;
}

// Re-checks every segment at `resolution` on the unpadded geometry; returns the first bad sample.
bool PathIsFree(const Scene& scene, const Path& path, double resolution, std::string* where) {
  auto shared = std::shared_ptr<const Scene>(&scene, [](const Scene*) {});
  CollisionChecker checker(shared);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int n = SegmentPieces(path[i - 1], path[i], resolution);
    for (int k = 0; k <= n; ++k) {
      const JointVector q = path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(k) / n);
      if (!checker.IsValid(q)) {
        *where = "segment " + std::to_string(i - 1) + " sample " + std::to_string(k);
        return false;
      }
    }
  }
  return true;
}

class PlannerOnSeed : public ::testing::TestWithParam<std::string> {};

// Plans seeds 1..n on two threads (one checker each: the scene is shared read-only).
std::vector<PlanResult> PlanSeeds(const std::string& planner, const Loaded& problem, int n,
                                  double time_limit) {
  std::vector<PlanResult> results(n);
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i = next++; i < n; i = next++) {
      PlannerOptions options;
      options.seed = static_cast<std::uint64_t>(i + 1);
      options.time_limit = time_limit;
      results[i] =
          PlanPath(planner, problem.scene, problem.problem.start, problem.problem.goal, options);
    }
  };
  std::thread other(work);
  work();
  other.join();
  return results;
}

TEST_P(PlannerOnSeed, SolvesTwentySeedsWithFreePostProcessedPaths) {
  const Loaded seed = LoadSeed();
  // The report's RRT needs up to ~20 s on some seeds of this problem; its budget is its
  // iterations (PlannerOptions::max_iterations), the clock only a safety net.
  const auto results = PlanSeeds(GetParam(), seed, 20, testing::kSafetyNetSeconds);
  for (int i = 0; i < 20; ++i) {
    const PlanResult& r = results[i];
    const int s = i + 1;
    ASSERT_EQ(r.status, PlanStatus::kSolved) << "seed " << s << ": " << r.message;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), seed.problem.start);
    EXPECT_EQ(r.path.back(), seed.problem.goal);
    EXPECT_EQ(r.raw_path.front(), seed.problem.start);
    EXPECT_EQ(r.raw_path.back(), seed.problem.goal);
    std::string where;
    EXPECT_TRUE(PathIsFree(*seed.scene, r.path, DegToRad(0.1), &where))
        << "seed " << s << " " << where;
    EXPECT_LE(r.stats.length, r.stats.raw_length + 1e-12) << "seed " << s;
    EXPECT_LE(r.stats.waypoints, r.stats.raw_waypoints);
    EXPECT_EQ(r.stats.waypoints, static_cast<int>(r.path.size()));
    EXPECT_GT(r.stats.min_clearance, 0.0);
    EXPECT_GT(r.stats.checks, 0);
  }
}

TEST_P(PlannerOnSeed, SameSeedSamePathDifferentSeedsDifferentPaths) {
  const Loaded seed = LoadSeed();
  PlannerOptions options;
  options.time_limit = testing::kSafetyNetSeconds;
  std::set<std::vector<double>> raw_paths;
  for (std::uint64_t s = 1; s <= 5; ++s) {
    options.seed = s;
    const PlanResult a =
        PlanPath(GetParam(), seed.scene, seed.problem.start, seed.problem.goal, options);
    const PlanResult b =
        PlanPath(GetParam(), seed.scene, seed.problem.start, seed.problem.goal, options);
    ASSERT_EQ(a.status, PlanStatus::kSolved);
    EXPECT_EQ(a.path, b.path) << "seed " << s;
    EXPECT_EQ(a.raw_path, b.raw_path) << "seed " << s;
    EXPECT_EQ(a.stats.checks, b.stats.checks);
    std::vector<double> flat;
    for (const auto& q : a.raw_path) flat.insert(flat.end(), q.data(), q.data() + kArmJoints);
    raw_paths.insert(flat);
  }
  // The potential field is a descent: its seed matters only once it walks out of a minimum,
  // which it does not need to on the seed problem.
  if (GetParam() != "pf") {
    EXPECT_GE(raw_paths.size(), 4u);
  }
}

TEST_P(PlannerOnSeed, StartInCollisionIsReportedBeforePlanning) {
  const Loaded seed = LoadSeed();
  const JointVector start =
      (JointVector() << -212.5, -80, 75, -85, -90, 0).finished() * (kPi / 180);
  const PlanResult r = PlanPath(GetParam(), seed.scene, start, seed.problem.goal, PlannerOptions{});
  EXPECT_EQ(r.status, PlanStatus::kInvalidStart);
  EXPECT_THAT(r.message, HasSubstr("start is in collision: obs_post vs"));
  EXPECT_EQ(r.stats.iterations, 0);
  EXPECT_TRUE(r.path.empty());
}

TEST_P(PlannerOnSeed, GoalOutsideLimitsIsReported) {
  const Loaded seed = LoadSeed();
  JointVector goal = seed.problem.goal;
  goal[2] = DegToRad(190);
  const PlanResult r = PlanPath(GetParam(), seed.scene, seed.problem.start, goal, PlannerOptions{});
  EXPECT_EQ(r.status, PlanStatus::kInvalidGoal);
  EXPECT_THAT(r.message, HasSubstr("elbow_joint = 190° is outside [-180°, 180°]"));
}

TEST_P(PlannerOnSeed, UnreachableGoalEndsAtTheTimeLimit) {
  // A wall through the workspace separates start and goal.
  const Loaded wall = LoadSeed(SourcePath("tests/data/wall.json"));
  PlannerOptions options;
  options.time_limit = 0.3;
  const PlanResult r =
      PlanPath(GetParam(), wall.scene, wall.problem.start, wall.problem.goal, options);
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_THAT(r.message, HasSubstr("no path found within the time limit"));
  // Bounded by the limit: a safety net only (a busy machine may stretch the last check), the
  // status above is the verdict.
  EXPECT_LT(r.stats.total_ms, 300 + 30000);
  EXPECT_TRUE(r.path.empty());
}

TEST_P(PlannerOnSeed, IterationLimitIsItsOwnStatus) {
  const Loaded wall = LoadSeed(SourcePath("tests/data/wall.json"));
  PlannerOptions options;
  options.max_iterations = 50;
  const PlanResult r =
      PlanPath(GetParam(), wall.scene, wall.problem.start, wall.problem.goal, options);
  EXPECT_EQ(r.status, PlanStatus::kMaxIterations);
  EXPECT_EQ(r.stats.iterations, 50);
}

INSTANTIATE_TEST_SUITE_P(Planners, PlannerOnSeed, ::testing::Values("rrt", "rrt-connect", "pf"),
                         [](const auto& info) {
                           if (info.param == "rrt") return std::string("Rrt");
                           if (info.param == "pf") return std::string("PotentialField");
                           return std::string("RrtConnect");
                         });

TEST(Planner, UnknownPlannerIsBadInput) {
  const Loaded seed = LoadSeed();
  EXPECT_THROW(PlanPath("prm", seed.scene, seed.problem.start, seed.problem.goal, {}), InputError);
}

TEST(Planner, RrtConnectMeetsTheSeedTargets) {
  // Post-processed paths on the seed problem have at most 6 waypoints, over 50 seeds.
  const Loaded seed = LoadSeed();
  const auto results = PlanSeeds("rrt-connect", seed, 50, 5.0);
  for (std::size_t i = 0; i < results.size(); ++i) {
    ASSERT_EQ(results[i].status, PlanStatus::kSolved);
    EXPECT_LE(results[i].stats.waypoints, 6) << "seed " << i + 1;
  }
}

TEST(Planner, StartEqualToGoalIsATrivialPath) {
  const Loaded seed = LoadSeed();
  const PlanResult r =
      PlanPath("rrt", seed.scene, seed.problem.start, seed.problem.start, PlannerOptions{});
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(r.path.front(), seed.problem.start);
  EXPECT_EQ(r.path.back(), seed.problem.start);
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

// The report's RRT a quarter of the way along the seed problem (milliseconds; under the
// sanitizers, where the 20-seed test is left out): tree growth, goal bias, post-processing.
TEST(Planner, ReportRrtSolvesAShortProblem) {
  const Loaded seed = LoadSeed();
  const JointVector goal = seed.problem.start + 0.25 * (seed.problem.goal - seed.problem.start);
  PlannerOptions options;
  options.time_limit = testing::kSafetyNetSeconds;
  for (std::uint64_t s = 1; s <= 3; ++s) {
    options.seed = s;
    const PlanResult r = PlanPath("rrt", seed.scene, seed.problem.start, goal, options);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    EXPECT_EQ(r.path.front(), seed.problem.start);
    EXPECT_EQ(r.path.back(), goal);
    std::string where;
    EXPECT_TRUE(PathIsFree(*seed.scene, r.path, DegToRad(0.1), &where)) << where;
    EXPECT_GT(r.stats.iterations, 0);
  }
}

}  // namespace
}  // namespace urplan
