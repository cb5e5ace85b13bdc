// urplan bench's whole run (src/app/bench_suite.h): the jobs, the runs, results.json, report.md,
// the OMPL logs and the plots.
#include "src/app/bench_suite.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>

#include "planners/ompl_planner.h"
#include "planners/registry.h"
#include "src/app/plan.h"
#include "src/platform/atomic_file.h"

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
  if (out.empty()) throw InputError("give --suite DIR or --problem P.json");
  return out;
}

}  // namespace

SuiteOutcome RunBenchSuite(SuiteOptions o, const std::function<void(int, int, double)>& progress) {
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
  const std::vector<RunRecord> records =
      RunJobs(jobs, o.time_limit, o.threads, true, [&](int done, int total) {
        if (progress) {
          progress(done, total,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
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
  // Problems whose start or goal is invalid: counted, named, and left out of the times.
  std::map<std::string, std::string> invalid;
  for (const RunRecord& r : records) {
    if (!r.message.empty()) invalid.emplace(r.problem, r.message);
  }
  std::string report = Report(results, problem_paths, planners, o);
  if (!invalid.empty()) {
    report += "\n## Invalid problems\n\nStart or goal in collision or outside the limits: " +
              std::to_string(invalid.size()) + " of " + std::to_string(problem_paths.size()) +
              " problems (solved / valid / total: valid excludes them).\n\n";
    for (const auto& [problem, why] : invalid)
      report += "- " + ShortName(problem) + ": " + why + "\n";
  }
  WriteFileAtomically((fs::path(o.out) / "report.md").string(), report);
  CreateFolder((fs::path(o.out) / "ompl").string());
  for (const auto& p : problem_paths) {
    WriteFileAtomically((fs::path(o.out) / "ompl" / (ShortName(p) + ".log")).string(),
                        OmplLog(p, planners, records, o, seconds, started));
  }
  SuiteOutcome out;
  if (!o.no_plots) {
    const std::string note = Plots(o.out, records, results, problem_paths, planners);
    if (!note.empty()) out.notes.push_back(note);
  }
  out.summary = nlohmann::ordered_json({{"out", o.out},
                                        {"problems", problem_paths.size()},
                                        {"invalid_problems", invalid.size()},
                                        {"planners", planners},
                                        {"runs", records.size()},
                                        {"seconds", seconds}});
  return out;
}

}  // namespace urplan
