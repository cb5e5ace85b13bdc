// When a long computation should stop: a composable condition, like OMPL's
// PlannerTerminationCondition. A condition is a deadline (or none) and any number of caller
// predicates; `a || b` stops when either would. The searches, the post-processing and the
// certifiers poll one at every iteration; a stopped search ends as kTimeout.
#pragma once

#include <time.h>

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
  // Stops once the calling thread has spent `seconds` of CPU time from now (its
  // CLOCK_THREAD_CPUTIME_ID clock), so that a busy machine stops a computation at the same work
  // however long it waited for a core (a non-positive or NaN count: at once). The clock is the
  // creating thread's: made on the thread that computes, and polled by it (any thread may poll
  // it, and reads the creating thread's time, while that thread lives; not after it ended).
  static StopCondition AfterThreadCpu(double seconds);
  // The CPU time the creating thread has spent, in seconds (CLOCK_THREAD_CPUTIME_ID).
  static double ThreadCpuSeconds();

  // Whether to stop now.
  bool operator()() const;
  // The earliest deadline of the condition (time_point::max() when there is none).
  Clock::time_point deadline() const { return deadline_; }
  // Seconds of CPU time left to the thread of the earliest AfterThreadCpu limit (infinity when
  // there is none; may be negative), read on that thread's clock.
  double cpu_seconds_left() const;

  // Stops when either does.
  friend StopCondition operator||(StopCondition a, const StopCondition& b);

 private:
  Clock::time_point deadline_ = Clock::time_point::max();
  // The earliest thread CPU limit: that thread's clock, and the clock's reading to stop at.
  bool has_cpu_ = false;
  clockid_t cpu_clock_{};
  double cpu_deadline_ = 0;
  std::vector<std::function<bool()>> predicates_;
};

}  // namespace urplan
