// urplan bench: the OMPL benchmark log of a problem's runs (src/app/bench_suite.h).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include "src/app/bench_suite.h"

namespace urplan {
namespace {

// The OMPL status of a run (PlannerStatus's order: the enum line of the log).
int OmplStatus(PlanStatus s) {
  switch (s) {
    case PlanStatus::kInvalidStart:
      return 1;
    case PlanStatus::kInvalidGoal:
      return 2;
    case PlanStatus::kTimeout:
    case PlanStatus::kMaxIterations:
      return 4;
    case PlanStatus::kSolved:
      return 6;  // Exact solution (5 is Approximate solution)
    case PlanStatus::kUncertified:
      return 8;  // found, but not certified: aborted
  }
  return 0;
}

}  // namespace

std::string OmplLog(const std::string& problem, const std::vector<std::string>& planners,
                    const std::vector<RunRecord>& records, const SuiteOptions& o, double seconds,
                    const std::string& started) {
  char host[256] = "unknown";
  gethostname(host, sizeof host);
  std::ostringstream out;
  out << "OMPL version 1.5.2\n";
  out << "Experiment " << ShortName(problem) << "\n";
  out << "0 experiment properties\n";
  out << "Running on " << host << "\n";
  out << "Starting at " << started << "\n";
  // The limit that binds: the wall clock's, or the CPU time's when there is no wall-clock limit.
  const double limit = std::isfinite(o.time_limit) ? o.time_limit : o.cpu_time_limit;
  out << "<<<|\nurplan bench: problem " << problem << ", " << o.runs << " seeds, time limit "
      << o.time_limit << " s, CPU time limit " << o.cpu_time_limit << " s (0: none), " << o.threads
      << " threads\n|>>>\n";
  out << "<<<|\n" << std::thread::hardware_concurrency() << " hardware threads\n|>>>\n";
  out << "1 is the random seed\n";
  out << limit << " seconds per run\n";
  out << "4096 MB per run\n";
  out << o.runs << " runs per planner\n";
  out << seconds << " seconds spent to collect the data\n";
  out << "1 enum type\n";
  out << "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
         "Approximate solution|Exact solution|Crash|Abort\n";
  out << planners.size() << " planners\n";
  // Property names sorted, as ompl::tools::Benchmark writes them.
  const std::vector<std::string> properties = {"approximate solution BOOLEAN",
                                               "collision checks INTEGER",
                                               "correct solution BOOLEAN",
                                               "graph states INTEGER",
                                               "iterations INTEGER",
                                               "simplification time REAL",
                                               "simplified solution length REAL",
                                               "simplified solution segments INTEGER",
                                               "solution clearance REAL",
                                               "solution length REAL",
                                               "solved BOOLEAN",
                                               "status ENUM",
                                               "time REAL"};
  for (const std::string& planner : planners) {
    out << planner << "\n";
    out << "0 common properties\n";
    out << properties.size() << " properties for each run\n";
    for (const auto& p : properties) out << p << "\n";
    std::vector<const RunRecord*> runs;
    for (const RunRecord& r : records) {
      if (r.planner == planner && r.problem == problem) runs.push_back(&r);
    }
    out << runs.size() << " runs\n";
    for (const RunRecord* r : runs) {
      const bool solved = r->status == PlanStatus::kSolved;
      const PlannerStats& s = r->stats;
      auto real = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.9g", v);
        return std::string(buf);
      };
      const std::vector<std::string> values = {
          "0",
          std::to_string(s.checks),
          r->verified ? "1" : "0",
          std::to_string(s.nodes),
          std::to_string(s.iterations),
          solved ? real((s.total_ms - s.plan_ms) / 1000.0) : "",
          solved ? real(s.length) : "",
          solved ? std::to_string(std::max(s.waypoints - 1, 0)) : "",
          solved ? real(s.min_clearance) : "",
          solved ? real(s.raw_length) : "",
          solved ? "1" : "0",
          std::to_string(r->unreadable ? 0 : OmplStatus(r->status)),
          real(s.total_ms / 1000.0)};
      for (const auto& v : values) out << v << "; ";
      out << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

}  // namespace urplan
