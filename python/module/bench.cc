// bench.cc: `urplan bench`'s sweep in its three parts, for urplan.distributed (python/urplan/
// distributed.py): _BenchSweep (the sweep prepared as the command line prepares it, its runs as
// keys, and the one report writer, src/app/bench_suite's WriteSuite) and _bench_run (one run in
// this process, as a Dask worker makes it). Options and records cross as JSON text, every field
// exact (src/app/bench_runs' RunRecordJson).
#include <malloc.h>

#include <cstdlib>
#include <limits>
#include <string>

#include "python/module/bindings.h"
#include "src/app/bench_runs.h"
#include "src/app/bench_suite.h"

namespace urplan::python {
namespace {

using Json = nlohmann::json;

// The options of a sweep from JSON text: {"suites", "problems", "planners" (lists of str),
// "runs", "time_limit" (null: none), "cpu_time_limit", "out", "no_plots", "threads"}.
SuiteOptions SweepOptions(const std::string& text) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {
    throw InputError(std::string("sweep options: not JSON: ") + e.what());
  }
  SuiteOptions o;
  try {
    o.suites = j.value("suites", std::vector<std::string>{});
    o.problems = j.value("problems", std::vector<std::string>{});
    o.planners = j.value("planners", std::vector<std::string>{});
    o.runs = j.value("runs", 20);
    o.threads = j.value("threads", 1);
    o.time_limit = j.contains("time_limit") && j["time_limit"].is_null()
                       ? std::numeric_limits<double>::infinity()
                       : j.value("time_limit", 5.0);
    o.cpu_time_limit = j.value("cpu_time_limit", 0.0);
    o.out = j.value("out", std::string());
    o.no_plots = j.value("no_plots", false);
  } catch (const Json::exception& e) {
    throw InputError(std::string("sweep options: ") + e.what());
  }
  if (o.out.empty()) throw InputError("out: give the folder for results.json and the report");
  if (o.runs < 1) throw InputError("runs: must be at least 1");
  if (!(o.time_limit > 0)) throw InputError("time_limit: must be positive (or None)");
  if (!(o.cpu_time_limit >= 0)) throw InputError("cpu_time_limit: must be 0 (none) or positive");
  if (o.time_limit == std::numeric_limits<double>::infinity() && o.cpu_time_limit <= 0) {
    throw InputError("time_limit=None needs a cpu_time_limit: every run must have a limit");
  }
  return o;
}

class PyBenchSweep {
 public:
  explicit PyBenchSweep(const std::string& options) : options_(SweepOptions(options)) {
    py::gil_scoped_release release;
    sweep_ = PrepareSuite(options_);
    for (const SuiteProblem& p : sweep_.problems) {
      if (p.moveit) {
        throw InputError(
            "urplan.distributed takes problem files (suites, problems); a MoveIt "
            "folder runs with `urplan bench --moveit` on one machine");
      }
    }
  }

  // (problem, planner, seed) of every run, in the sweep's order: problems, planners, seeds.
  py::list Jobs() const {
    py::list out;
    for (const std::string& problem : sweep_.problem_paths) {
      for (const std::string& planner : sweep_.planners) {
        for (int run = 0; run < options_.runs; ++run) {
          out.append(py::make_tuple(problem, planner, run + 1));
        }
      }
    }
    return out;
  }

  // Writes results.json, report.md, ompl/*.log and plots/ from the records (JSON texts) and
  // returns the summary as JSON text ({"summary", "notes"}). Each problem's checker costs are
  // measured here, as bench measures them.
  std::string Write(py::handle records_arg, int signal, double seconds, const std::string& started,
                    const std::string& stop_reason) {
    SuiteGathered g;
    for (py::handle item : records_arg) {
      const std::string text = StringArg(item, "records[i]");
      Json j;
      try {
        j = Json::parse(text);
      } catch (const Json::exception& e) {
        throw InputError(std::string("records: a record is not JSON: ") + e.what());
      }
      g.records.push_back(RunRecordFromJson(j));
    }
    g.signal = signal;
    g.seconds = seconds;
    g.started = started;
    g.stop_reason = stop_reason;
    SuiteOutcome outcome;
    {
      py::gil_scoped_release release;
      for (const RunRecord& r : g.records) {
        if (r.unreadable) g.unreadable.emplace(r.problem, r.message);
      }
      if (signal == 0 && stop_reason.empty()) {
        for (const SuiteProblem& p : sweep_.problems) {
          if (p.scene && !g.unreadable.count(p.path))
            g.checker_costs[p.path] = CheckerCosts(p.scene);
        }
      }
      outcome = WriteSuite(options_, sweep_, std::move(g));
    }
    nlohmann::ordered_json doc = {{"summary", outcome.summary}, {"notes", outcome.notes}};
    return doc.dump();
  }

  const SuiteSweep& sweep() const { return sweep_; }
  int runs() const { return options_.runs; }

 private:
  SuiteOptions options_;
  SuiteSweep sweep_;
};

// One run in this process (its problem read and compiled once per process): the record's JSON.
std::string BenchRun(py::handle problem, py::handle planner, py::handle seed, py::handle time_limit,
                     py::handle cpu_time_limit) {
  const std::string path = FileArg(problem, "problem");
  const std::string name = StringArg(planner, "planner");
  const auto s = static_cast<std::uint64_t>(IntArg(seed, "seed", 0, (1LL << 62)));
  RunLimits limits;
  limits.time_limit = time_limit.is_none() ? std::numeric_limits<double>::infinity()
                                           : RangeArg(time_limit, "time_limit", 0, 1e9, true);
  limits.cpu_time_limit = RangeArg(cpu_time_limit, "cpu_time_limit", 0, 1e9);
  RunRecord r;
  {
    py::gil_scoped_release release;
    r = RunProblemFile(path, name, s, limits);
  }
  return RunRecordJson(r).dump();
}

// Dask's nanny starts every worker with MALLOC_TRIM_THRESHOLD_=65536 (its config's
// distributed.nanny.pre-spawn-environ). Setting any of glibc's thresholds turns off its dynamic
// ones: the mmap threshold then stays at 128 KiB, so that every block above it (a collision
// checker's MuJoCo data, a planner's node arrays) is mmapped afresh, faulted in page by page and
// unmapped on every run, and the heap is trimmed back at every 64 KiB free at its top. That made
// each plan 8 to 12 % slower than in `urplan bench` (docs/PITFALLS.md). Where the environment
// holds Dask's value, this raises both to where glibc's dynamic thresholds can rise (mmap 32 MiB
// and trim 64 MiB on 64-bit, 512 KiB and 1 MiB on 32-bit): how a process without the setting runs
// once its large blocks have been freed. A trim threshold of another value, or an
// MALLOC_MMAP_THRESHOLD_, was chosen by someone and is left as it is. Once a process; whether it
// set them.
bool WorkerMalloc() {
#if defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
  static const bool tuned = [] {
    const char* trim = std::getenv("MALLOC_TRIM_THRESHOLD_");
    if (trim == nullptr || std::string(trim) != "65536" ||
        std::getenv("MALLOC_MMAP_THRESHOLD_") != nullptr) {
      return false;
    }
    constexpr int kMmapCeiling = sizeof(long) == 8 ? 32 * 1024 * 1024 : 512 * 1024;
    return mallopt(M_MMAP_THRESHOLD, kMmapCeiling) == 1 &&
           mallopt(M_TRIM_THRESHOLD, 2 * kMmapCeiling) == 1;
  }();
  return tuned;
#else
  return false;
#endif
}

}  // namespace

void BindBench(py::module_& m) {
  py::class_<PyBenchSweep>(m, "_BenchSweep",
                           "urplan bench's sweep, prepared as the command line prepares it "
                           "(urplan.distributed uses it; not a public API).")
      .def(py::init([](py::handle options) {
             return std::make_unique<PyBenchSweep>(StringArg(options, "options"));
           }),
           py::arg("options"), "_BenchSweep(options)\n--\n\nThe sweep of the JSON options.")
      .def("jobs", &PyBenchSweep::Jobs, "jobs()\n--\n\n(problem, planner, seed) of every run.")
      .def(
          "write",
          [](PyBenchSweep& s, py::handle records, py::handle signal, py::handle seconds,
             py::handle started, py::handle stop_reason) {
            return s.Write(records, static_cast<int>(IntArg(signal, "signal", 0, 64)),
                           NumberArg(seconds, "seconds"), StringArg(started, "started"),
                           StringArg(stop_reason, "stop_reason"));
          },
          py::arg("records"), py::arg("signal"), py::arg("seconds"), py::arg("started"),
          py::arg("stop_reason") = "",
          "write(records, signal, seconds, started, stop_reason='')\n--\n\nThe report of the "
          "gathered runs.")
      .def_property_readonly("problems",
                             [](const PyBenchSweep& s) { return s.sweep().problem_paths; })
      .def_property_readonly("planners", [](const PyBenchSweep& s) { return s.sweep().planners; })
      .def_property_readonly("runs", &PyBenchSweep::runs)
      .def_property_readonly("total", [](const PyBenchSweep& s) { return s.sweep().total; });
  m.def("_bench_run", &BenchRun, py::arg("problem"), py::arg("planner"), py::arg("seed"),
        py::arg("time_limit"), py::arg("cpu_time_limit"),
        "_bench_run(problem, planner, seed, time_limit, cpu_time_limit)\n--\n\n"
        "One run of a sweep in this process: its record as JSON text.");
  m.def(
      "_failed_record",
      [](py::handle problem, py::handle planner, py::handle seed, py::handle message) {
        return RunRecordJson(UnreadableRecord(
                                 StringArg(problem, "problem"), StringArg(planner, "planner"),
                                 static_cast<std::uint64_t>(IntArg(seed, "seed", 0, (1LL << 62))),
                                 StringArg(message, "message")))
            .dump();
      },
      py::arg("problem"), py::arg("planner"), py::arg("seed"), py::arg("message"),
      "_failed_record(problem, planner, seed, message)\n--\n\nThe record (JSON text) of a run "
      "that could not be made: counted invalid, with the reason.");
  m.def("_worker_malloc", &WorkerMalloc,
        "_worker_malloc()\n--\n\nOn a Dask worker (MALLOC_TRIM_THRESHOLD_=65536, Dask's, and no "
        "MALLOC_MMAP_THRESHOLD_): glibc's mmap and trim thresholds raised to where its dynamic "
        "ones can rise, once; whether it set them.");
  m.def("_utc_now", &UtcNow, "_utc_now()\n--\n\nThe time now, UTC, as results' logs write it.");
}

}  // namespace urplan::python
