// When a long computation should stop: a composable condition, like OMPL's
// PlannerTerminationCondition. A condition is a deadline (or none) and any number of caller
// predicates; `a || b` stops when either would. The searches, the post-processing and the
// certifiers poll one at every iteration; a stopped search ends as kTimeout.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <vector>

namespace urplan {

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  // Never stops.
  StopCondition() = default;
  static StopCondition Never() { return {}; }
  // Stops once the clock passes `deadline`.
  static StopCondition At(Clock::time_point deadline);
  // Stops `seconds` from now (a non-positive or NaN count: at once).
  static StopCondition After(double seconds);
  // Stops when `predicate` returns true. It must be safe to call from the thread that polls.
  static StopCondition When(std::function<bool()> predicate);
  // Stops after it has been polled `polls` times (counts are shared by the copies of it).
  static StopCondition AfterPolls(long long polls);

  // Whether to stop now.
  bool operator()() const;
  // The earliest deadline of the condition (time_point::max() when there is none).
  Clock::time_point deadline() const { return deadline_; }

  // Stops when either does.
  friend StopCondition operator||(StopCondition a, const StopCondition& b);

 private:
  Clock::time_point deadline_ = Clock::time_point::max();
  std::vector<std::function<bool()>> predicates_;
};

}  // namespace urplan
