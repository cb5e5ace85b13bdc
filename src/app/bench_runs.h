// Benchmark runs shared by `urplan bench plan` and `urplan bench`: one run per planner, problem
// and seed (on worker threads, each run with its own checkers), and the figures over runs.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "planners/planner.h"
#include "src/model/problem.h"

namespace urplan {

struct RunRecord {
  std::string planner, problem;
  std::uint64_t seed = 0;
  PlanStatus status = PlanStatus::kTimeout;
  PlannerStats stats;
  bool verified = false;  // the post-processed path, by urplan verify's rules
  double verify_ms = 0.0;
  std::string message;  // an invalid start or goal: why
};

struct BenchJob {
  std::string planner;
  std::string problem_path;
  const Problem* problem = nullptr;
  std::shared_ptr<const Scene> scene;
  std::uint64_t seed = 1;
};

// Runs every job (`threads` at a time); the records come back in the jobs' order. `progress` is
// called (from one thread at a time) after each run with (done, total).
std::vector<RunRecord> RunJobs(const std::vector<BenchJob>& jobs, double time_limit, int threads,
                               bool verify, const std::function<void(int, int)>& progress);

double Quantile(std::vector<double> values, double q);

// The figures of one planner on one problem over its runs (the record of bench plan --json).
nlohmann::ordered_json Aggregate(const std::vector<const RunRecord*>& runs, double time_limit);

}  // namespace urplan
