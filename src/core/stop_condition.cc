#include "src/core/stop_condition.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace urplan {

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

bool StopCondition::operator()() const {
  if (deadline_ != Clock::time_point::max() && Clock::now() > deadline_) return true;
  for (const auto& p : predicates_) {
    if (p()) return true;
  }
  return false;
}

StopCondition operator||(StopCondition a, const StopCondition& b) {
  a.deadline_ = std::min(a.deadline_, b.deadline_);
  a.predicates_.insert(a.predicates_.end(), b.predicates_.begin(), b.predicates_.end());
  return a;
}

}  // namespace urplan
