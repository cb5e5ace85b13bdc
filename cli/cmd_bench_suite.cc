// urplan bench: every planner on every problem of a suite over N seeds, on T threads: results.json,
// report.md (tables and a comparison), plots (gnuplot, PNG) and OMPL benchmark logs (the .log
// format of ompl::tools::Benchmark, which ompl_benchmark_statistics.py and Planner Arena read).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "planners/ompl_planner.h"
#include "src/io/atomic_file.h"
#include "src/render/frame_sink.h"
#include "cli/bench_runs.h"
#include "cli/cli.h"

namespace urplan::cli {
namespace {

namespace fs = std::filesystem;

struct SuiteOptions {
  std::vector<std::string> suites, problems, planners;
  int runs = 20, threads = 1;
  double time_limit = 5.0;
  std::string out;
  bool no_plots = false;
};

std::vector<std::string> SuiteProblems(const SuiteOptions& o) {
  std::vector<std::string> out = o.problems;
  for (const std::string& dir : o.suites) {
    if (!fs::is_directory(dir)) throw InputError("--suite " + dir + " is not a folder");
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == ".json")
        found.push_back(e.path().string());
    }
    std::sort(found.begin(), found.end());
    if (found.empty()) throw InputError("--suite " + dir + " holds no problem (.json)");
    out.insert(out.end(), found.begin(), found.end());
  }
  if (out.empty()) throw InputError("give --suite DIR or --problem P.json");
  return out;
}

std::string ShortName(const std::string& problem) { return fs::path(problem).stem().string(); }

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
      return 5;
    case PlanStatus::kUncertified:
      return 8;  // found, but not certified: aborted
  }
  return 0;
}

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
  out << "<<<|\nurplan bench: problem " << problem << ", " << o.runs << " seeds, time limit "
      << o.time_limit << " s, " << o.threads << " threads\n|>>>\n";
  out << "<<<|\n" << std::thread::hardware_concurrency() << " hardware threads\n|>>>\n";
  out << "1 is the random seed\n";
  out << o.time_limit << " seconds per run\n";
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
          std::to_string(OmplStatus(r->status)),
          real(s.total_ms / 1000.0)};
      for (const auto& v : values) out << v << "; ";
      out << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// Tables per problem and a comparison drawn from the numbers.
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

void Plots(const std::string& out, const std::vector<RunRecord>& records,
           const nlohmann::ordered_json& results, const std::vector<std::string>& problems,
           const std::vector<std::string>& planners) {
  const fs::path dir = fs::path(out) / "plots";
  CreateFolder(dir.string());
  // Data: a column per planner, a row per problem; and every run's time.
  std::map<std::string, std::map<std::string, nlohmann::ordered_json>> by;
  for (const auto& r : results)
    by[r["problem"].get<std::string>()][r["planner"].get<std::string>()] = r;
  auto table = [&](const char* key, double scale) {
    std::ostringstream t;
    t << "problem";
    for (const auto& planner : planners) t << "\t" << planner;
    t << "\n";
    for (const auto& p : problems) {
      t << ShortName(p);
      for (const auto& planner : planners) t << "\t" << scale * by[p][planner][key].get<double>();
      t << "\n";
    }
    return t.str();
  };
  WriteFileAtomically((dir / "success.tsv").string(), table("success_rate", 100.0));
  WriteFileAtomically((dir / "length.tsv").string(), table("median_length", 1.0));
  std::ostringstream times;
  int column = 0;
  for (const auto& p : problems) {
    for (const auto& planner : planners) {
      ++column;
      for (const RunRecord& r : records) {
        if (r.problem == p && r.planner == planner) {
          times << column << "\t" << std::max(r.stats.total_ms, 1e-3) << "\n";
        }
      }
    }
  }
  WriteFileAtomically((dir / "times.tsv").string(), times.str());
  std::ostringstream labels;
  column = 0;
  for (const auto& p : problems) {
    for (const auto& planner : planners) {
      labels << (column ? ", " : "");
      ++column;
      labels << "\"" << ShortName(p) << " / " << planner << "\" " << column;
    }
  }
  const std::string n = std::to_string(planners.size() + 1);
  const std::string gp =
      "set terminal pngcairo size 1400,700 font ',10' noenhanced\n"
      "set datafile separator '\\t'\n"
      "set style data histogram\nset style histogram clustered gap 1\nset style fill solid 0.8\n"
      "set key outside right\nset xtics rotate by -30\nset grid ytics\n"
      "set output 'success.png'\nset title 'Success rate'\nset ylabel '%'\nset yrange [0:105]\n"
      "plot for [i=2:" +
      n +
      "] 'success.tsv' using i:xtic(1) title columnheader(i)\n"
      "set output 'length.png'\nset title 'Median path length after post-processing'\n"
      "set ylabel 'rad (joint space)'\nset yrange [0:*]\n"
      "plot for [i=2:" +
      n +
      "] 'length.tsv' using i:xtic(1) title columnheader(i)\n"
      "set output 'times.png'\nset title 'Planning time per run (whole call)'\nunset key\n"
      "set style data points\nset logscale y\nset ylabel 'ms'\nset yrange [*:*]\n"
      "set xtics (" +
      labels.str() +
      ") rotate by -45 font ',8'\n"
      "plot 'times.tsv' using ($1 + 0.3 * (rand(0) - 0.5)):2 with points pt 7 ps 0.5\n";
  WriteFileAtomically((dir / "plots.gp").string(), gp);
  if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
    std::cerr << "urplan bench: gnuplot is not installed (sudo apt-get install gnuplot-nox): "
                 "plots/plots.gp and its data are written, not the PNGs\n";
    return;
  }
  const std::string command = "cd '" + dir.string() + "' && gnuplot plots.gp";
  if (system(command.c_str()) != 0) std::cerr << "urplan bench: gnuplot failed on plots.gp\n";
}

int RunSuite(const SuiteOptions& o) {
  const std::vector<std::string> problem_paths = SuiteProblems(o);
  std::vector<std::string> planners = o.planners;
  if (planners.empty()) {
    planners = DefaultPlannerNames();
    for (const auto& n : OmplPlannerNames()) planners.push_back(n);
  }
  for (const auto& p : planners) MakeSearchAlgorithm(p);  // unknown names fail before any work
  std::vector<Problem> problems;
  std::vector<std::shared_ptr<const Scene>> scenes;
  for (const auto& p : problem_paths) {
    problems.push_back(LoadProblem(p));
    scenes.push_back(Scene::Load(problems.back().scene_path, problems.back().scene_options));
  }
  CreateFolder(o.out);  // before the runs: a bad --out fails at once
  std::vector<BenchJob> jobs;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    for (const auto& planner : planners) {
      for (int run = 0; run < o.runs; ++run) {
        jobs.push_back({planner, problem_paths[i], &problems[i], scenes[i],
                        static_cast<std::uint64_t>(run + 1)});
      }
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::time_t now = std::time(nullptr);
  char started[64];
  std::strftime(started, sizeof started, "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  auto last = t0;
  const std::vector<RunRecord> records =
      RunJobs(jobs, o.time_limit, o.threads, true, [&](int done, int total) {
        const auto t = std::chrono::steady_clock::now();
        if (done < total && t - last < std::chrono::seconds(2)) return;
        last = t;
        const double spent = std::chrono::duration<double>(t - t0).count();
        std::fprintf(stderr, "urplan bench: %d/%d runs, %.0f s, ETA %.0f s\n", done, total, spent,
                     spent / done * (total - done));
      });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const auto& p : problem_paths) {
    for (const auto& planner : planners) {
      std::vector<const RunRecord*> runs;
      nlohmann::ordered_json per_run = nlohmann::ordered_json::array();
      for (const RunRecord& r : records) {
        if (r.problem != p || r.planner != planner) continue;
        runs.push_back(&r);
        per_run.push_back({{"seed", r.seed},
                           {"status", ToString(r.status)},
                           {"plan_ms", r.stats.plan_ms},
                           {"total_ms", r.stats.total_ms},
                           {"checks", r.stats.checks},
                           {"iterations", r.stats.iterations},
                           {"nodes", r.stats.nodes},
                           {"raw_length", r.stats.raw_length},
                           {"length", r.stats.length},
                           {"raw_waypoints", r.stats.raw_waypoints},
                           {"waypoints", r.stats.waypoints},
                           {"min_clearance", r.stats.min_clearance},
                           {"verified", r.verified}});
      }
      nlohmann::ordered_json agg = Aggregate(runs, o.time_limit);
      agg["runs_detail"] = per_run;
      results.push_back(agg);
    }
  }
  nlohmann::ordered_json doc = {{"format", "urplan-bench"},
                                {"version", 1},
                                {"runs", o.runs},
                                {"threads", o.threads},
                                {"time_limit_s", o.time_limit},
                                {"seconds", seconds},
                                {"deterministic_note",
                                 "our planners give the same result per seed at any thread "
                                 "count; OMPL's generator is process-global, so its runs are not "
                                 "reproducible per seed"},
                                {"results", results}};
  WriteFileAtomically((fs::path(o.out) / "results.json").string(), doc.dump(2) + "\n");
  WriteFileAtomically((fs::path(o.out) / "report.md").string(),
                      Report(results, problem_paths, planners, o));
  CreateFolder((fs::path(o.out) / "ompl").string());
  for (const auto& p : problem_paths) {
    WriteFileAtomically((fs::path(o.out) / "ompl" / (ShortName(p) + ".log")).string(),
                        OmplLog(p, planners, records, o, seconds, started));
  }
  if (!o.no_plots) Plots(o.out, records, results, problem_paths, planners);
  PrintJson({{"out", o.out},
             {"problems", problem_paths.size()},
             {"planners", planners},
             {"runs", records.size()},
             {"seconds", seconds}});
  return kExitOk;
}

}  // namespace

void RegisterBenchSuite(CLI::App& bench, Commands& commands) {
  auto o = std::make_shared<SuiteOptions>();
  bench.add_option("--suite", o->suites, "Folder of problem JSON files (repeatable; recursive)");
  bench.add_option("--problem", o->problems, "Problem JSON (repeatable)");
  bench
      .add_option("--planners", o->planners,
                  "Comma-separated planners (default: ours and, when built with OMPL, "
                  "ompl:RRTConnect, ompl:RRT, ompl:RRTstar, ompl:BITstar)")
      ->delimiter(',');
  bench.add_option("--runs", o->runs, "Seeds 1..N per planner and problem")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  bench.add_option("--time-limit", o->time_limit, "Seconds per run")
      ->check(CLI::Range(0.001, 3600.0))
      ->capture_default_str();
  bench.add_option("--threads", o->threads, "Runs in parallel (one checker each)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  bench.add_option("--out", o->out, "Folder for results.json, report.md, plots/, ompl/*.log");
  bench.add_flag("--no-plots", o->no_plots, "Skip the gnuplot PNGs");
  bench.footer(
      "Examples:\n"
      "  urplan bench --suite mjcf/problems --runs 20 --threads 2 --out bench/\n"
      "  urplan bench --problem mjcf/problems/seed.json --planners rrt-connect,ompl:RRTConnect "
      "--runs 50 --out seed_bench/\n"
      "  urplan bench checker --scene mjcf/scenes/seed_workspace.xml");
  commands.push_back({&bench, [o] {
                        if (o->out.empty()) {
                          throw InputError("urplan bench needs --out DIR (or a subcommand: " +
                                           std::string("checker, plan, verify, play, generate)"));
                        }
                        return RunSuite(*o);
                      }});
}

}  // namespace urplan::cli
