#include "src/app/plan.h"

#include <chrono>

#include "planners/ompl_planner.h"

namespace urplan {

nlohmann::ordered_json PlannerJson(const std::string& name, const PlannerOptions& o) {
  return {{"name", name},
          {"seed", o.seed},
          {"time_limit_s", o.time_limit},
          {"max_iterations", o.max_iterations},
          {"step", o.step},
          {"goal_tolerance", o.goal_tolerance},
          {"resolution", o.resolution},
          {"padding", o.padding},
          {"goal_bias", o.goal_bias},
          {"shortcut_attempts", o.shortcut_attempts},
          {"smooth", o.smooth},
          {"pf",
           {{"zeta", o.pf.zeta},
            {"eta", o.pf.eta},
            {"rho0", o.pf.rho0},
            {"d_star", o.pf.d_star},
            {"step", o.pf.step},
            {"window", o.pf.window},
            {"walk_length", o.pf.walk_length},
            {"joint_weight", o.pf.joint_weight}}}};
}

nlohmann::ordered_json ToJson(const PlannerStats& s, bool times) {
  nlohmann::ordered_json out = {{"iterations", s.iterations},
                                {"nodes", s.nodes},
                                {"escapes", s.escapes},
                                {"checks", s.checks},
                                {"distance_queries", s.distance_queries},
                                {"raw_waypoints", s.raw_waypoints},
                                {"waypoints", s.waypoints},
                                {"raw_length", s.raw_length},
                                {"length", s.length},
                                {"min_clearance", s.min_clearance}};
  auto phase = [times](const PhaseStats& p) {
    nlohmann::ordered_json j = {{"checks", p.checks}, {"distance_queries", p.distance_queries}};
    if (times) j["ms"] = p.ms;
    return j;
  };
  out["phases"] = {{"search", phase(s.search)},
                   {"smoothing", phase(s.smoothing)},
                   {"certification", phase(s.certification)}};
  if (times) {
    out["phases"]["timing"] = {{"ms", s.timing_ms}};
    out["plan_ms"] = s.plan_ms;
    out["total_ms"] = s.total_ms;
  }
  return out;
}

nlohmann::ordered_json ToJson(const PlanResult& r) {
  nlohmann::ordered_json out = {{"status", ToString(r.status)}};
  out.update(ToJson(r.stats, false));
  return out;
}

PlanOutcome Plan(const std::shared_ptr<const Scene>& scene, const JointVector& start,
                 const JointVector& goal, const PlanRequest& request) {
  MakeSearchAlgorithm(request.planner);  // an unknown name is bad input, before any work
  PlanOutcome out;
  out.result = PlanPath(request.planner, scene, start, goal, request.options);
  out.trajectory = MakeTrajectoryFile(*scene, {});
  if (out.result.status != PlanStatus::kSolved) return out;

  const PlanResult& r = out.result;
  TrajectoryFile& t = out.trajectory;
  t.path = r.path;
  // Timed as the controller will run it with the report's movej parameters (a = v = 1, r = 0).
  const MoveParameters move;
  const auto timing_start = std::chrono::steady_clock::now();
  const Timing timing = TimePath(r.path, move);
  out.result.stats.timing_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - timing_start)
          .count();
  t.time_from_start = timing.time_from_start;
  t.timing = TrajectoryTiming{move, timing.duration, timing.peak_speed, timing.peak_accel};
  t.planner = PlannerJson(request.planner, request.options);
  t.stats = ToJson(r);
  if (!request.problem_path.empty()) t.problem["problem"] = request.problem_path;
  t.problem["scene"] = scene->path();
  t.problem["start"] = JointsJson(start);
  t.problem["goal"] = JointsJson(goal);
  t.raw_path = r.raw_path;
  t.trees = r.trees;
  return out;
}

}  // namespace urplan
