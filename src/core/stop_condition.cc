#include "src/core/stop_condition.h"

#include <pthread.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace urplan {
namespace {

// A CPU-time clock's reading in seconds (NaN when it cannot be read: the thread ended).
double ReadClock(clockid_t clock) {
  timespec t{};
  if (clock_gettime(clock, &t) != 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

StopCondition StopCondition::At(Clock::time_point deadline) {
  StopCondition out;
  out.deadline_ = deadline;
  return out;
}

StopCondition StopCondition::After(double seconds) {
  const Clock::time_point now = Clock::now();
  if (!(seconds > 0)) return At(now);
  const double room = std::chrono::duration<double>(Clock::time_point::max() - now).count();
  if (seconds >= room) return Never();
  return At(now +
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)));
}

StopCondition StopCondition::When(std::function<bool()> predicate) {
  StopCondition out;
  if (predicate) out.predicates_.push_back(std::move(predicate));
  return out;
}

StopCondition StopCondition::AfterPolls(long long polls) {
  auto left = std::make_shared<long long>(polls);
  return When([left] { return (*left)-- <= 0; });
}

StopCondition StopCondition::AfterThreadCpu(double seconds) {
  StopCondition out;
  out.has_cpu_ = true;
  // This thread's clock by its id, so that a poll from another thread still reads this one's.
  if (pthread_getcpuclockid(pthread_self(), &out.cpu_clock_) != 0) {
    out.cpu_clock_ = CLOCK_THREAD_CPUTIME_ID;
  }
  const double now = ReadClock(out.cpu_clock_);
  out.cpu_deadline_ = seconds > 0 ? now + seconds : now - 1.0;
  return out;
}

double StopCondition::ThreadCpuSeconds() { return ReadClock(CLOCK_THREAD_CPUTIME_ID); }

double StopCondition::cpu_seconds_left() const {
  if (!has_cpu_) return std::numeric_limits<double>::infinity();
  return cpu_deadline_ - ReadClock(cpu_clock_);
}

bool StopCondition::operator()() const {
  if (deadline_ != Clock::time_point::max() && Clock::now() > deadline_) return true;
  // NaN (a clock that cannot be read) stops too.
  if (has_cpu_ && !(ReadClock(cpu_clock_) < cpu_deadline_)) return true;
  for (const auto& p : predicates_) {
    if (p()) return true;
  }
  return false;
}

StopCondition operator||(StopCondition a, const StopCondition& b) {
  a.deadline_ = std::min(a.deadline_, b.deadline_);
  if (b.has_cpu_) {
    if (!a.has_cpu_) {
      a.has_cpu_ = true;
      a.cpu_clock_ = b.cpu_clock_;
      a.cpu_deadline_ = b.cpu_deadline_;
    } else if (a.cpu_clock_ == b.cpu_clock_) {
      a.cpu_deadline_ = std::min(a.cpu_deadline_, b.cpu_deadline_);
    } else {
      // Another thread's limit: polled as a predicate.
      const clockid_t clock = b.cpu_clock_;
      const double deadline = b.cpu_deadline_;
      a.predicates_.push_back([clock, deadline] { return !(ReadClock(clock) < deadline); });
    }
  }
  a.predicates_.insert(a.predicates_.end(), b.predicates_.begin(), b.predicates_.end());
  return a;
}

}  // namespace urplan
