// urplan task: plan, export and verify tasks (src/app/task.h; the file format in
// src/model/task_file.h and the README's "Tasks" section).
#include <iostream>

#include "cli/cli.h"
#include "src/app/task.h"
#include "src/io/task_program.h"
#include "src/model/task_file.h"
#include "src/platform/atomic_file.h"

namespace urplan::cli {
namespace {

struct TaskCliOptions {
  std::string task, scene, out, planner, input, name = "urplan_task";
  std::uint64_t seed = 1;
  bool seed_given = false;
  double padding = 0.001;
  bool padding_given = false;
  double start_tolerance = kDefaultStartTolerance;
};

int RunTaskPlan(const TaskCliOptions& o) {
  const TaskSpec task = LoadTask(o.task);
  const auto scene = Scene::Load(o.scene.empty() ? task.scene_path : o.scene, task.scene_options);
  TaskPlanOptions options;
  options.planner.seed = o.seed_given ? o.seed : task.seed;
  options.planner_name = o.planner;
  options.padding_given = o.padding_given;
  options.planner.padding = o.padding;
  const TaskPlan plan = PlanTask(task, scene, options);
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < plan.reports.size(); ++i) {
    const TaskStepReport& r = plan.reports[i];
    nlohmann::ordered_json j = {{"index", r.index},
                                {"kind", TaskStepKindName(r.kind)},
                                {"plan_ms", r.plan_ms},
                                {"certify_ms", r.certify_ms}};
    if (i < plan.certificate.steps.size()) {
      const TaskStepCertificate& c = plan.certificate.steps[i];
      j["certified"] = c.certified;
      j["carried"] = c.carried;
      j["min_clearance_mm"] = c.min_clearance * 1e3;
      if (r.kind == TaskMotionStep::Kind::kLine) {
        j["pieces"] = static_cast<int>(c.line.s.size()) - 1;
        j["max_distance_deviation_mm"] = c.line.max_distance_deviation * 1e3;
      }
    }
    steps.push_back(j);
  }
  nlohmann::ordered_json doc = {{"task", task.path}, {"certified", plan.ok}};
  if (!plan.ok) doc["failure"] = plan.failure;
  doc["steps"] = steps;
  doc["total_ms"] = plan.total_ms;
  doc["certify_ms"] = plan.certificate.certify_ms;
  if (!plan.ok) {
    PrintJson(doc);
    std::cerr << "urplan task plan: " << plan.failure << "\n"
              << "urplan task plan: not certified; nothing written" << (o.out.empty() ? "" : " to " + o.out)
              << "\n";
    return kExitNo;
  }
  if (!o.out.empty()) {
    WriteFileAtomically(o.out, TaskResultJson(TaskResultOf(task, *scene, plan)).dump(2) + "\n");
    doc["out"] = o.out;
  }
  PrintJson(doc);
  return kExitOk;
}

int RunTaskExport(const TaskCliOptions& o) {
  if (!IsValidProgramName(o.name)) {
    throw InputError("--name '" + o.name + "' must be [A-Za-z_][A-Za-z0-9_]* of at most 31 characters");
  }
  const TaskResultFile result = ReadTaskResult(o.input);
  const auto scene = Scene::Load(o.scene.empty() ? result.scene : o.scene, result.scene_options);
  const ExportedTask exported = ExportTask(scene, result, o.name, o.start_tolerance);
  if (exported.text.empty()) {
    std::cerr << "urplan task export: " << exported.refusal << "\n"
              << "urplan task export: not verified; nothing written to " << o.out << "\n";
    return kExitNo;
  }
  WriteFileAtomically(o.out, exported.text);
  PrintJson({{"program", o.out},
             {"verified", true},
             {"steps", result.motion.steps.size()},
             {"certify_ms", exported.verification.certificate.certify_ms},
             {"start_tolerance_rad", o.start_tolerance}});
  return kExitOk;
}

int RunTaskVerify(const TaskCliOptions& o) {
  const std::string text = ReadFileBytes(o.input);
  TaskMotion motion;
  std::string scene_path = o.scene;
  SceneOptions scene_options;
  double padding = o.padding, tolerance = 0.0;
  const bool result_file = LooksLikeTaskResult(text);
  if (result_file) {
    const TaskResultFile result = ParseTaskResult(text, o.input);
    motion = result.motion;
    if (scene_path.empty()) scene_path = result.scene;
    scene_options = result.scene_options;
    if (!o.padding_given) padding = result.padding;
  } else {
    if (scene_path.empty()) throw InputError("--scene is required to verify a program");
    motion = TaskMotionOf(ParseUrScript(text, o.input), o.input, &tolerance);
  }
  const auto scene = Scene::Load(scene_path, scene_options);
  const TaskVerification v = VerifyTask(scene, motion, padding, tolerance);
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (const TaskStepCertificate& c : v.certificate.steps) {
    steps.push_back({{"certified", c.certified},
                     {"carried", c.carried},
                     {"min_clearance_mm", c.min_clearance * 1e3},
                     {"checks", c.checks},
                     {"certify_ms", c.certify_ms}});
  }
  nlohmann::ordered_json doc = {{"input", o.input},
                                {"kind", result_file ? "task result" : "task program"},
                                {"verified", v.verified()},
                                {"padding_m", padding},
                                {"start_guard_certified", v.guard_certified},
                                {"motion_steps", steps},
                                {"certify_ms", v.certificate.certify_ms}};
  if (!v.verified()) {
    doc["refusal"] = v.refusal;
    std::cerr << "urplan task verify: " << v.refusal << "\n";
  }
  PrintJson(doc);
  return v.verified() ? kExitOk : kExitNo;
}

}  // namespace

void RegisterTask(CLI::App& root, Commands& commands) {
  CLI::App* task = root.add_subcommand(
      "task", "Tasks: moves, straight lines, gripper I/O and carried parts, certified end to end");
  task->require_subcommand(1);
  auto o = std::make_shared<TaskCliOptions>();

  CLI::App* plan = task->add_subcommand(
      "plan", "Plan every move, build every line and certify the whole task (parts attached)");
  plan->add_option("task", o->task, "Task JSON (mjcf/tasks/pick_place.json)")->required();
  plan->add_option("--scene", o->scene, "MJCF scene file (default: the task's)");
  plan->add_option("--out", o->out, "Task result JSON to write (only when certified)");
  plan->add_option("--planner", o->planner, "Planner for moves that name none (default: the task's)");
  plan->add_option("--seed", o->seed, "Planner seed (default: the task's)")
      ->each([o](const std::string&) { o->seed_given = true; });
  plan->add_option("--padding", o->padding, "Clearance every configuration keeps [m] (default: the task's)")
      ->check(CLI::Range(0.0, 0.1))
      ->each([o](const std::string&) { o->padding_given = true; });
  plan->footer(
      "Example:\n"
      "  urplan task plan mjcf/tasks/pick_place.json --out out/pick_place.json\n"
      "Exit 0 certified, 1 a step cannot be planned or certified (named; nothing written), 2 bad input.");
  commands.push_back({plan, [o] { return RunTaskPlan(*o); }});

  CLI::App* exp = task->add_subcommand(
      "export", "Re-certify a task result and write it as one URScript program (movej, movel, I/O)");
  exp->add_option("result", o->input, "Task result JSON (from urplan task plan)")->required();
  exp->add_option("--out", o->out, "URScript file to write")->required();
  exp->add_option("--scene", o->scene, "MJCF scene file (default: the result's)");
  exp->add_option("--name", o->name, "Program name (def NAME():)")->capture_default_str();
  exp->add_option("--start-tolerance", o->start_tolerance,
                  "Start guard: the program halts unless every joint is within this many rad of "
                  "the start (the box is certified)")
      ->check(CLI::Range(1e-9, kMaxStartTolerance))
      ->capture_default_str();
  exp->footer(
      "Example:\n"
      "  urplan task export out/pick_place.json --out out/pick_place.script");
  commands.push_back({exp, [o] { return RunTaskExport(*o); }});

  CLI::App* ver = task->add_subcommand(
      "verify", "Re-certify a task result or task program from scratch, parts attached; exit 0/1");
  ver->add_option("input", o->input, "Task result JSON or task program (.script)")->required();
  ver->add_option("--scene", o->scene, "MJCF scene file (a program needs it; default: the result's)");
  ver->add_option("--padding", o->padding, "Clearance to certify [m] (default: the result's, or 0.001)")
      ->check(CLI::Range(0.0, 0.1))
      ->each([o](const std::string&) { o->padding_given = true; });
  ver->footer(
      "Examples:\n"
      "  urplan task verify out/pick_place.json\n"
      "  urplan task verify out/pick_place.script --scene mjcf/scenes/pick_place.xml");
  commands.push_back({ver, [o] { return RunTaskVerify(*o); }});
}

}  // namespace urplan::cli
