// StopCondition: the composable stop of the searches, the post-processing and the certifiers.
#include "src/core/stop_condition.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include "planners/planner.h"
#include "planners/registry.h"
#include "src/model/problem.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

TEST(StopCondition, NeverAndDeadlines) {
  EXPECT_FALSE(StopCondition()());
  EXPECT_FALSE(StopCondition::Never()());
  EXPECT_EQ(StopCondition().deadline(), StopCondition::Clock::time_point::max());
  // A deadline in the past holds; one far in the future does not (no clock race either way).
  EXPECT_TRUE(StopCondition::At(StopCondition::Clock::now() - std::chrono::seconds(1))());
  EXPECT_FALSE(StopCondition::After(1e6)());
  EXPECT_TRUE(StopCondition::After(0.0)());
  EXPECT_TRUE(StopCondition::After(-1.0)());
  EXPECT_TRUE(StopCondition::After(std::numeric_limits<double>::quiet_NaN())());
  // Beyond what the clock can hold: never, not an overflow into the past.
  EXPECT_FALSE(StopCondition::After(1e300)());
}

TEST(StopCondition, ComposesWithOr) {
  bool flag = false;
  const StopCondition when = StopCondition::When([&] { return flag; });
  const StopCondition both = StopCondition::After(1e6) || when;
  EXPECT_FALSE(both());
  flag = true;
  EXPECT_TRUE(both());
  // The earlier deadline wins, whichever side it is on.
  const auto soon = StopCondition::Clock::now() + std::chrono::hours(1);
  const auto late = soon + std::chrono::hours(1);
  EXPECT_EQ((StopCondition::At(late) || StopCondition::At(soon)).deadline(), soon);
  EXPECT_EQ((StopCondition::At(soon) || StopCondition::At(late)).deadline(), soon);
  EXPECT_EQ((StopCondition::Never() || StopCondition::At(soon)).deadline(), soon);
}

TEST(StopCondition, AfterPollsCountsItsCalls) {
  const StopCondition three = StopCondition::AfterPolls(3);
  EXPECT_FALSE(three());
  EXPECT_FALSE(three());
  EXPECT_FALSE(three());
  EXPECT_TRUE(three());
  const StopCondition copy = three;  // copies share the count
  EXPECT_TRUE(copy());
}

// A caller's condition ends the search as a timeout, whatever the time limit.
TEST(StopCondition, StopsAPlanAsATimeout) {
  const Problem problem = LoadProblem(testing::SourcePath("mjcf/problems/seed.json"));
  const auto scene = Scene::Load(problem.scene_path);
  PlannerOptions options;
  options.time_limit = testing::kSafetyNetSeconds;
  options.stop = StopCondition::When([] { return true; });
  const PlanResult r = PlanPath("rrt", scene, problem.start, problem.goal, options);
  EXPECT_EQ(r.status, PlanStatus::kTimeout) << r.message;
  EXPECT_EQ(r.stats.iterations, 0);
  // Stopping after some polls: a few iterations happen first, and the same count gives the same
  // figures (the polls are part of the deterministic search).
  PlannerOptions some = options;
  some.stop = StopCondition::AfterPolls(5);
  const PlanResult a = PlanPath("rrt", scene, problem.start, problem.goal, some);
  some.stop = StopCondition::AfterPolls(5);
  const PlanResult b = PlanPath("rrt", scene, problem.start, problem.goal, some);
  EXPECT_EQ(a.status, PlanStatus::kTimeout);
  EXPECT_GT(a.stats.iterations, 0);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.nodes, b.stats.nodes);
}

// Solve: the algorithm and the generator are the caller's; the same generator state gives the
// same path, and PlanPath is Solve with a generator seeded by options.seed.
TEST(Solve, TakesTheAlgorithmAndTheGenerator) {
  const Problem problem = LoadProblem(testing::SourcePath("mjcf/problems/seed.json"));
  const auto scene = Scene::Load(problem.scene_path);
  PlannerOptions options;
  options.time_limit = testing::kSafetyNetSeconds;
  options.seed = 11;
  options.rrt_connect.step = 0.2;
  auto algorithm = MakeSearchAlgorithm("rrt-connect", options);
  std::mt19937_64 rng(11);
  const PlanResult solved = Solve(*algorithm, problem.start, {problem.goal}, scene, options, rng);
  const PlanResult named = PlanPath("rrt-connect", scene, problem.start, problem.goal, options);
  ASSERT_EQ(solved.status, PlanStatus::kSolved) << solved.message;
  EXPECT_EQ(solved.path, named.path);
  EXPECT_EQ(solved.stats.nodes, named.stats.nodes);
  // The settings reach the algorithm: another step, another search.
  PlannerOptions other = options;
  other.rrt_connect.step = 0.05;
  const PlanResult stepped = PlanPath("rrt-connect", scene, problem.start, problem.goal, other);
  EXPECT_NE(stepped.stats.nodes, named.stats.nodes);
}

// StopCondition::AfterThreadCpu: no verdict depends on a clock; each asserts a bound that holds
// whenever the stop happened (the thread spent at least the limit).
TEST(ThreadCpuLimit, StopsOnlyOnceTheThreadHasSpentIt) {
  const double limit = 0.05;
  const double before = StopCondition::ThreadCpuSeconds();
  const StopCondition stop = StopCondition::AfterThreadCpu(limit);
  EXPECT_LE(stop.cpu_seconds_left(), limit);
  long long polls = 0;
  volatile double sink = 0;
  while (!stop()) {
    for (int i = 0; i < 1000; ++i) sink = sink + std::sqrt(static_cast<double>(i));
    ++polls;
  }
  // It stopped, so the thread spent at least the limit (whatever the wall clock did meanwhile).
  EXPECT_GE(StopCondition::ThreadCpuSeconds() - before, limit);
  EXPECT_GT(polls, 0);
  EXPECT_LE(stop.cpu_seconds_left(), 0.0);
}

TEST(ThreadCpuLimit, AtOnceForNothingAndComposes) {
  EXPECT_TRUE(StopCondition::AfterThreadCpu(0.0)());
  EXPECT_TRUE(StopCondition::AfterThreadCpu(-1.0)());
  EXPECT_TRUE(StopCondition::AfterThreadCpu(std::numeric_limits<double>::quiet_NaN())());
  EXPECT_FALSE(StopCondition::AfterThreadCpu(1e6)());
  EXPECT_TRUE(std::isinf(StopCondition::Never().cpu_seconds_left()));
  // With a deadline or a predicate: the earlier CPU limit is kept, either side.
  const StopCondition both = StopCondition::After(1e6) || StopCondition::AfterThreadCpu(1e6);
  EXPECT_FALSE(both());
  EXPECT_LE(both.cpu_seconds_left(), 1e6);
  EXPECT_TRUE((StopCondition::AfterThreadCpu(1e6) || StopCondition::AfterThreadCpu(0.0))());
  EXPECT_TRUE((StopCondition::AfterThreadCpu(0.0) || StopCondition::AfterThreadCpu(1e6))());
  // Made on another thread: it reads that thread's clock, which has stopped spending.
  StopCondition other;
  std::thread([&] { other = StopCondition::AfterThreadCpu(1e6); }).join();
  EXPECT_FALSE(other.cpu_seconds_left() < 0);  // NaN or positive, never spent by this thread
}

// A search that spins until told to stop: the planner frame gives it the CPU-time limit of
// PlannerOptions::cpu_time_limit (the wall-clock limit a safety net far above).
class SpinUntilStopped : public SearchAlgorithm {
 public:
  SearchOutcome Search(const SearchContext& context) override {
    cpu_left_at_start = context.stop.cpu_seconds_left();
    volatile double sink = 0;
    while (!context.TimeUp()) {
      for (int i = 0; i < 1000; ++i) sink = sink + std::sqrt(static_cast<double>(i));
    }
    SearchOutcome out;
    out.status = PlanStatus::kTimeout;
    return out;
  }
  double cpu_left_at_start = 0;
};

TEST(ThreadCpuLimit, PlannerOptionsReachTheSearch) {
  const Problem problem = LoadProblem(testing::SourcePath("mjcf/problems/seed.json"));
  const auto scene = Scene::Load(problem.scene_path);
  PlannerOptions options;
  options.time_limit = testing::kSafetyNetSeconds;
  options.cpu_time_limit = 0.05;
  SpinUntilStopped search;
  std::mt19937_64 rng(1);
  const double before = StopCondition::ThreadCpuSeconds();
  const PlanResult r = Solve(search, problem.start, {problem.goal}, scene, options, rng);
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_GE(StopCondition::ThreadCpuSeconds() - before, options.cpu_time_limit);
  EXPECT_LE(search.cpu_left_at_start, options.cpu_time_limit);
  // Without it, the search sees no CPU limit.
  options.cpu_time_limit = 0;
  options.stop = StopCondition::When([] { return true; });
  SpinUntilStopped unlimited;
  (void)Solve(unlimited, problem.start, {problem.goal}, scene, options, rng);
  EXPECT_TRUE(std::isinf(unlimited.cpu_left_at_start));
}

}  // namespace
}  // namespace urplan
