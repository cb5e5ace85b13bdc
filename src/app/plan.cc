#include "src/app/plan.h"

#include <chrono>
#include <set>

#include "planners/ompl_planner.h"
#include "src/app/ik.h"

namespace urplan {

nlohmann::ordered_json PlannerJson(const std::string& name, const PlannerOptions& o) {
  nlohmann::ordered_json out = {{"name", name}, {"seed", o.seed}, {"time_limit_s", o.time_limit}};
  if (o.cpu_time_limit > 0) out["cpu_time_limit_s"] = o.cpu_time_limit;
  // Every setting the planner takes, as its registry entry describes it: its key, its value.
  class Values : public SettingsVisitor {
   public:
    explicit Values(nlohmann::ordered_json& out) : out_(out) {}
    void Real(const SettingInfo& i, double& v) override { out_[i.key] = v; }
    void Integer(const SettingInfo& i, int& v) override { out_[i.key] = v; }
    void Integer64(const SettingInfo& i, std::int64_t& v) override { out_[i.key] = v; }

   private:
    nlohmann::ordered_json& out_;
  } values(out);
  PlannerOptions copy = o;
  DescribePlannerSettings(name, copy, values);
  out["smooth"] = o.smooth;
  return out;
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

namespace {

// The goals a pose goal gives: its collision-free solutions (with the planning padding), nearest
// the start first; for "any" each branch's nearest copy. Empty, with `why`, when there is none.
std::vector<JointVector> PoseGoals(const std::shared_ptr<const Scene>& scene,
                                   const JointVector& start, const GoalPoseRequest& request,
                                   const PlannerOptions& options, IkReport* report,
                                   std::vector<int>* branches, std::string* why) {
  CheckerOptions checker_options;
  checker_options.padding = options.padding;
  CollisionChecker checker(scene, checker_options);
  IkOptions ik;
  ik.near = start;
  ik.seed = options.seed;
  *report = SolvePose(scene, request.target, checker, ik);
  std::vector<JointVector> goals;
  std::set<int> seen;
  for (const IkCandidate& c : report->candidates) {
    if (!c.valid) continue;
    if (request.branch == "nearest" ? goals.empty() : seen.insert(c.branch).second) {
      goals.push_back(c.q);
      branches->push_back(c.branch);
    }
  }
  if (goals.empty()) {
    if (report->candidates.empty()) {
      *why = "goal pose: no inverse-kinematics solution: " + report->outcome.message;
    } else {
      const IkCandidate& c = report->candidates.front();
      *why = "goal pose: all " + std::to_string(report->candidates.size()) +
             " inverse-kinematics solutions within the limits collide or come within the " +
             "padding; the nearest the start has clearance " +
             std::to_string(c.clearance * 1000.0) + " mm" +
             (c.contacts.empty() ? std::string()
                                 : " (" + scene->GeomName(c.contacts[0].geom1) + " vs " +
                                       scene->GeomName(c.contacts[0].geom2) + ")");
    }
  }
  return goals;
}

}  // namespace

PlanOutcome Plan(const std::shared_ptr<const Scene>& scene, const JointVector& start,
                 const JointVector& goal, const PlanRequest& request) {
  // An unknown name is bad input, before any work.
  const bool multiple_goals = MakeSearchAlgorithm(request.planner)->MultipleGoals();
  PlanOutcome out;
  out.trajectory = MakeTrajectoryFile(*scene, {});
  std::vector<JointVector> goals = {goal};
  if (!request.goal_pose) {
    goals.insert(goals.end(), request.more_goals.begin(), request.more_goals.end());
  }
  std::vector<int> branches;
  IkReport report;
  if (request.goal_pose) {
    const GoalPoseRequest& pose = *request.goal_pose;
    if (pose.branch != "nearest" && pose.branch != "any") {
      throw InputError("--goal-branch '" + pose.branch + "': give nearest or any");
    }
    if (pose.branch == "any" && !multiple_goals) {
      throw InputError("--goal-branch any: " + request.planner +
                       " plans to one goal; use --planner rrt-connect, or --goal-branch nearest");
    }
    std::string why;
    goals = PoseGoals(scene, start, pose, request.options, &report, &branches, &why);
    if (goals.empty()) {
      out.result.status = PlanStatus::kInvalidGoal;
      out.result.message = why;
      return out;
    }
  }
  out.result = PlanPath(request.planner, scene, start, goals, request.options);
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
  const JointVector& reached = r.path.back();
  t.problem["goal"] = JointsJson(request.goal_pose || goals.size() > 1 ? reached : goal);
  if (request.goal_pose) {
    // The goal reached (the path ends on one exactly; the nearest, to be safe).
    std::size_t k = 0;
    for (std::size_t i = 1; i < goals.size(); ++i) {
      if ((goals[i] - reached).norm() < (goals[k] - reached).norm()) k = i;
    }
    const PoseTarget& target = request.goal_pose->target;
    t.problem["goal_pose"] = {{"pose", target.pose},
                              {"frame", ToString(target.frame)},
                              {"site", report.frame_name},
                              {"branch", request.goal_pose->branch},
                              {"method", report.outcome.closed_form ? "closed-form" : "numeric"},
                              {"solution_branch", branches[k]},
                              {"valid_solutions", report.valid_count()},
                              {"solutions", report.candidates.size()}};
  }
  t.raw_path = r.raw_path;
  t.trees = r.trees;
  return out;
}

}  // namespace urplan
