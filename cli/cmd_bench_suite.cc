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

int RunSuite(const SuiteOptions& o) {
  auto last = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  const SuiteOutcome out = RunBenchSuite(o, [&](int done, int total, double spent) {
    const auto t = std::chrono::steady_clock::now();
    if (done < total && t - last < std::chrono::seconds(2)) return;
    last = t;
    std::fprintf(stderr, "urplan bench: %d/%d runs, %.0f s, ETA %.0f s\n", done, total, spent,
                 spent / done * (total - done));
  });
  for (const std::string& note : out.notes) std::cerr << "urplan bench: " << note << "\n";
  PrintJson(out.summary);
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
                          throw InputError(
                              "urplan bench needs --out DIR (or a subcommand: " +
                              std::string("checker, plan, verify, play, ik, generate)"));
                        }
                        return RunSuite(*o);
                      }});
}

}  // namespace urplan::cli
