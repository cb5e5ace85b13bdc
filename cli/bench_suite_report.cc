// urplan bench: report.md, tables per problem and a comparison (cli/bench_suite.h).
#include <cstdio>
#include <map>
#include <sstream>

#include "cli/bench_suite.h"

namespace urplan::cli {
namespace {

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

std::string Report(const nlohmann::ordered_json& results, const std::vector<std::string>& problems,
                   const std::vector<std::string>& planners, const SuiteOptions& o) {
  std::ostringstream md;
  md << "# urplan benchmark\n\n"
     << planners.size() << " planners, " << problems.size() << " problems, " << o.runs
     << " seeds each, time limit " << o.time_limit << " s, " << o.threads << " threads. Times in "
     << "ms: `plan` the search alone, `median`/`p90` the whole call (post-processing and "
     << "certification included). Lengths in radians (joint space), raw → post-processed.\n\n";
  std::map<std::string, std::map<std::string, nlohmann::ordered_json>> by;
  for (const auto& r : results)
    by[r["problem"].get<std::string>()][r["planner"].get<std::string>()] = r;
  std::map<std::string, int> wins_time, wins_length, full_success;
  for (const std::string& p : problems) {
    md << "## " << ShortName(p) << "\n\n`" << p << "`\n\n";
    md << "| planner | success | plan | median | p90 | checks | length | waypoints | clearance mm "
          "| "
          "verified |\n|---|---|---|---|---|---|---|---|---|---|\n";
    std::string fastest, shortest;
    double best_time = 1e300, best_length = 1e300;
    for (const std::string& planner : planners) {
      const auto& r = by[p][planner];
      const double success = r["success_rate"].get<double>();
      md << "| " << planner << " | " << Fmt("%.0f %%", 100 * success) << " | "
         << Fmt("%.2f", r["median_plan_ms"].get<double>()) << " | "
         << Fmt("%.2f", r["median_ms"].get<double>()) << " | "
         << Fmt("%.2f", r["p90_ms"].get<double>()) << " | "
         << Fmt("%.0f", r["median_checks"].get<double>()) << " | "
         << Fmt("%.2f", r["median_raw_length"].get<double>()) << " → "
         << Fmt("%.2f", r["median_length"].get<double>()) << " | "
         << Fmt("%.0f", r["median_raw_waypoints"].get<double>()) << " → "
         << Fmt("%.0f", r["median_waypoints"].get<double>()) << " | "
         << Fmt("%.2f", 1000 * r["median_min_clearance"].get<double>()) << " | "
         << Fmt("%.0f %%", 100 * r["verified_rate"].get<double>()) << " |\n";
      if (success >= 1.0) ++full_success[planner];
      if (success >= 0.9 && r["median_ms"].get<double>() < best_time) {
        best_time = r["median_ms"].get<double>();
        fastest = planner;
      }
      if (success >= 0.9 && r["median_length"].get<double>() < best_length) {
        best_length = r["median_length"].get<double>();
        shortest = planner;
      }
    }
    md << "\n";
    if (!fastest.empty()) {
      ++wins_time[fastest];
      ++wins_length[shortest];
      md << "Fastest (of those solving ≥ 90 %): **" << fastest << "** ("
         << Fmt("%.2f ms", best_time) << "); shortest path: **" << shortest << "** ("
         << Fmt("%.2f rad", best_length) << ").\n\n";
    } else {
      md << "No planner solved ≥ 90 % of the runs.\n\n";
    }
  }
  md << "## Comparison\n\n";
  for (const std::string& planner : planners) {
    md << "- **" << planner << "**: solved every run on " << full_success[planner] << " of "
       << problems.size() << " problems; fastest on " << wins_time[planner] << ", shortest path on "
       << wins_length[planner] << ".";
    int weak = 0;
    std::string weak_list;
    for (const std::string& p : problems) {
      if (by[p][planner]["success_rate"].get<double>() < 0.9) {
        ++weak;
        weak_list += (weak_list.empty() ? "" : ", ") + ShortName(p);
      }
    }
    if (weak) md << " Below 90 % success on: " << weak_list << ".";
    md << "\n";
  }
  md << "\nEvery solved path was certified collision-free segment by segment before it counted; "
        "`verified` re-checks it with `urplan verify` (start, goal, limits, speeds).\n";
  return md.str();
}

}  // namespace urplan::cli
