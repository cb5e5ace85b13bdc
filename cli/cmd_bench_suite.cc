// urplan bench: every planner on every problem of a suite over N seeds, on T threads: results.json,
// report.md (tables and a comparison), plots (gnuplot, PNG) and OMPL benchmark logs (the .log
// format of ompl::tools::Benchmark, which ompl_benchmark_statistics.py and Planner Arena read).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli/cli.h"
#include "planners/ompl_planner.h"
#include "src/app/bench_runs.h"
#include "src/app/bench_suite.h"
#include "src/app/plan.h"
#include "src/platform/atomic_file.h"

namespace urplan::cli {
namespace {

namespace fs = std::filesystem;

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

int RunSuite(SuiteOptions o) {
  if (!o.baseline.empty()) o.baseline_results = ReadBaseline(o.baseline);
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
        nlohmann::ordered_json run = {{"seed", r.seed}, {"status", ToString(r.status)}};
        run.update(ToJson(r.stats, true));
        run["verified"] = r.verified;
        per_run.push_back(run);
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
  if (!o.no_plots) {
    const std::string note = Plots(o.out, records, results, problem_paths, planners);
    if (!note.empty()) std::cerr << "urplan bench: " << note << "\n";
  }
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
  bench.add_option("--baseline", o->baseline,
                   "An earlier results.json: report.md adds a before -> after table");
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
