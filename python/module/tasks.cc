// Tasks (mjcf/tasks/*.json): loading one, planning it on a scene, its result and the result's
// program.
#include <limits>
#include <memory>
#include <string>

#include "python/module/bindings.h"
#include "src/app/task.h"
#include "src/platform/atomic_file.h"

namespace urplan::python {
namespace {

PyTaskResult PlanTaskArg(py::handle scene_arg, py::handle task_arg, py::handle seed,
                         py::handle planner) {
  const std::shared_ptr<PyScene> py_scene = SceneArg(scene_arg);
  if (!py::isinstance<PyTask>(task_arg)) {
    throw ArgumentTypeError("task must be a urplan.Task (Task.load(path)), got " +
                            TypeName(task_arg));
  }
  const TaskSpec& spec = task_arg.cast<const PyTask&>().spec;
  TaskPlanOptions options;
  options.planner.seed = seed.is_none()
                             ? spec.seed
                             : static_cast<std::uint64_t>(
                                   IntArg(seed, "seed", 0, std::numeric_limits<long long>::max()));
  if (!planner.is_none()) options.planner_name = StringArg(planner, "planner");
  PyTaskResult out;
  out.scene = py_scene->scene();
  TaskPlan plan;
  {
    py::gil_scoped_release release;
    plan = PlanTask(spec, out.scene, options);
  }
  out.certified = plan.ok;
  out.failure = plan.failure;
  out.file = TaskResultOf(spec, *out.scene, plan);
  out.figures = nlohmann::ordered_json::array();
  for (const TaskStepReport& r : plan.reports) {
    out.figures.push_back({{"index", r.index},
                           {"kind", TaskStepKindName(r.kind)},
                           {"plan_ms", r.plan_ms},
                           {"certify_ms", r.certify_ms}});
  }
  return out;
}

}  // namespace

std::string ExportTaskArg(const PyTaskResult& r, const py::kwargs& kwargs) {
  std::string name = "urplan_task";
  double tolerance = kDefaultStartTolerance;
  OptionSetters setters = {{"name", [&](py::handle x) { name = StringArg(x, "name"); }},
                           {"start_tolerance", [&](py::handle x) {
                              tolerance = RangeArg(x, "start_tolerance", 1e-9, kMaxStartTolerance);
                            }}};
  ApplyOptions(kwargs, setters, "task export option");
  if (!IsValidProgramName(name)) {
    throw InputError("name '" + name + "' must be [A-Za-z_][A-Za-z0-9_]* of at most 31 characters");
  }
  if (!r.certified)
    throw InputError("the task was not certified (" + r.failure + "): nothing to export");
  ExportedTask exported;
  {
    py::gil_scoped_release release;
    exported = ExportTask(r.scene, r.file, name, tolerance);
  }
  if (exported.text.empty()) throw NotVerifiedError("not verified: " + exported.refusal, {});
  return exported.text;
}

void BindTasks(py::module_& m) {
  py::class_<PyTask>(
      m, "Task",
      "A task file (mjcf/tasks/*.json): moves, straight lines, I/O, sleeps, attached "
      "parts. Task.load(path).")
      .def_static(
          "load",
          [](py::handle path) {
            PyTask t;
            t.spec = LoadTask(FileArg(path, "path"));
            return t;
          },
          py::arg("path"),
          "load(path)\n--\n\n"
          "Task.load(path) -> Task; raises InputError naming the step and field.")
      .def_property_readonly("path", [](const PyTask& t) { return t.spec.path; })
      .def_property_readonly(
          "scene", [](const PyTask& t) { return t.spec.scene_path; },
          "The scene file the task names (resolved from the task's folder).")
      .def_property_readonly(
          "start", [](const PyTask& t) { return JointsArray(t.spec.start); },
          "Start configuration [rad], ndarray (6,).")
      .def_property_readonly(
          "steps",
          [](const PyTask& t) {
            py::list out;
            for (const TaskSpecStep& s : t.spec.steps)
              out.append(py::str(TaskStepKindName(s.kind)));
            return out;
          },
          "Each step's kind: 'move', 'line', 'io', 'sleep', 'attach', 'detach'.")
      .def("__repr__", [](const PyTask& t) {
        return "Task(" + py::repr(py::str(t.spec.path)).cast<std::string>() + ")";
      });

  py::class_<PyTaskResult>(m, "TaskResult",
                           "A planned task: every step's motion and what it certified "
                           "(plan_task). Export it with export_urscript(result).")
      .def_readonly("certified", &PyTaskResult::certified)
      .def_readonly("failure", &PyTaskResult::failure,
                    "Why not certified, naming the step ('' when certified).")
      .def_property_readonly(
          "steps", [](const PyTaskResult& r) { return ToPython(TaskResultJson(r.file)["steps"]); },
          "Per step a dict: 'index', 'kind' and its motion ('path' of a move [rad], 'target' of a\n"
          "line [m, rad], 'a', 'v'; 'tool'/'digital', 'value'; 'seconds'; 'object', 'gripper'),\n"
          "and for a move or line its 'certificate' ('carried', 'min_clearance', for lines\n"
          "'pieces', 'max_deviation_rad', 'max_distance_deviation_m', 'end').")
      .def_property_readonly(
          "figures", [](const PyTaskResult& r) { return ToPython(r.figures); },
          "Per motion step: 'plan_ms' and 'certify_ms' (wall times).")
      .def(
          "to_json", [](const PyTaskResult& r) { return TaskResultJson(r.file).dump(2) + "\n"; },
          "to_json(self)\n--\n\n"
          "The result file's text, as `urplan task plan --out` writes it.")
      .def(
          "save",
          [](const PyTaskResult& r, py::handle path) {
            if (!r.certified) throw InputError("the task was not certified (" + r.failure + ")");
            WriteFileAtomically(FileArg(path, "path"), TaskResultJson(r.file).dump(2) + "\n");
          },
          py::arg("path"),
          "save(self, path)\n--\n\n"
          "Writes the result file (certified results only).")
      .def("__repr__", [](const PyTaskResult& r) {
        return std::string("TaskResult(certified=") + (r.certified ? "True" : "False") +
               ", steps=" + std::to_string(r.file.motion.steps.size()) + ")";
      });

  m.def("plan_task", &PlanTaskArg, py::arg("scene"), py::arg("task"), py::arg("seed") = py::none(),
        py::arg("planner") = py::none(),
        "plan_task(scene, task, seed=None, planner=None)\n--\n\n"
        "plan_task(scene, task, seed=None, planner=None) -> TaskResult: every move planned on the\n"
        "scene as the task has changed it (parts carried), every line built and certified\n"
        "continuously, as `urplan task plan`. A step that cannot be planned or certified gives a\n"
        "result with certified False and the failure; bad task files raise InputError.");
}

}  // namespace urplan::python
