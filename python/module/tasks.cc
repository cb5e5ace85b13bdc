// Tasks (mjcf/tasks/*.json): loading one, planning it on a scene, its result and the result's
// program.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "python/module/bindings.h"
#include "src/app/task.h"
#include "src/core/task_motion.h"
#include "src/io/task_program.h"
#include "src/model/task_file.h"
#include "src/platform/atomic_file.h"

namespace urplan::python {
namespace {

// A task as pickle keeps it: its path and the JSON text it was parsed from, parsed again (a
// relative scene path then resolves from the path's folder, as at Task.load).
py::tuple TaskState(const PyTask& t) { return py::make_tuple(t.spec.path, py::bytes(t.text)); }

PyTask TaskFromState(const py::tuple& state) {
  if (state.size() != 2) throw InputError("a pickled Task must hold 2 fields");
  PyTask t;
  t.text = state[1].cast<std::string>();
  t.spec = ParseTask(t.text, state[0].cast<std::string>());
  return t;
}

// A Python value as JSON: dicts with str keys, lists and tuples, str, bool, int, finite floats,
// None, and numpy arrays and scalars (as tolist() gives them). InputError naming where it is
// ("task['steps'][3]['sleep']").
nlohmann::ordered_json JsonArg(py::handle obj, const std::string& where) {
  py::object value = py::reinterpret_borrow<py::object>(obj);
  if (py::hasattr(value, "dtype") && py::hasattr(value, "tolist")) value = value.attr("tolist")();
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) {
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
    if (overflow != 0) throw InputError(where + " is out of range");
    return x;
  }
  if (py::isinstance<py::float_>(value)) {
    const double x = value.cast<double>();
    if (!std::isfinite(x)) throw InputError(where + " is not a finite number");
    return x;
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto& [key, item] : py::reinterpret_borrow<py::dict>(value)) {
      if (!py::isinstance<py::str>(key)) {
        throw InputError(where + ": the key " + py::repr(key).cast<std::string>() +
                         " is not a str");
      }
      const std::string k = key.cast<std::string>();
      out[k] = JsonArg(item, where + "[" + py::repr(key).cast<std::string>() + "]");
    }
    return out;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    std::size_t i = 0;
    for (py::handle item : value) {
      out.push_back(JsonArg(item, where + "[" + std::to_string(i++) + "]"));
    }
    return out;
  }
  throw ArgumentTypeError(where + " is a " + TypeName(value) +
                          ", which a task file cannot hold (dict, list, str, number, bool, None)");
}

// Task.from_dict: the task a task file with this JSON would be, its relative scene path taken
// from `base` (default: the working folder) instead of the file's folder.
PyTask TaskFromDict(py::handle d, py::handle base) {
  if (!py::isinstance<py::dict>(d)) {
    throw ArgumentTypeError("task must be a dict (a task file's JSON as Python values), got " +
                            TypeName(d));
  }
  nlohmann::ordered_json doc = JsonArg(d, "task");
  if (doc.contains("scene") && doc["scene"].is_string()) {
    const std::filesystem::path scene = doc["scene"].get<std::string>();
    if (scene.is_relative()) {
      const std::filesystem::path folder = base.is_none()
                                               ? std::filesystem::current_path()
                                               : std::filesystem::absolute(FileArg(base, "base"));
      doc["scene"] = (folder / scene).lexically_normal().string();
    }
  }
  PyTask t;
  t.text = doc.dump(2) + "\n";
  t.spec = ParseTask(t.text, "(a task dict)");
  return t;
}

// A task result as pickle keeps it: its scene (as a Scene pickles), the result file's fields
// and every field of its steps (an uncertified result's unplanned steps too, which a result file
// cannot be read back with), whether it was certified and why not, and the figures.
py::tuple MotionStepState(const TaskMotionStep& s) {
  return py::make_tuple(static_cast<int>(s.kind), s.index, PathArray(s.path),
                        py::make_tuple(s.move.a, s.move.v, s.move.t, s.move.r),
                        std::vector<double>(s.target.begin(), s.target.end()), s.a, s.v, s.tool,
                        s.pin, s.value, s.seconds, s.object, s.gripper, s.payload_mass,
                        std::vector<double>(s.payload_cog.data(), s.payload_cog.data() + 3));
}

TaskMotionStep MotionStepFromState(const py::tuple& t) {
  if (t.size() != 15) throw InputError("a pickled task step must hold 15 fields");
  TaskMotionStep s;
  s.kind = static_cast<TaskMotionStep::Kind>(t[0].cast<int>());
  s.index = t[1].cast<int>();
  for (py::handle q : t[2]) s.path.push_back(JointsArg(q, "a pickled task step's path"));
  const py::tuple move = t[3].cast<py::tuple>();
  s.move = {move[0].cast<double>(), move[1].cast<double>(), move[2].cast<double>(),
            move[3].cast<double>()};
  const std::vector<double> target = t[4].cast<std::vector<double>>();
  if (target.size() != s.target.size()) throw InputError("a pickled line target must hold 6");
  std::copy(target.begin(), target.end(), s.target.begin());
  s.a = t[5].cast<double>();
  s.v = t[6].cast<double>();
  s.tool = t[7].cast<bool>();
  s.pin = t[8].cast<int>();
  s.value = t[9].cast<bool>();
  s.seconds = t[10].cast<double>();
  s.object = t[11].cast<std::string>();
  s.gripper = t[12].cast<std::vector<std::string>>();
  s.payload_mass = t[13].cast<double>();
  const std::vector<double> cog = t[14].cast<std::vector<double>>();
  if (cog.size() != 3) throw InputError("a pickled payload's cog must hold 3");
  s.payload_cog = Eigen::Vector3d(cog[0], cog[1], cog[2]);
  return s;
}

py::tuple TaskResultState(const PyTaskResult& r) {
  const TaskResultFile& f = r.file;
  py::list steps;
  for (const TaskMotionStep& s : f.motion.steps) steps.append(MotionStepState(s));
  const py::tuple file = py::make_tuple(
      f.task, f.scene, f.scene_options.tcp, f.scene_options.joint_names, f.scene_options.exclude,
      f.padding, JointsArray(f.motion.start), steps, f.steps_extra.dump(), f.summary.dump());
  return py::make_tuple(SceneState(PyScene(r.scene)), file, r.certified, r.failure,
                        r.figures.dump());
}

PyTaskResult TaskResultFromState(const py::tuple& state) {
  if (state.size() != 5) throw InputError("a pickled TaskResult must hold 5 fields");
  PyTaskResult r;
  r.scene = SceneFromState(state[0].cast<py::tuple>())->scene();
  const py::tuple file = state[1].cast<py::tuple>();
  if (file.size() != 10) throw InputError("a pickled task result file must hold 10 fields");
  TaskResultFile& f = r.file;
  f.task = file[0].cast<std::string>();
  f.scene = file[1].cast<std::string>();
  f.scene_options.tcp = file[2].cast<std::string>();
  f.scene_options.joint_names = file[3].cast<std::vector<std::string>>();
  f.scene_options.exclude = file[4].cast<std::vector<std::pair<std::string, std::string>>>();
  f.padding = file[5].cast<double>();
  f.motion.start = JointsArg(file[6], "a pickled task's start");
  for (py::handle s : file[7]) f.motion.steps.push_back(MotionStepFromState(s.cast<py::tuple>()));
  f.steps_extra = nlohmann::ordered_json::parse(file[8].cast<std::string>());
  f.summary = nlohmann::ordered_json::parse(file[9].cast<std::string>());
  r.certified = state[2].cast<bool>();
  r.failure = state[3].cast<std::string>();
  r.figures = nlohmann::ordered_json::parse(state[4].cast<std::string>());
  return r;
}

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
            const std::string file = FileArg(path, "path");
            t.text = ReadFileBytes(file);
            t.spec = ParseTask(t.text, file);
            return t;
          },
          py::arg("path"),
          "load(path)\n--\n\n"
          "Task.load(path) -> Task; raises InputError naming the step and field.")
      // A value: a pickle or a copy parses the same text again.
      .def(py::pickle([](const PyTask& t) { return TaskState(t); },
                      [](const py::tuple& t) { return TaskFromState(t); }))
      .def("__copy__", [](const PyTask& t) { return t; })
      .def(
          "__deepcopy__", [](const PyTask& t, py::dict) { return t; }, py::arg("memo"))
      .def_static("from_dict", &TaskFromDict, py::arg("d"), py::arg("base") = py::none(),
                  "from_dict(d, base=None)\n--\n\n"
                  "Task.from_dict(d, base=None) -> Task: the task a task file holding the JSON d\n"
                  "(dicts, lists, str, numbers, bools, None; numpy arrays too) would be, as\n"
                  "json.load of that file gives it. A relative 'scene' is taken from the folder\n"
                  "base (default: the working folder), not a file's. Raises InputError naming\n"
                  "the key, the step and the field; its path is '(a task dict)'.")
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
      // A value: a pickle keeps the scene (as a Scene pickles) and every field of the result.
      .def(py::pickle([](const PyTaskResult& r) { return TaskResultState(r); },
                      [](const py::tuple& t) { return TaskResultFromState(t); }))
      .def("__copy__", [](const PyTaskResult& r) { return r; })
      .def(
          "__deepcopy__", [](const PyTaskResult& r, py::dict) { return r; }, py::arg("memo"))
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
