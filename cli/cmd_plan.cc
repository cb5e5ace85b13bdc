// urplan plan: a collision-free path from start to goal, written as trajectory JSON (and CSV).
#include <cstdio>
#include <iostream>
#include <limits>

#include "cli/cli.h"
#include "planners/registry.h"
#include "src/app/plan.h"
#include "src/core/joint_input.h"
#include "src/model/moveit_request.h"

namespace urplan::cli {
namespace {

struct PlanOptions {
  std::string problem, scene, start, goal, out, csv, request;
  bool degrees = false;
  // A goal pose: the text, its frame, millimetres, the frame it places, the branch.
  std::string goal_pose, frame = "base", site, goal_branch = "nearest";
  bool mm = false;
  CLI::Option* goal_branch_option = nullptr;
  SceneFlags scene_flags;
  std::string planner = "rrt-connect";
  PlannerOptions planner_options;
  PlannerSettingFlags setting_flags;
  double resolution_deg = 1.0;
  bool no_smooth = false;
  bool save_trees = false;
};

int RunPlan(const PlanOptions& options) {
  std::shared_ptr<const Scene> scene;
  JointVector start, goal;
  PlanRequest request;
  std::optional<GoalPoseRequest> goal_pose;
  if (!options.goal_pose.empty()) {
    // The text first: a typo is reported before MuJoCo's work.
    GoalPoseRequest g;
    g.target.pose = ParsePendantPose(options.goal_pose, options.mm, "--goal-pose");
    g.target.frame = ParsePoseFrame(options.frame, "--frame");
    g.target.site = options.site;
    g.branch = options.goal_branch;
    goal_pose = g;
  }
  if (!options.problem.empty()) {
    const ProblemScene loaded = LoadProblemScene(options.problem, options.scene_flags.overrides());
    scene = loaded.scene;
    start = loaded.problem.start;
    goal = loaded.problem.goal;
    request.more_goals = loaded.problem.more_goals;
    request.problem_path = loaded.problem.path;
    if (!goal_pose && loaded.problem.goal_pose) {
      goal_pose = GoalPoseRequest{*loaded.problem.goal_pose, loaded.problem.goal_branch};
      if (options.goal_branch_option->count() > 0) goal_pose->branch = options.goal_branch;
    }
  } else if (!options.request.empty()) {
    // A MoveIt motion plan request: its start and goals, by joint name
    // (src/model/moveit_request.h).
    const MoveItRequest r = ReadMoveItRequest(options.request);
    const SceneOptions scene_options = RequestSceneOptions(r, options.scene_flags.options());
    scene = Scene::Load(options.scene, scene_options);
    std::vector<std::string> notes = r.notes;
    const Problem p = ProblemFromMoveItRequest(r, *scene, options.scene, &notes);
    for (const std::string& note : notes) std::cerr << "urplan plan: " << note << "\n";
    start =
        options.start.empty() ? p.start : ParseJointList(options.start, options.degrees, "--start");
    if (!goal_pose && !options.goal.empty()) {
      goal = ParseJointList(options.goal, options.degrees, "--goal");
    } else if (!goal_pose) {
      goal = p.goal;
      request.more_goals = p.more_goals;
      if (p.goal_pose) goal_pose = GoalPoseRequest{*p.goal_pose, "nearest"};
    }
    request.problem_path = options.request;
  } else {
    if (options.start.empty())
      throw InputError("--scene needs a start: --start Q (or --request R)");
    if (options.goal.empty() && !goal_pose) {
      throw InputError("--scene needs a goal: --goal Q or --goal-pose P");
    }
    start = ParseJointList(options.start, options.degrees, "--start");
    if (!goal_pose) goal = ParseJointList(options.goal, options.degrees, "--goal");
    scene = Scene::Load(options.scene, options.scene_flags.options());
  }
  if (!goal_pose && options.goal_branch_option->count() > 0) {
    throw InputError("--goal-branch is for a goal pose (--goal-pose, or a problem's goal_pose)");
  }
  request.goal_pose = goal_pose;
  request.planner = options.planner;
  request.options = options.planner_options;
  PlannerOptions& po = request.options;
  options.setting_flags.ApplyTo(options.planner, po);
  po.resolution = DegToRad(options.resolution_deg);
  po.smooth = !options.no_smooth;
  po.keep_trees = options.save_trees;

  const PlanOutcome outcome = Plan(scene, start, goal, request);
  const PlanResult& result = outcome.result;
  const PlannerStats& s = result.stats;
  std::fprintf(stderr,
               "urplan plan: %s %s in %.2f ms (search %.2f, smoothing %.2f, certification %.2f, "
               "timing %.2f ms), %lld checks, %lld distance queries, %lld nodes, "
               "%lld escapes, waypoints %d -> %d, length %.3f -> %.3f rad",
               options.planner.c_str(), ToString(result.status), s.total_ms, s.search.ms,
               s.smoothing.ms, s.certification.ms, s.timing_ms, static_cast<long long>(s.checks),
               static_cast<long long>(s.distance_queries), static_cast<long long>(s.nodes),
               static_cast<long long>(s.escapes), s.raw_waypoints, s.waypoints, s.raw_length,
               s.length);
  if (result.status == PlanStatus::kSolved) {
    std::fprintf(stderr, ", min clearance %.2f mm\n", s.min_clearance * 1000);
  } else {
    std::fprintf(stderr, "\nurplan plan: %s\n", result.message.c_str());
  }
  if (result.status == PlanStatus::kInvalidStart || result.status == PlanStatus::kInvalidGoal) {
    return kExitBadInput;
  }
  if (result.status != PlanStatus::kSolved) return kExitNo;
  WriteTrajectoryFile(outcome.trajectory, options.out, options.csv);
  return kExitOk;
}

}  // namespace

void RegisterPlan(CLI::App& root, Commands& commands) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* app = root.add_subcommand(
      "plan", "Plan a collision-free path; exit 0 solved, 1 no path found, 2 bad input");
  auto* problem =
      app->add_option("--problem", options->problem, "Problem JSON (scene, start, goal)");
  auto* scene = app->add_option("--scene", options->scene, "MJCF scene file");
  auto* request = app->add_option("--request", options->request,
                                  "A MoveIt motion plan request (YAML): its start_state by joint "
                                  "name and its goal_constraints (joint goals, any of several, or "
                                  "a link's pose; with --scene; group_name picks an SRDF group)");
  request->needs(scene);
  auto* start = app->add_option("--start", options->start, "Start: six joint values (see --deg)");
  auto* goal = app->add_option("--goal", options->goal, "Goal: six joint values (see --deg)");
  auto* goal_pose = app->add_option(
      "--goal-pose", options->goal_pose,
      "Goal: a TCP pose p[x,y,z,rx,ry,rz] (metres, rotation vector in radians; see --frame, --mm, "
      "--site) instead of --goal, also over a problem's goal");
  app->add_option("--frame", options->frame,
                  "The frame of --goal-pose: base (the arm's base, as the pendant) or world")
      ->capture_default_str()
      ->needs(goal_pose);
  app->add_flag("--mm", options->mm, "--goal-pose's x, y, z are millimetres")->needs(goal_pose);
  app->add_option("--site", options->site,
                  "The frame --goal-pose places: a site (flange, ...) or BODY:X,Y,Z (default: "
                  "the TCP, --tcp)")
      ->needs(goal_pose);
  options->goal_branch_option =
      app->add_option("--goal-branch", options->goal_branch,
                      "Which inverse-kinematics solution of a pose goal: nearest (the start) or "
                      "any (rrt-connect grows toward all and takes the first reached)")
          ->capture_default_str();
  start->needs(scene);
  problem->excludes(request);
  goal->needs(scene);
  goal->excludes(goal_pose);
  problem->excludes(scene)->excludes(start)->excludes(goal);
  app->add_flag("--deg", options->degrees, "--start and --goal are in degrees");
  options->scene_flags.Add(app);
  PlannerOptions& po = options->planner_options;
  app->add_option("--planner", options->planner, "Planner: " + PlannerHelp())
      ->capture_default_str();
  app->add_option("--seed", po.seed, "Seed of the planner's random choices")->capture_default_str();
  app->add_option("--time-limit", po.time_limit, "Seconds for the whole call")
      ->check(CLI::Range(0.001, kMaxTimeLimit))
      ->capture_default_str();
  app->add_option("--cpu-time-limit", po.cpu_time_limit,
                  "CPU seconds of the planning thread for the whole call, beside --time-limit "
                  "(alone, it turns the wall-clock limit off): the same answer on a busy machine")
      ->check(CLI::Range(0.001, kMaxTimeLimit))
      ->each([&po, app](const std::string&) {
        if (app->get_option("--time-limit")->count() == 0) {
          po.time_limit = std::numeric_limits<double>::infinity();
        }
      });
  app->add_option("--resolution-deg", options->resolution_deg,
                  "Edge resolution: degrees of the fastest-moving joint between checks")
      ->check(CLI::Range(1e-4, 90.0))
      ->capture_default_str();
  app->add_flag("--no-smooth", options->no_smooth, "Keep the path as the search found it");
  // Every planner's settings, as the registry describes them (planners/registry.h).
  options->setting_flags.Add(app);
  app->add_option("--out", options->out, "Trajectory JSON to write")->required();
  app->add_option("--csv", options->csv, "Also write the path as an i x 6 CSV matrix [rad]");
  app->add_flag("--save-tree", options->save_trees,
                "Store the search trees in the trajectory (\"trees\": nodes and parents), for "
                "urplan play --tree");
  app->footer(
      "Examples:\n"
      "  urplan plan --problem mjcf/problems/seed.json --out seed.json --csv seed.csv\n"
      "  urplan plan --problem mjcf/problems/seed.json --planner rrt --seed 7 --out rrt.json\n"
      "  urplan plan --problem mjcf/problems/shelf.json --planner pf --out pf.json\n"
      "  urplan plan --scene mjcf/scenes/seed_workspace.xml --deg \\\n"
      "      --start -150,-80,75,-85,-90,0 --goal -275,-80,75,-85,-90,0 --out t.json\n"
      "  urplan plan --problem mjcf/problems/seed.json --goal-pose 'p[0.2,-0.4,0.3,0,3.14,0]' \\\n"
      "      --goal-branch any --out pose.json\n"
      "  urplan plan --request tests/data/moveit/ur5_cell_request.yaml --scene cell.xml \\\n"
      "      --out cell.json");
  commands.push_back({app, [options] { return RunPlan(*options); }});
}

}  // namespace urplan::cli
