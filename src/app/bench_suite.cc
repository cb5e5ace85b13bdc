// urplan bench's whole run (src/app/bench_suite.h): the jobs, the runs, results.json, report.md,
// the OMPL logs and the plots.
#include "src/app/bench_suite.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <tuple>

#include "planners/ompl_planner.h"
#include "planners/registry.h"
#include "src/app/bench_micro.h"
#include "src/app/bench_moveit.h"
#include "src/app/plan.h"
#include "src/model/mujoco_handlers.h"
#include "src/platform/atomic_file.h"
#include "src/platform/interrupt.h"

namespace urplan {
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
  if (out.empty() && o.moveit.empty()) {
    throw InputError("give --suite DIR, --problem P.json or --moveit DIR --robot ROBOT");
  }
  return out;
}

}  // namespace

nlohmann::ordered_json CheckerCosts(const std::shared_ptr<const Scene>& scene) {
  CheckerBenchRequest request;
  request.configs = 200;
  request.seed = 1;
  request.seconds = 0.1;
  request.valid_only = true;
  const CheckerBenchResult r = MeasureChecker(scene, request);
  const nlohmann::ordered_json& f = r.figures;
  const bool valid = r.valid_configs > 0;
  auto us = [&](const char* key) {
    const double rate = f[std::string(valid ? "valid_" : "") + key].get<double>();
    return rate > 0 ? 1e6 / rate : 0.0;
  };
  const double check = us("checks_per_s"), floor = us("floor_checks_per_s");
  return {{"pairs", f["pairs"]},
          {"valid_fraction", f["valid_fraction"]},
          {"check_us", check},
          {"floor_us", floor},
          {"times_floor", check > 0 ? floor / check : 0.0},
          {"distances_us", us("distances_per_s")},
          {"margin_floor_us", us("margin_floor_per_s")}};
}

namespace {

std::string Plural(long long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// 40 s, 12 min, 3 h 20 min.
std::string Duration(double seconds) {
  if (seconds < 120) return std::to_string(static_cast<long long>(std::ceil(seconds))) + " s";
  const long long minutes = static_cast<long long>(std::ceil(seconds / 60));
  if (minutes < 120) return std::to_string(minutes) + " min";
  return std::to_string(minutes / 60) + " h " + std::to_string(minutes % 60) + " min";
}

}  // namespace

std::string SuiteAnnouncement(int problems, int planners, int runs, int threads, double time_limit,
                              double cpu_time_limit) {
  const long long total = static_cast<long long>(problems) * planners * runs;
  std::string out = Plural(total, "run", "runs") + " (" + Plural(problems, "problem", "problems") +
                    " x " + Plural(planners, "planner", "planners") + " x " +
                    Plural(runs, "seed", "seeds") + ") on " + Plural(threads, "thread", "threads");
  // The longest one run's search takes: its wall-clock limit; with only a CPU-time limit, that
  // much CPU time, which on a busy machine takes longer (so "about", not "at most"). Loading and
  // certification come on top.
  const bool wall = std::isfinite(time_limit);
  const double each = wall ? time_limit : cpu_time_limit;
  if (each > 0 && std::isfinite(each)) {
    const double waves = std::ceil(static_cast<double>(total) / std::max(threads, 1));
    out += std::string("; a run's search stops at ") + Duration(each) +
           (wall ? "" : " of CPU time") + ", so " + (wall ? "at most " : "about ") +
           Duration(waves * each) + " of searching if every run goes to its limit";
  }
  return out + "; Ctrl-C keeps the runs that finished";
}

SuiteSweep PrepareSuite(SuiteOptions& o) {
  if (!o.baseline.empty()) o.baseline_results = ReadBaseline(o.baseline);
  if (!o.moveit.empty() && o.robot.empty()) {
    throw InputError("--moveit " + o.moveit + " needs --robot ROBOT (an MJCF scene or a URDF)");
  }
  if (o.moveit.empty() && !o.robot.empty()) throw InputError("--robot is for --moveit DIR");
  SuiteSweep sweep;
  std::vector<SuiteProblem>& problems = sweep.problems;
  for (const std::string& p : SuiteProblems(o)) {
    SuiteProblem sp;
    sp.path = p;
    sp.scenario = fs::path(p).parent_path().filename().string();
    problems.push_back(std::move(sp));
  }
  if (!o.moveit.empty()) {
    for (const MoveItBenchProblem& m : FindMoveItProblems(o.moveit)) {
      SuiteProblem sp;
      sp.path = m.request_yaml;
      sp.scenario = m.scenario;
      sp.moveit = m;
      problems.push_back(std::move(sp));
    }
  }
  std::vector<std::string>& planners = sweep.planners;
  planners = o.planners;
  if (planners.empty()) {
    planners = DefaultPlannerNames();
    for (const auto& n : OmplPlannerNames()) planners.push_back(n);
  }
  for (const auto& p : planners) MakeSearchAlgorithm(p);  // unknown names fail before any work
  for (SuiteProblem& sp : problems) {
    if (sp.moveit) continue;
    sp.problem = LoadProblem(sp.path);
    sp.scene = Scene::Load(sp.problem.scene_path, sp.problem.scene_options);
  }
  if (!o.moveit.empty()) CheckMoveItRobot(o.robot, o.urdf);
  CreateFolder(o.out);  // before the runs: a bad --out fails at once
  for (const SuiteProblem& sp : problems) {
    sweep.problem_paths.push_back(sp.path);
    sweep.scenario_of.push_back(sp.scenario);
  }
  sweep.total = static_cast<int>(problems.size() * planners.size()) * o.runs;
  return sweep;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  char text[64];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  return text;
}

SuiteOutcome RunBenchSuite(SuiteOptions o, const std::function<void(int, int, double)>& progress) {
  SuiteSweep sweep = PrepareSuite(o);
  std::vector<SuiteProblem>& problems = sweep.problems;
  const std::vector<std::string>& planners = sweep.planners;
  SuiteGathered g;

  const auto t0 = std::chrono::steady_clock::now();
  g.started = UtcNow();
  // Ctrl-C (and SIGTERM, SIGHUP): recorded by the handler, polled by the runs.
  const CooperativeInterrupts cooperative;
  RunLimits limits;
  limits.time_limit = o.time_limit;
  limits.cpu_time_limit = o.cpu_time_limit;
  limits.interrupted = [] { return PendingInterrupt() != 0; };
  const int total = sweep.total;
  if (o.announce) {
    o.announce(SuiteAnnouncement(static_cast<int>(problems.size()),
                                 static_cast<int>(planners.size()), o.runs, o.threads, o.time_limit,
                                 o.cpu_time_limit));
  }
  int done_before = 0;
  int& scenes_compiled = g.scenes_compiled;
  std::vector<RunRecord>& records = g.records;
  std::map<std::string, std::string>& unreadable = g.unreadable;
  std::map<std::string, std::vector<std::string>>& problem_notes = g.problem_notes;
  std::map<std::string, nlohmann::ordered_json>& checker_costs = g.checker_costs;
  for (SuiteProblem& sp : problems) {
    if (limits.interrupted()) break;
    std::string why;
    if (sp.moveit) {
      const fs::path folder = fs::path(o.out) / "scenes" / sp.scenario;
      try {
        CreateFolder(folder.string());
        MoveItBenchScene loaded =
            LoadMoveItProblem(*sp.moveit, o.robot, o.urdf,
                              (folder / ("scene" + sp.moveit->number + ".xml")).string());
        ++scenes_compiled;
        sp.scene = std::move(loaded.scene);
        sp.problem = std::move(loaded.problem);
        if (!loaded.notes.empty()) problem_notes[sp.path] = loaded.notes;
      } catch (const InputError& e) {
        why = e.what();
      } catch (const MujocoError& e) {
        why = std::string("MuJoCo: ") + e.what();
      }
    }
    std::vector<BenchJob> jobs;
    for (const auto& planner : planners) {
      for (int run = 0; run < o.runs; ++run) {
        jobs.push_back(
            {planner, sp.path, &sp.problem, sp.scene, static_cast<std::uint64_t>(run + 1)});
      }
    }
    std::vector<RunRecord> these;
    if (why.empty()) {
      these = RunJobs(jobs, limits, o.threads, true, [&](int done, int) {
        if (progress) {
          progress(done_before + done, total,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
      });
    } else {
      // Counted as invalid, every run of it, as benchmarks count a problem they cannot pose.
      unreadable[sp.path] = why;
      for (const BenchJob& job : jobs) {
        RunRecord r;
        r.planner = job.planner;
        r.problem = job.problem_path;
        r.seed = job.seed;
        r.status = PlanStatus::kInvalidStart;
        r.message = why;
        r.unreadable = true;
        r.finished = true;
        these.push_back(r);
      }
      if (progress) {
        progress(done_before + static_cast<int>(jobs.size()), total,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
    }
    if (why.empty() && sp.scene && !limits.interrupted()) {
      checker_costs[sp.path] = CheckerCosts(sp.scene);
    }
    done_before += static_cast<int>(jobs.size());
    for (RunRecord& r : these) {
      if (r.finished) records.push_back(std::move(r));
    }
    if (sp.moveit) sp.scene.reset();  // its runs are done: one scene in memory at a time
  }
  g.signal = PendingInterrupt();
  g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return WriteSuite(o, sweep, std::move(g));
}

SuiteOutcome WriteSuite(const SuiteOptions& o, const SuiteSweep& sweep, SuiteGathered g) {
  const std::vector<std::string>& problem_paths = sweep.problem_paths;
  const std::vector<std::string>& scenario_of = sweep.scenario_of;
  const std::vector<std::string>& planners = sweep.planners;
  const int total = sweep.total;
  const int signal = g.signal;
  const bool interrupted = signal != 0 || !g.stop_reason.empty();
  const double seconds = g.seconds;
  const std::string& started = g.started;
  const int scenes_compiled = g.scenes_compiled;
  const std::map<std::string, std::string>& unreadable = g.unreadable;
  const std::map<std::string, std::vector<std::string>>& problem_notes = g.problem_notes;
  const std::map<std::string, nlohmann::ordered_json>& checker_costs = g.checker_costs;
  // In the problems' order, then the planners', then the seeds' (as the runs here come): the
  // same tables however the records were gathered.
  std::vector<RunRecord> records = std::move(g.records);
  std::map<std::string, std::size_t> problem_index, planner_index;
  for (std::size_t i = 0; i < problem_paths.size(); ++i) problem_index.emplace(problem_paths[i], i);
  for (std::size_t i = 0; i < planners.size(); ++i) planner_index.emplace(planners[i], i);
  auto key = [&](const RunRecord& r) {
    return std::make_tuple(problem_index.count(r.problem) ? problem_index.at(r.problem) : 0,
                           planner_index.count(r.planner) ? planner_index.at(r.planner) : 0,
                           r.seed);
  };
  std::stable_sort(records.begin(), records.end(),
                   [&](const RunRecord& a, const RunRecord& b) { return key(a) < key(b); });

  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const auto& p : problem_paths) {
    for (const auto& planner : planners) {
      std::vector<const RunRecord*> runs;
      nlohmann::ordered_json per_run = nlohmann::ordered_json::array();
      for (const RunRecord& r : records) {
        if (r.problem != p || r.planner != planner) continue;
        runs.push_back(&r);
        nlohmann::ordered_json run = {{"seed", r.seed},
                                      {"status", r.unreadable ? "unreadable" : ToString(r.status)}};
        run.update(ToJson(r.stats, true));
        run["verified"] = r.verified;
        per_run.push_back(run);
      }
      nlohmann::ordered_json agg = Aggregate(runs, o.time_limit, o.cpu_time_limit);
      // An interrupted benchmark's problems that no run reached still name themselves.
      agg["planner"] = planner;
      agg["problem"] = p;
      agg["runs_detail"] = per_run;
      results.push_back(agg);
    }
  }
  const nlohmann::ordered_json scenarios =
      ScenarioResults(records, problem_paths, scenario_of, planners);
  nlohmann::ordered_json doc = {{"format", "urplan-bench"},
                                {"version", 1},
                                {"interrupted", interrupted},
                                {"runs", o.runs},
                                {"threads", o.threads},
                                {"time_limit_s", FiniteOrNull(o.time_limit)},
                                {"cpu_time_limit_s", o.cpu_time_limit},
                                {"seconds", seconds},
                                {"runs_planned", total},
                                {"runs_finished", records.size()},
                                {"deterministic_note",
                                 "our planners give the same result per seed at any thread "
                                 "count; OMPL's generator is process-global, so its runs are not "
                                 "reproducible per seed"}};
  if (!o.moveit.empty()) {
    nlohmann::ordered_json notes = nlohmann::ordered_json::object();
    for (const auto& [problem, lines] : problem_notes) notes[ShortName(problem)] = lines;
    doc["moveit"] = {{"folder", o.moveit},
                     {"robot", o.robot},
                     {"scenes_compiled", scenes_compiled},
                     {"notes", notes}};
  }
  nlohmann::ordered_json checker = nlohmann::ordered_json::object();
  for (const auto& p : problem_paths) {
    if (const auto it = checker_costs.find(p); it != checker_costs.end()) {
      checker[ShortName(p)] = it->second;
    }
  }
  doc["checker"] = checker;
  doc["scenarios"] = scenarios;
  doc["results"] = results;
  WriteFileAtomically((fs::path(o.out) / "results.json").string(), doc.dump(2) + "\n");
  // Problems whose start or goal is invalid, or that could not be read: counted, named, and
  // left out of the times.
  std::map<std::string, std::string> invalid = unreadable;
  for (const RunRecord& r : records) {
    if (!r.message.empty()) invalid.emplace(r.problem, r.message);
  }
  std::string report;
  if (interrupted) {
    report += "**Interrupted** (" +
              (!g.stop_reason.empty() ? g.stop_reason
               : signal == SIGINT     ? std::string("SIGINT")
               : signal == SIGTERM    ? std::string("SIGTERM")
                                      : std::string("SIGHUP")) +
              "): " + std::to_string(records.size()) + " of " + std::to_string(total) +
              " runs finished; the tables hold those.\n\n";
  }
  report += Report(results, problem_paths, planners, o);
  report += ScenarioReport(scenarios);
  report += CheckerReport(checker);
  if (!invalid.empty()) {
    report +=
        "\n## Invalid problems\n\nStart or goal in collision or outside the limits, or a "
        "scene or request that could not be read: " +
        std::to_string(invalid.size()) + " of " + std::to_string(problem_paths.size()) +
        " problems (solved / valid / total: valid excludes them).\n\n";
    for (const auto& [problem, why] : invalid)
      report += "- " + ShortName(problem) + ": " + why + "\n";
  }
  WriteFileAtomically((fs::path(o.out) / "report.md").string(), report);
  CreateFolder((fs::path(o.out) / "ompl").string());
  for (const auto& p : problem_paths) {
    std::string file = ShortName(p);
    std::replace(file.begin(), file.end(), '/', '_');
    WriteFileAtomically((fs::path(o.out) / "ompl" / (file + ".log")).string(),
                        OmplLog(p, planners, records, o, seconds, started));
  }
  SuiteOutcome out;
  out.signal = signal;
  if (!o.no_plots) {
    const std::string note = Plots(o.out, records, results, problem_paths, planners);
    if (!note.empty()) out.notes.push_back(note);
  }
  out.summary = nlohmann::ordered_json({{"out", o.out},
                                        {"problems", problem_paths.size()},
                                        {"invalid_problems", invalid.size()},
                                        {"planners", planners},
                                        {"runs", records.size()},
                                        {"seconds", seconds},
                                        {"interrupted", interrupted}});
  if (!o.moveit.empty()) out.summary["scenes_compiled"] = scenes_compiled;
  return out;
}

}  // namespace urplan
