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
  // An invalid start or goal, or a problem that could not be read (`unreadable`): why. Either
  // counts the run as invalid (status kInvalidStart for an unreadable problem).
  std::string message;
  bool unreadable = false;
  // Whether the run ran to its end: false for a run interrupted (RunLimits::interrupted) or
  // never started because of it.
  bool finished = false;
};

struct BenchJob {
  std::string planner;
  std::string problem_path;
  const Problem* problem = nullptr;
  std::shared_ptr<const Scene> scene;
  std::uint64_t seed = 1;
};

// The limits of each run.
struct RunLimits {
  double time_limit = 5.0;      // wall-clock seconds per run (infinity: none)
  double cpu_time_limit = 0.0;  // CPU seconds of the thread that plans, per run (0: none)
  // Polled by the runs (from their threads; must be safe to call from any): once it says yes,
  // the runs in progress stop, their records are not `finished`, and no further run starts.
  std::function<bool()> interrupted;
};

// Runs every job (`threads` at a time); the records come back in the jobs' order. `progress` is
// called (from one thread at a time) after each finished run with (done, total). A problem with
// a goal pose plans to its inverse-kinematics solution nearest the start (as urplan plan);
// with more_goals, planners that grow toward several goals plan to any of them.
std::vector<RunRecord> RunJobs(const std::vector<BenchJob>& jobs, const RunLimits& limits,
                               int threads, bool verify,
                               const std::function<void(int, int)>& progress);

// A run as JSON and back, every field exactly (doubles round-trip), for runs made in another
// process (urplan.distributed's workers): {"planner", "problem", "seed", "status", "stats"
// (PlannerStats, every field), "verified", "verify_ms", "message", "unreadable", "finished"}.
nlohmann::ordered_json RunRecordJson(const RunRecord& r);
// Throws InputError naming the field that is missing or of the wrong type.
RunRecord RunRecordFromJson(const nlohmann::json& j);

// One run as `urplan bench` makes it, in this process: the problem file read and its scene
// compiled once per process (kept for later runs of the same file), planned with `planner` and
// `seed` within `limits`, verified. A problem that cannot be read gives a record that is
// `unreadable` with the reason (counted invalid, as bench counts a problem it cannot pose).
RunRecord RunProblemFile(const std::string& problem_path, const std::string& planner,
                         std::uint64_t seed, const RunLimits& limits);
// The record of a run that could not be made (its problem unreadable, or the run failed in the
// process that made it): finished, `unreadable` with `why`, counted invalid.
RunRecord UnreadableRecord(const std::string& problem_path, const std::string& planner,
                           std::uint64_t seed, const std::string& why);

double Quantile(std::vector<double> values, double q);

// The figures of one planner on one problem over its runs (the record of bench plan --json).
// `time_limit` (infinity: none, written as null) and `cpu_time_limit` (0: none) are recorded.
nlohmann::ordered_json Aggregate(const std::vector<const RunRecord*>& runs, double time_limit,
                                 double cpu_time_limit = 0.0);

// A number for results.json: null when it is not finite (a wall-clock limit that is off).
nlohmann::ordered_json FiniteOrNull(double value);

}  // namespace urplan
