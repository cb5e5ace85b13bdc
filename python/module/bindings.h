// What the files of the Python module urplan._urplan (python/module/; module.cc says what it
// is) share: the argument conversions and the values out (convert.cc), the exception classes the
// areas throw, the Python-side values (scenes, problems, trajectories, tasks) and the functions
// more than one area calls. Each file binds one area (a Bind* function, which module.cc's
// InitModule calls in the order the classes are registered); what one file alone uses stays in
// that file's anonymous namespace.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "src/collision/collision_checker.h"
#include "src/core/path.h"
#include "src/core/pose.h"
#include "src/core/types.h"
#include "src/io/task_program.h"
#include "src/io/trajectory_file.h"
#include "src/kinematics/kinematics.h"
#include "src/model/scene.h"
#include "src/model/task_file.h"

namespace urplan::python {

namespace py = pybind11;

// ---- the areas (module.cc calls them in this order) --------------------------------------------

// errors.cc: the exception classes and their translator.
void BindErrors(py::module_& m);
// scene.cc: CheckResult, Scene, Problem, load_problem.
void BindScene(py::module_& m);
// planning.cc: Trajectory, plan, planner_settings, load_trajectory, plan_many, planners.
void BindPlanning(py::module_& m);
// verify_export.cc: verify, export_urscript, arm_status, send.
void BindVerifyExport(py::module_& m);
// tasks.cc: Task, TaskResult, plan_task.
void BindTasks(py::module_& m);
// render.cc: Renderer, render, encode_png, write_png; have_render.
void BindRender(py::module_& m);
// bench.cc: _BenchSweep, _bench_run (for urplan.distributed).
void BindBench(py::module_& m);

// ---- errors ------------------------------------------------------------------------------------

// An argument of the wrong type: urplan.ArgumentTypeError, a TypeError.
class ArgumentTypeError : public InputError {
 public:
  using InputError::InputError;
};

// Raised as urplan.NotVerified, with the report.
struct NotVerifiedError : std::runtime_error {
  NotVerifiedError(const std::string& message, nlohmann::ordered_json report)
      : std::runtime_error(message), report(std::move(report)) {}
  nlohmann::ordered_json report;
};

// ---- arguments in (convert.cc) -----------------------------------------------------------------

std::string TypeName(py::handle obj);

bool IsSequence(py::handle obj);

// The shape of an array-like as numpy would give it: an ndarray's own, a sequence's lengths
// down its first elements. Throws InputError for something that is neither.
py::tuple ShapeOf(py::handle obj, const std::string& name, const std::string& expected);

std::string ShapeText(const py::tuple& shape);

// Any real Python can make a float of (int, float, numpy scalars, ...), not bools or strings.
double ToDouble(py::handle item, const std::string& where);

// Six joint values in radians from any sequence or ndarray of shape (6,); NaN and infinities are
// refused with the command line's message ("q: value 3 is not a finite number").
JointVector JointsArg(py::handle obj, const std::string& name);

// A finite number (int or float, not bool) for an option.
double NumberArg(py::handle obj, const std::string& name, bool finite = true);

// Within [lo, hi] (or (lo, hi] when lo_open).
double RangeArg(py::handle obj, const std::string& name, double lo, double hi,
                bool lo_open = false);

// Any integer Python can index with (int, numpy integers: operator.index), not bools or floats.
long long IntArg(py::handle obj, const std::string& name, long long lo, long long hi);

// True or False (numpy's bool_ too); not 0, 1 or None.
bool BoolArg(py::handle obj, const std::string& name);

std::string StringArg(py::handle obj, const std::string& name);

std::optional<std::string> OptionalStringArg(py::handle obj, const std::string& name);

// A file name argument: str or os.PathLike.
std::string FileArg(py::handle obj, const std::string& name);

// Keyword options checked against a table: an unknown name is bad input, naming it and the
// known ones.
using OptionSetters = std::vector<std::pair<std::string, std::function<void(py::handle)>>>;

void ApplyOptions(const py::kwargs& kwargs, const OptionSetters& setters, const std::string& what);

// Joint values given in degrees (deg=True) in radians; messages then speak degrees too.
JointVector Radians(JointVector q, bool deg);
Path Radians(Path path, bool deg);

// The configurations of an (N, 6) batch, every value finite; InputError naming the row.
Path BatchArg(py::handle obj, const std::string& name);

// ---- values out (convert.cc) -------------------------------------------------------------------

py::array_t<double> Array(const double* data, std::vector<py::ssize_t> shape);

py::array_t<double> JointsArray(const JointVector& q);

py::array_t<double> PathArray(const Path& path);

// `array` made read-only.
py::array ReadOnly(py::array array);

template <typename Json>
py::object ToPython(const Json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.template get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.template get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.template get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.template get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.template get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& item : j) out.append(ToPython(item));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = ToPython(it.value());
      return out;
    }
    default:
      return py::none();
  }
}

// ---- scenes (scene.cc) -------------------------------------------------------------------------

// A loaded scene and, made on first use, a checker and kinematics for check() and fk(). Those
// run with the GIL held, which is what keeps one checker per scene safe between Python threads.
class PyScene {
 public:
  explicit PyScene(std::shared_ptr<const Scene> scene) : scene_(std::move(scene)) {}

  static std::shared_ptr<PyScene> Load(const std::string& path, const SceneOptions& options) {
    std::shared_ptr<const Scene> scene;
    {
      py::gil_scoped_release release;
      scene = Scene::Load(path, options);
    }
    return std::make_shared<PyScene>(std::move(scene));
  }

  const std::shared_ptr<const Scene>& scene() const { return scene_; }

  CollisionChecker& Checker(double padding) {
    if (!checker_ || checker_->options().padding != padding) {
      CheckerOptions options;
      options.padding = padding;
      checker_ = std::make_unique<CollisionChecker>(scene_, options);
    }
    return *checker_;
  }

  Kinematics& kinematics() {
    if (!kinematics_) kinematics_ = std::make_unique<Kinematics>(scene_);
    return *kinematics_;
  }

  // After a MujocoError their mjData hold what the failed call left: made afresh next time.
  void Discard() {
    checker_.reset();
    kinematics_.reset();
  }

 private:
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<CollisionChecker> checker_;
  std::unique_ptr<Kinematics> kinematics_;
};

// A urplan.Scene argument (any other object is bad input, not pybind11's TypeError).
std::shared_ptr<PyScene> SceneArg(py::handle obj, const std::string& name = "scene");

// A scene as pickle keeps it: its file and the options that load it again (the TCP's name, the
// arm's joints, the user's exclusions).
py::tuple SceneState(const PyScene& s);

std::shared_ptr<PyScene> SceneFromState(const py::tuple& state);

// A pose target from a pose ("p[x, y, z, rx, ry, rz]" or six numbers), its frame ('base' or
// 'world'), mm and site.
PoseTarget PoseTargetArg(py::handle pose, py::handle frame, py::handle mm, py::handle site,
                         const std::string& name);

// ---- problems (scene.cc) -----------------------------------------------------------------------

struct PyProblem {
  std::string path;
  std::shared_ptr<PyScene> scene;
  JointVector start = JointVector::Zero();
  JointVector goal = JointVector::Zero();
  std::optional<PoseTarget> goal_pose;
  std::string goal_branch = "nearest";
  bool degrees = false;
};

// ---- trajectories (planning.cc) ----------------------------------------------------------------

// A trajectory file (src/io/trajectory_file.h: the one reader and writer of its fields) and the
// scene it is for; planned ones also keep how the call went.
struct PyTrajectory {
  std::shared_ptr<PyScene> scene;
  TrajectoryFile file;
  std::string status;   // the planner's status (the file's stats.status when loaded)
  std::string message;  // why planning failed
  double plan_ms = 0.0, total_ms = 0.0;
  // positions, time_from_start and raw_path, made once and read-only (the trajectory is a value:
  // a write would be lost). Copies share them. Touched with the GIL held only.
  mutable py::object positions_cache, times_cache, raw_cache;
};

// A Trajectory argument, or a trajectory file's path (read for this scene).
PyTrajectory TrajectoryArg(py::handle obj, const std::shared_ptr<PyScene>& py_scene);

// ---- tasks (tasks.cc) --------------------------------------------------------------------------

struct PyTask {
  TaskSpec spec;
  std::string text;  // the JSON it was parsed from (a pickle parses it again)
};

struct PyTaskResult {
  std::shared_ptr<const Scene> scene;
  TaskResultFile file;
  bool certified = false;
  std::string failure;
  nlohmann::ordered_json figures;  // per step: plan_ms, certify_ms
};

// export_urscript(task_result, **options): the certified task's program.
std::string ExportTaskArg(const PyTaskResult& r, const py::kwargs& kwargs);

}  // namespace urplan::python
