// urplan bench: report.md, tables per problem and a comparison (src/app/bench_suite.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "src/app/bench_suite.h"

namespace urplan {
namespace {

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// "time limit 5 s", "CPU time limit 2 s (no wall-clock limit)", or both.
std::string Limits(const SuiteOptions& o) {
  std::ostringstream s;
  if (std::isfinite(o.time_limit)) s << "time limit " << o.time_limit << " s";
  if (o.cpu_time_limit > 0) {
    s << (std::isfinite(o.time_limit) ? ", " : "") << "CPU time limit " << o.cpu_time_limit
      << " s of the planning thread"
      << (std::isfinite(o.time_limit) ? "" : " (no wall-clock limit)");
  }
  if (!std::isfinite(o.time_limit) && !(o.cpu_time_limit > 0)) s << "no time limit";
  return s.str();
}

nlohmann::ordered_json Spread(const std::vector<double>& v) {
  return {{"median", Quantile(v, 0.5)}, {"p95", Quantile(v, 0.95)}};
}

}  // namespace

std::string Report(const nlohmann::ordered_json& results, const std::vector<std::string>& problems,
                   const std::vector<std::string>& planners, const SuiteOptions& o) {
  std::ostringstream md;
  md << "# urplan benchmark\n\n"
     << planners.size() << " planners, " << problems.size() << " problems, " << o.runs
     << " seeds each, " << Limits(o) << ", " << o.threads << " threads. Times in "
     << "ms: `search`, `smooth` (post-processing) and `certify` (certification of the segments "
     << "not certified before) are the phases' medians, `median`/`p90` the whole call. Lengths "
     << "in radians (joint space), raw → post-processed.\n\n";
  std::map<std::string, std::map<std::string, nlohmann::ordered_json>> by;
  for (const auto& r : results)
    by[r["problem"].get<std::string>()][r["planner"].get<std::string>()] = r;
  std::map<std::string, int> wins_time, wins_length, full_success;
  for (const std::string& p : problems) {
    md << "## " << ShortName(p) << "\n\n`" << p << "`\n\n";
    md << "| planner | success | search | smooth | certify | median | p90 | checks | length | "
          "waypoints | clearance mm | verified "
          "|\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::string fastest, shortest;
    double best_time = 1e300, best_length = 1e300;
    for (const std::string& planner : planners) {
      const auto& r = by[p][planner];
      const double success = r["success_rate"].get<double>();
      md << "| " << planner << " | " << Fmt("%.0f %%", 100 * success) << " | "
         << Fmt("%.2f", r["median_plan_ms"].get<double>()) << " | "
         << Fmt("%.2f", r["phases"]["smoothing"]["median_ms"].get<double>()) << " | "
         << Fmt("%.2f", r["phases"]["certification"]["median_ms"].get<double>()) << " | "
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
  // Ours against OMPL's RRTConnect, run for run in the same benchmark.
  const std::string reference = "ompl:RRTConnect";
  if (std::find(planners.begin(), planners.end(), reference) != planners.end()) {
    md << "\n### Against " << reference << " (same run, medians)\n\n"
       << "| problem | planner | whole call | × " << reference << " | search | × " << reference
       << " | length | vs " << reference << " |\n|---|---|---|---|---|---|---|---|\n";
    for (const std::string& p : problems) {
      const auto& base = by[p][reference];
      for (const std::string& planner : planners) {
        if (planner.rfind("ompl:", 0) == 0) continue;
        const auto& r = by[p][planner];
        if (r["success_rate"].get<double>() < 0.9 || base["success_rate"].get<double>() <= 0) {
          continue;
        }
        auto ratio = [&](const char* key) {
          const double b = base[key].get<double>();
          return b > 0 ? Fmt("%.2f", r[key].get<double>() / b) : std::string("-");
        };
        const double lb = base["median_length"].get<double>();
        md << "| " << ShortName(p) << " | " << planner << " | "
           << Fmt("%.2f", r["median_ms"].get<double>()) << " | " << ratio("median_ms") << " | "
           << Fmt("%.2f", r["median_plan_ms"].get<double>()) << " | " << ratio("median_plan_ms")
           << " | " << Fmt("%.2f", r["median_length"].get<double>()) << " | "
           << (lb > 0 ? Fmt("%+.1f %%", 100 * (r["median_length"].get<double>() / lb - 1))
                      : std::string("-"))
           << " |\n";
      }
    }
  }
  if (!o.baseline.empty()) {
    md << "\n### Before → after (baseline `" << o.baseline << "`, medians)\n\n"
       << "| problem | planner | whole call ms | search ms | checks | length | success |\n"
       << "|---|---|---|---|---|---|---|\n";
    for (const std::string& p : problems) {
      for (const std::string& planner : planners) {
        const nlohmann::ordered_json* before = nullptr;
        for (const auto& b : o.baseline_results) {
          if (b["problem"] == p && b["planner"] == planner) before = &b;
        }
        if (!before) continue;
        const auto& r = by[p][planner];
        auto pair = [&](const char* key, const char* format, double scale = 1.0) {
          return Fmt(format, scale * (*before)[key].get<double>()) + " → " +
                 Fmt(format, scale * r[key].get<double>());
        };
        md << "| " << ShortName(p) << " | " << planner << " | " << pair("median_ms", "%.2f")
           << " | " << pair("median_plan_ms", "%.2f") << " | " << pair("median_checks", "%.0f")
           << " | " << pair("median_length", "%.2f") << " | "
           << pair("success_rate", "%.0f %%", 100.0) << " |\n";
      }
    }
  }
  md << "\nEvery solved path was certified collision-free segment by segment before it counted; "
        "`verified` re-checks it with `urplan verify` (start, goal, limits, speeds).\n";
  return md.str();
}

nlohmann::ordered_json ScenarioResults(const std::vector<RunRecord>& records,
                                       const std::vector<std::string>& problems,
                                       const std::vector<std::string>& scenario_of,
                                       const std::vector<std::string>& planners) {
  std::map<std::string, std::string> scenario;  // problem -> scenario
  std::vector<std::string> order;               // scenarios as they come
  std::map<std::string, int> problem_count;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    scenario[problems[i]] = scenario_of[i];
    if (problem_count[scenario_of[i]]++ == 0) order.push_back(scenario_of[i]);
  }
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const std::string& name : order) {
    for (const std::string& planner : planners) {
      int total = 0, valid = 0, solved = 0, verified = 0, unreadable = 0;
      std::vector<double> call, search, smoothing, certification, length, waypoints;
      for (const RunRecord& r : records) {
        if (r.planner != planner || scenario[r.problem] != name) continue;
        ++total;
        unreadable += r.unreadable;
        if (r.status == PlanStatus::kInvalidStart || r.status == PlanStatus::kInvalidGoal) continue;
        ++valid;
        if (r.status != PlanStatus::kSolved) continue;
        ++solved;
        verified += r.verified;
        call.push_back(r.stats.total_ms);
        search.push_back(r.stats.search.ms);
        smoothing.push_back(r.stats.smoothing.ms);
        certification.push_back(r.stats.certification.ms);
        length.push_back(r.stats.length);
        waypoints.push_back(r.stats.waypoints);
      }
      out.push_back({{"scenario", name},
                     {"planner", planner},
                     {"problems", problem_count[name]},
                     {"total", total},
                     {"valid", valid},
                     {"solved", solved},
                     {"verified", verified},
                     {"unreadable", unreadable},
                     {"call_ms", Spread(call)},
                     {"search_ms", Spread(search)},
                     {"smoothing_ms", Spread(smoothing)},
                     {"certification_ms", Spread(certification)},
                     {"length", Spread(length)},
                     {"waypoints", Spread(waypoints)}});
    }
  }
  return out;
}

std::string ScenarioReport(const nlohmann::ordered_json& scenarios) {
  std::ostringstream md;
  md << "\n## Per scenario\n\n"
     << "Runs per scenario and planner: `solved / valid / total` (valid: start, goal, scene and "
        "request fine), as MotionBenchMaker and VAMP report; times in ms over the solved runs "
        "(median, p95) of the whole call, the search, the post-processing and the certification; "
        "median path length (rad, joint space) and waypoints.\n\n"
     << "| scenario | planner | solved / valid / total | call | call p95 | search | search p95 | "
        "smooth | smooth p95 | certify | certify p95 | length | waypoints |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : scenarios) {
    auto ms = [&](const char* key, const char* which) {
      return Fmt("%.2f", s[key][which].get<double>());
    };
    md << "| " << s["scenario"].get<std::string>() << " | " << s["planner"].get<std::string>()
       << " | " << s["solved"].get<int>() << " / " << s["valid"].get<int>() << " / "
       << s["total"].get<int>() << " | " << ms("call_ms", "median") << " | " << ms("call_ms", "p95")
       << " | " << ms("search_ms", "median") << " | " << ms("search_ms", "p95") << " | "
       << ms("smoothing_ms", "median") << " | " << ms("smoothing_ms", "p95") << " | "
       << ms("certification_ms", "median") << " | " << ms("certification_ms", "p95") << " | "
       << ms("length", "median") << " | " << Fmt("%.0f", s["waypoints"]["median"].get<double>())
       << " |\n";
  }
  return md.str();
}

std::string CheckerReport(const nlohmann::ordered_json& checker) {
  if (checker.empty()) return "";
  std::ostringstream md;
  md << "\n## Checker per problem\n\n"
     << "Each problem's scene measured as `urplan bench checker` does, on its valid random "
        "configurations (200 drawn, seed 1), in the same run: microseconds per configuration of "
        "urplan's validity check and of MuJoCo's floor (`mj_kinematics` + `mj_collision`), how "
        "many times faster than the floor the check is, and the certifier's distance query "
        "(every pair's sound bound up to 0.2 m) beside MuJoCo's narrow phase at that margin.\n\n"
     << "| problem | pairs | valid | check µs | floor µs | × floor | distances µs | "
        "margin floor µs |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, c] : checker.items()) {
    md << "| " << name << " | " << c["pairs"].get<int>() << " | "
       << Fmt("%.0f %%", 100.0 * c["valid_fraction"].get<double>()) << " | "
       << Fmt("%.2f", c["check_us"].get<double>()) << " | "
       << Fmt("%.2f", c["floor_us"].get<double>()) << " | "
       << Fmt("%.2f", c["times_floor"].get<double>()) << " | "
       << Fmt("%.1f", c["distances_us"].get<double>()) << " | "
       << Fmt("%.1f", c["margin_floor_us"].get<double>()) << " |\n";
  }
  return md.str();
}

nlohmann::ordered_json ReadBaseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the baseline");
  nlohmann::ordered_json doc;
  try {
    doc = nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON (" + e.what() + ")");
  }
  if (!doc.is_object() || doc.value("format", "") != "urplan-bench" || !doc.contains("results") ||
      !doc["results"].is_array()) {
    throw InputError(path + ": not a results.json of urplan bench");
  }
  for (const auto& r : doc["results"]) {
    for (const char* key : {"problem", "planner"}) {
      if (!r.is_object() || !r.contains(key) || !r[key].is_string()) {
        throw InputError(path + ": a result without \"" + key + "\"");
      }
    }
    for (const char* key :
         {"median_ms", "median_plan_ms", "median_checks", "median_length", "success_rate"}) {
      if (!r.contains(key) || !r[key].is_number()) {
        throw InputError(path + ": a result without a number \"" + key + "\"");
      }
    }
  }
  return doc["results"];
}

}  // namespace urplan
