// urplan bench: every planner on every problem of a suite over N seeds, on T threads: results.json,
// report.md (tables and a comparison), plots (gnuplot, PNG) and OMPL benchmark logs (the .log
// format of ompl::tools::Benchmark, which ompl_benchmark_statistics.py and Planner Arena read).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include "cli/cli.h"
#include "planners/ompl_planner.h"
#include "src/app/bench_runs.h"
#include "src/app/bench_suite.h"
#include "src/app/plan.h"
#include "src/platform/atomic_file.h"

namespace urplan::cli {
namespace {

int RunSuite(SuiteOptions o) {
  o.announce = [](const std::string& text) { std::cerr << "urplan bench: " << text << "\n"; };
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
  if (out.signal) {
    std::cerr << "urplan bench: interrupted; results.json and report.md hold the "
              << out.summary["runs"].get<std::size_t>() << " runs that finished\n";
    return 128 + out.signal;
  }
  return kExitOk;
}

// `urplan bench --scheduler ADDR` or `--workers N`: the same sweep on Dask's distributed
// scheduler, run by urplan's Python package (python3 -m urplan.distributed bench, which writes
// the same files); this process becomes it.
struct DaskFlags {
  std::string scheduler;
  int workers = 0;
};

int RunOnDask(const SuiteOptions& o, const DaskFlags& dask, bool time_limit_given) {
  if (!o.moveit.empty() || !o.robot.empty()) {
    throw InputError(
        "--scheduler/--workers take problem files (--suite, --problem); a MoveIt "
        "folder runs here, with --threads");
  }
  if (!o.baseline.empty()) throw InputError("--baseline is not taken with --scheduler/--workers");
  if (o.threads != 1) {
    throw InputError(
        "--threads is for one machine; with --scheduler/--workers each Dask worker "
        "runs one plan at a time");
  }
  const char* env = std::getenv("URPLAN_PYTHON");
  const std::string python = env && *env ? env : "/usr/bin/python3";
  const std::string probe =
      "'" + python + "' -c 'import urplan.distributed, distributed' " + ">/dev/null 2>&1";
  if (std::system(probe.c_str()) != 0) {
    throw InputError(
        "--scheduler/--workers run the sweep with urplan's Python package on Dask: " + python +
        " cannot import urplan.distributed and distributed (tools/run_seed.sh "
        "installs the package, tools/install_deps.sh python3-distributed; "
        "URPLAN_PYTHON=... names another interpreter)");
  }
  std::vector<std::string> args = {python, "-m", "urplan.distributed", "bench", "--out", o.out};
  for (const std::string& s : o.suites) args.insert(args.end(), {"--suite", s});
  for (const std::string& p : o.problems) args.insert(args.end(), {"--problem", p});
  std::string planners;
  for (const std::string& p : o.planners) planners += (planners.empty() ? "" : ",") + p;
  if (!planners.empty()) args.insert(args.end(), {"--planners", planners});
  args.insert(args.end(), {"--runs", std::to_string(o.runs)});
  char number[64];
  if (time_limit_given || o.cpu_time_limit <= 0) {
    std::snprintf(number, sizeof number, "%.17g", o.time_limit);
    args.insert(args.end(), {"--time-limit", number});
  }
  if (o.cpu_time_limit > 0) {
    std::snprintf(number, sizeof number, "%.17g", o.cpu_time_limit);
    args.insert(args.end(), {"--cpu-time-limit", number});
  }
  if (o.no_plots) args.push_back("--no-plots");
  if (!dask.scheduler.empty()) {
    args.insert(args.end(), {"--scheduler", dask.scheduler});
  } else {
    args.insert(args.end(), {"--workers", std::to_string(dask.workers)});
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  execv(python.c_str(), argv.data());
  throw InputError(python + ": cannot run it: " + std::strerror(errno));
}

}  // namespace

void RegisterBenchSuite(CLI::App& bench, Commands& commands) {
  auto o = std::make_shared<SuiteOptions>();
  auto dask = std::make_shared<DaskFlags>();
  bench.add_option("--suite", o->suites, "Folder of problem JSON files (repeatable; recursive)");
  bench.add_option("--problem", o->problems, "Problem JSON (repeatable)");
  bench.add_option("--moveit", o->moveit,
                   "A MotionBenchMaker folder: SCENARIO/sceneNNNN.yaml + requestNNNN.yaml (or one "
                   "scenario's folder); needs --robot");
  bench.add_option("--robot", o->robot,
                   "--moveit's robot: an MJCF file or a URDF (with --srdf, --package-path)");
  bench.add_option("--srdf", o->urdf.srdf, "The URDF robot's SRDF (as scene new)");
  bench.add_option("--package-path", o->urdf.package_paths,
                   "Folders of ROS packages for package:// paths (repeatable; as scene new)");
  bench.add_flag("--hulls{false}", o->urdf.decompose,
                 "--moveit's URDF robot: collide each collision mesh as its convex hull (as "
                 "scene new)");
  bench
      .add_option("--planners", o->planners,
                  "Comma-separated planners (default: ours and, when built with OMPL, "
                  "ompl:RRTConnect, ompl:RRT, ompl:RRTstar, ompl:BITstar)")
      ->delimiter(',');
  bench.add_option("--runs", o->runs, "Seeds 1..N per planner and problem")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  CLI::Option* time_limit =
      bench
          .add_option("--time-limit", o->time_limit,
                      "Wall-clock seconds per run (off when only --cpu-time-limit is given)")
          ->check(CLI::Range(0.001, kMaxTimeLimit))
          ->capture_default_str();
  bench
      .add_option("--cpu-time-limit", o->cpu_time_limit,
                  "CPU seconds of the planning thread per run, beside the wall clock's: the same "
                  "answers on a busy machine")
      ->check(CLI::Range(0.001, kMaxTimeLimit));
  bench.add_option("--threads", o->threads, "Runs in parallel (one checker each)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  bench.add_option("--out", o->out,
                   "Folder for results.json, report.md, plots/, ompl/*.log (and scenes/)");
  bench.add_flag("--no-plots", o->no_plots, "Skip the gnuplot PNGs");
  CLI::Option* scheduler =
      bench.add_option("--scheduler", dask->scheduler,
                       "Run the sweep on this Dask scheduler, tcp://HOST:PORT (one task per run, "
                       "on its workers; the same files; urplan's Python package and "
                       "python3-distributed do it: python3 -m urplan.distributed bench)");
  bench
      .add_option("--workers", dask->workers,
                  "Run the sweep on a Dask LocalCluster of N worker processes here (as "
                  "--scheduler)")
      ->check(CLI::Range(1, 4096))
      ->excludes(scheduler);
  bench.add_option("--baseline", o->baseline,
                   "An earlier results.json: report.md adds a before -> after table");
  bench.footer(
      "report.md and results.json hold a table per problem and one per scenario (a problem's\n"
      "folder): solved / valid / total runs per planner, median and p95 of the whole call, the\n"
      "search, smoothing and certification, path length and waypoints; and per problem what its\n"
      "scene's checker costs beside MuJoCo's floor (as bench checker, 200 configurations, 0.1 s).\n"
      "A problem whose start or\n"
      "goal is invalid, or whose MoveIt scene or request cannot be read, is counted invalid and\n"
      "the runs go on. Ctrl-C stops the runs in progress and writes what finished, marked\n"
      "\"interrupted\": true (exit 130).\n\n"
      "Examples:\n"
      "  urplan bench --suite mjcf/problems --runs 20 --threads 2 --out bench/\n"
      "  urplan bench --suite mjcf/problems --runs 20 --scheduler tcp://HOST:8786 --out bench/\n"
      "  urplan bench --problem mjcf/problems/seed.json --planners rrt-connect,ompl:RRTConnect "
      "--runs 50 --out seed_bench/\n"
      "  urplan bench --moveit mbm/ --robot ur5.urdf --srdf ur5.srdf --package-path ~/ws/src \\\n"
      "    --planners rrt-connect --runs 1 --cpu-time-limit 5 --out mbm_bench/\n"
      "  urplan bench checker --scene mjcf/scenes/seed_workspace.xml");
  commands.push_back({&bench, [o, dask, time_limit] {
                        if (o->out.empty()) {
                          throw InputError(
                              "urplan bench needs --out DIR (or a subcommand: " +
                              std::string("checker, plan, verify, play, ik, generate)"));
                        }
                        SuiteOptions options = *o;
                        // A CPU-time limit alone: no wall-clock limit, so that a busy machine
                        // gives the same answers.
                        if (options.cpu_time_limit > 0 && time_limit->count() == 0) {
                          options.time_limit = std::numeric_limits<double>::infinity();
                        }
                        if (!dask->scheduler.empty() || dask->workers > 0) {
                          return RunOnDask(options, *dask, time_limit->count() > 0);
                        }
                        return RunSuite(options);
                      }});
}

}  // namespace urplan::cli
