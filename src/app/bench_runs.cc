#include "src/app/bench_runs.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "src/app/plan.h"
#include "src/certify/verifier.h"
#include "src/core/timing.h"
#include "src/model/mujoco_handlers.h"

namespace urplan {

namespace {

nlohmann::ordered_json PhaseJson(const PhaseStats& p) {
  return {{"ms", p.ms}, {"checks", p.checks}, {"distance_queries", p.distance_queries}};
}

// The field `key` of `j`, which must be there with the type T.
template <typename T>
T Field(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(where + ": field '" + key + "' is missing");
  try {
    return it->template get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + ": field '" + key + "' has the wrong type");
  }
}

PhaseStats PhaseFromJson(const nlohmann::json& j, const std::string& where) {
  PhaseStats p;
  p.ms = Field<double>(j, "ms", where);
  p.checks = Field<std::int64_t>(j, "checks", where);
  p.distance_queries = Field<std::int64_t>(j, "distance_queries", where);
  return p;
}

PlanStatus StatusFromName(const std::string& name, const std::string& where) {
  for (const PlanStatus s :
       {PlanStatus::kSolved, PlanStatus::kTimeout, PlanStatus::kMaxIterations,
        PlanStatus::kInvalidStart, PlanStatus::kInvalidGoal, PlanStatus::kUncertified}) {
    if (name == ToString(s)) return s;
  }
  throw InputError(where + ": unknown status '" + name + "'");
}

}  // namespace

nlohmann::ordered_json RunRecordJson(const RunRecord& r) {
  const PlannerStats& s = r.stats;
  const nlohmann::ordered_json stats = {{"iterations", s.iterations},
                                        {"nodes", s.nodes},
                                        {"checks", s.checks},
                                        {"distance_queries", s.distance_queries},
                                        {"plan_ms", s.plan_ms},
                                        {"total_ms", s.total_ms},
                                        {"search", PhaseJson(s.search)},
                                        {"smoothing", PhaseJson(s.smoothing)},
                                        {"certification", PhaseJson(s.certification)},
                                        {"timing_ms", s.timing_ms},
                                        {"raw_length", s.raw_length},
                                        {"length", s.length},
                                        {"raw_waypoints", s.raw_waypoints},
                                        {"waypoints", s.waypoints},
                                        {"min_clearance", s.min_clearance},
                                        {"escapes", s.escapes}};
  return {{"planner", r.planner},         {"problem", r.problem}, {"seed", r.seed},
          {"status", ToString(r.status)}, {"stats", stats},       {"verified", r.verified},
          {"verify_ms", r.verify_ms},     {"message", r.message}, {"unreadable", r.unreadable},
          {"finished", r.finished}};
}

RunRecord RunRecordFromJson(const nlohmann::json& j) {
  const std::string where = "run record";
  if (!j.is_object()) throw InputError(where + ": not a JSON object");
  RunRecord r;
  r.planner = Field<std::string>(j, "planner", where);
  r.problem = Field<std::string>(j, "problem", where);
  r.seed = Field<std::uint64_t>(j, "seed", where);
  r.status = StatusFromName(Field<std::string>(j, "status", where), where);
  const nlohmann::json stats = Field<nlohmann::json>(j, "stats", where);
  const std::string in = where + " stats";
  PlannerStats& s = r.stats;
  s.iterations = Field<std::int64_t>(stats, "iterations", in);
  s.nodes = Field<std::int64_t>(stats, "nodes", in);
  s.checks = Field<std::int64_t>(stats, "checks", in);
  s.distance_queries = Field<std::int64_t>(stats, "distance_queries", in);
  s.plan_ms = Field<double>(stats, "plan_ms", in);
  s.total_ms = Field<double>(stats, "total_ms", in);
  s.search = PhaseFromJson(Field<nlohmann::json>(stats, "search", in), in + " search");
  s.smoothing = PhaseFromJson(Field<nlohmann::json>(stats, "smoothing", in), in + " smoothing");
  s.certification =
      PhaseFromJson(Field<nlohmann::json>(stats, "certification", in), in + " certification");
  s.timing_ms = Field<double>(stats, "timing_ms", in);
  s.raw_length = Field<double>(stats, "raw_length", in);
  s.length = Field<double>(stats, "length", in);
  s.raw_waypoints = Field<int>(stats, "raw_waypoints", in);
  s.waypoints = Field<int>(stats, "waypoints", in);
  s.min_clearance = Field<double>(stats, "min_clearance", in);
  s.escapes = Field<std::int64_t>(stats, "escapes", in);
  r.verified = Field<bool>(j, "verified", where);
  r.verify_ms = Field<double>(j, "verify_ms", where);
  r.message = Field<std::string>(j, "message", where);
  r.unreadable = Field<bool>(j, "unreadable", where);
  r.finished = Field<bool>(j, "finished", where);
  return r;
}

RunRecord UnreadableRecord(const std::string& problem_path, const std::string& planner,
                           std::uint64_t seed, const std::string& why) {
  RunRecord r;
  r.planner = planner;
  r.problem = problem_path;
  r.seed = seed;
  r.status = PlanStatus::kInvalidStart;
  r.message = why;
  r.unreadable = true;
  r.finished = true;
  return r;
}

RunRecord RunProblemFile(const std::string& problem_path, const std::string& planner,
                         std::uint64_t seed, const RunLimits& limits) {
  // The problems this process has read, with their compiled scenes.
  struct Loaded {
    Problem problem;
    std::shared_ptr<const Scene> scene;
    std::string why;  // why it could not be read
  };
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const Loaded>> cache;
  std::shared_ptr<const Loaded> loaded;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[problem_path];
    if (!slot) {
      auto made = std::make_shared<Loaded>();
      try {
        made->problem = LoadProblem(problem_path);
        made->scene = Scene::Load(made->problem.scene_path, made->problem.scene_options);
      } catch (const InputError& e) {
        made->why = e.what();
      } catch (const MujocoError& e) {
        made->why = std::string("MuJoCo: ") + e.what();
      }
      slot = made;
    }
    loaded = slot;
  }
  if (!loaded->why.empty()) return UnreadableRecord(problem_path, planner, seed, loaded->why);
  const BenchJob job{planner, problem_path, &loaded->problem, loaded->scene, seed};
  return RunJobs({job}, limits, 1, true, {}).front();
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double at = q * (values.size() - 1);
  const auto lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (at - lo) * (values[hi] - values[lo]);
}

std::vector<RunRecord> RunJobs(const std::vector<BenchJob>& jobs, const RunLimits& limits,
                               int threads, bool verify,
                               const std::function<void(int, int)>& progress) {
  std::vector<RunRecord> records(jobs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  std::exception_ptr error;
  std::mutex error_mutex;
  auto interrupted = [&limits] { return limits.interrupted && limits.interrupted(); };
  auto work = [&] {
    while (true) {
      const std::size_t i = next++;
      if (i >= jobs.size()) return;
      if (interrupted()) continue;  // no new run starts; the record stays unfinished
      try {
        const BenchJob& job = jobs[i];
        const Problem& problem = *job.problem;
        PlannerOptions po;
        po.seed = job.seed;
        po.time_limit = limits.time_limit;
        po.cpu_time_limit = limits.cpu_time_limit;
        if (limits.interrupted) po.stop = StopCondition::When(limits.interrupted);
        PlanResult r;
        if (problem.goal_pose) {
          // A pose goal as urplan plan takes it: its inverse-kinematics solutions first.
          PlanRequest request;
          request.planner = job.planner;
          request.options = po;
          request.goal_pose = GoalPoseRequest{*problem.goal_pose, problem.goal_branch};
          r = Plan(job.scene, problem.start, problem.goal, request).result;
        } else {
          std::vector<JointVector> goals = {problem.goal};
          goals.insert(goals.end(), problem.more_goals.begin(), problem.more_goals.end());
          r = PlanPath(job.planner, job.scene, problem.start, goals, po);
        }
        if (interrupted()) continue;  // stopped by it, or ended beside it: not counted
        RunRecord& rec = records[i];
        rec.finished = true;
        rec.planner = job.planner;
        rec.problem = job.problem_path;
        rec.seed = job.seed;
        rec.status = r.status;
        rec.stats = r.stats;
        // A start or goal in collision or outside the limits: the run counts as invalid (as
        // benchmarks count such problems), and the sweep goes on.
        if (r.status == PlanStatus::kInvalidStart || r.status == PlanStatus::kInvalidGoal) {
          rec.message = r.message;
        }
        if (r.status == PlanStatus::kSolved) {
          // Timed as `urplan plan` times its result (the report's movej a = v = 1).
          const auto t0 = std::chrono::steady_clock::now();
          (void)TimePath(r.path, MoveParameters{});
          rec.stats.timing_ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
        }
        if (verify && r.status == PlanStatus::kSolved) {
          const auto t0 = std::chrono::steady_clock::now();
          VerifyOptions vo;
          vo.start = problem.start;
          // The goal the path reached: one of the problem's goals (within 1e-9 rad), or a pose
          // goal's inverse-kinematics solution.
          vo.goal = problem.goal;
          if (problem.goal_pose) {
            vo.goal = r.path.back();
          } else {
            for (const JointVector& g : problem.more_goals) {
              if ((g - r.path.back()).cwiseAbs().maxCoeff() <= 1e-9) vo.goal = g;
            }
          }
          rec.verified = Verify(job.scene, r.path, vo).verified;
          rec.verify_ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = jobs.size();
        return;
      }
      const int d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(d, static_cast<int>(jobs.size()));
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(threads, 1); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return records;
}

nlohmann::ordered_json FiniteOrNull(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json Aggregate(const std::vector<const RunRecord*>& runs, double time_limit,
                                 double cpu_time_limit) {
  std::vector<double> plan_ms, total_ms, checks, length, waypoints, raw_length, raw_waypoints;
  std::vector<double> iterations, escapes, clearance, verify_ms, all_ms, queries, timing_ms;
  // Per phase: ms, checks, distance queries.
  std::vector<double> phase_values[3][3];
  int solved = 0, verified = 0, invalid = 0;
  for (const RunRecord* r : runs) {
    if (r->status == PlanStatus::kInvalidStart || r->status == PlanStatus::kInvalidGoal) {
      ++invalid;
      continue;
    }
    all_ms.push_back(r->stats.total_ms);
    if (r->status != PlanStatus::kSolved) continue;
    ++solved;
    verified += r->verified;
    plan_ms.push_back(r->stats.plan_ms);
    total_ms.push_back(r->stats.total_ms);
    checks.push_back(static_cast<double>(r->stats.checks));
    length.push_back(r->stats.length);
    waypoints.push_back(r->stats.waypoints);
    raw_length.push_back(r->stats.raw_length);
    raw_waypoints.push_back(r->stats.raw_waypoints);
    iterations.push_back(static_cast<double>(r->stats.iterations));
    escapes.push_back(static_cast<double>(r->stats.escapes));
    clearance.push_back(r->stats.min_clearance);
    verify_ms.push_back(r->verify_ms);
    queries.push_back(static_cast<double>(r->stats.distance_queries));
    timing_ms.push_back(r->stats.timing_ms);
    const PhaseStats* phases[] = {&r->stats.search, &r->stats.smoothing, &r->stats.certification};
    for (int p = 0; p < 3; ++p) {
      phase_values[p][0].push_back(phases[p]->ms);
      phase_values[p][1].push_back(static_cast<double>(phases[p]->checks));
      phase_values[p][2].push_back(static_cast<double>(phases[p]->distance_queries));
    }
  }
  nlohmann::ordered_json phases;
  const char* names[] = {"search", "smoothing", "certification"};
  for (int p = 0; p < 3; ++p) {
    phases[names[p]] = {{"median_ms", Quantile(phase_values[p][0], 0.5)},
                        {"median_checks", Quantile(phase_values[p][1], 0.5)},
                        {"median_distance_queries", Quantile(phase_values[p][2], 0.5)}};
  }
  phases["timing"] = {{"median_ms", Quantile(timing_ms, 0.5)}};
  const double n = runs.empty() ? 1.0 : static_cast<double>(runs.size());
  auto max_of = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  return {{"planner", runs.empty() ? "" : runs[0]->planner},
          {"problem", runs.empty() ? "" : runs[0]->problem},
          {"runs", runs.size()},
          {"invalid_runs", invalid},
          {"success_rate", solved / n},
          {"median_plan_ms", Quantile(plan_ms, 0.5)},
          {"median_ms", Quantile(total_ms, 0.5)},
          {"p90_ms", Quantile(total_ms, 0.9)},
          {"max_ms", max_of(total_ms)},
          {"p90_all_runs_ms", Quantile(all_ms, 0.9)},
          {"median_checks", Quantile(checks, 0.5)},
          {"median_distance_queries", Quantile(queries, 0.5)},
          {"phases", phases},
          {"median_raw_length", Quantile(raw_length, 0.5)},
          {"median_length", Quantile(length, 0.5)},
          {"median_raw_waypoints", Quantile(raw_waypoints, 0.5)},
          {"median_waypoints", Quantile(waypoints, 0.5)},
          {"max_waypoints", max_of(waypoints)},
          {"median_iterations", Quantile(iterations, 0.5)},
          {"median_escapes", Quantile(escapes, 0.5)},
          {"max_escapes", max_of(escapes)},
          {"median_min_clearance", Quantile(clearance, 0.5)},
          {"verified_rate", solved ? static_cast<double>(verified) / solved : 0.0},
          {"median_verify_ms", Quantile(verify_ms, 0.5)},
          {"time_limit_s", FiniteOrNull(time_limit)},
          {"cpu_time_limit_s", cpu_time_limit}};
}

}  // namespace urplan
