// Trajectories (made, loaded, planned; pickled, sampled, saved), planning one problem or many on
// C++ threads, and Ctrl-C while they plan (SignalWatch).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "planners/planner.h"
#include "planners/registry.h"
#include "planners/settings.h"
#include "python/module/bindings.h"
#include "src/app/plan.h"
#include "src/core/timing.h"
#include "src/model/problem.h"
#include "src/platform/atomic_file.h"

namespace urplan::python {
namespace {

// The cached read-only array, made by `make` the first time.
template <typename Make>
py::object Cached(py::object& cache, Make make) {
  if (!cache) cache = ReadOnly(make());
  return cache;
}

std::string RecordedStatus(const TrajectoryFile& file) {
  if (file.stats.is_object() && file.stats.contains("status") && file.stats["status"].is_string()) {
    return file.stats["status"].get<std::string>();
  }
  return "unknown";
}

// The trajectory must be for this scene's arm: the same joints, as when a file is read.
void RequireSameArm(const TrajectoryFile& file, const Scene& scene) {
  RequireArmJoints(file.joint_names, scene, "the trajectory's joint_names");
}

// Waypoints from an array-like of shape (N, 6), N >= 1.
Path WaypointsArg(py::handle obj, const std::string& name) {
  const py::tuple shape = ShapeOf(obj, name, "(N, 6)");
  if (shape.size() != 2 || shape[1].cast<py::ssize_t>() != kArmJoints ||
      shape[0].cast<py::ssize_t>() < 1) {
    throw InputError(name + " must have shape (N, 6) with N >= 1, got " + ShapeText(shape));
  }
  const py::ssize_t n = shape[0].cast<py::ssize_t>();
  if (static_cast<std::size_t>(n) > kMaxTrajectoryPoints) {
    throw InputError(name + ": " + std::to_string(n) + " points, more than the " +
                     std::to_string(kMaxTrajectoryPoints) + " urplan takes in one trajectory");
  }
  Path path;
  const py::sequence rows = py::reinterpret_borrow<py::sequence>(obj);
  for (py::ssize_t i = 0; i < n; ++i) {
    path.push_back(JointsArg(rows[i], name + "[" + std::to_string(i) + "]"));
  }
  return path;
}

PyTrajectory LoadTrajectoryArg(const std::string& path, std::shared_ptr<PyScene> py_scene) {
  if (!py_scene) {
    // The scene the trajectory records: the problem file it was planned for (its TCP and
    // joints), else the scene file. Paths are as recorded: relative ones are tried from the
    // working folder, then from the trajectory's folder.
    nlohmann::json doc = nlohmann::json::parse(ReadFileBytes(path), nullptr, false);
    const nlohmann::json* problem =
        doc.is_object() && doc.contains("problem") && doc["problem"].is_object() ? &doc["problem"]
                                                                                 : nullptr;
    auto recorded = [&](const char* key) -> std::string {
      if (!problem || !problem->contains(key) || !(*problem)[key].is_string()) return "";
      const std::filesystem::path p = (*problem)[key].get<std::string>();
      if (p.is_absolute() || std::filesystem::exists(p)) return p.string();
      const std::filesystem::path beside = std::filesystem::path(path).parent_path() / p;
      return std::filesystem::exists(beside) ? beside.string() : p.string();
    };
    if (const std::string p = recorded("problem"); !p.empty()) {
      py_scene = std::make_shared<PyScene>(LoadProblemScene(p).scene);
    } else if (const std::string s = recorded("scene"); !s.empty()) {
      py_scene = PyScene::Load(s, {});
    } else {
      throw InputError(path +
                       " records no scene (field 'problem'); give the scene: "
                       "load_trajectory(path, scene)");
    }
  }
  PyTrajectory t;
  t.scene = py_scene;
  t.file = ReadTrajectoryFile(path, *py_scene->scene());
  t.status = RecordedStatus(t.file);
  return t;
}

}  // namespace

// A Trajectory argument, or a trajectory file's path (read for this scene).
PyTrajectory TrajectoryArg(py::handle obj, const std::shared_ptr<PyScene>& py_scene) {
  if (py::isinstance<PyTrajectory>(obj)) {
    const PyTrajectory& t = obj.cast<const PyTrajectory&>();
    RequireSameArm(t.file, *py_scene->scene());
    if (t.file.path.empty()) {
      throw InputError("the trajectory has no points (planning: " + t.status + ")");
    }
    return t;
  }
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
    return LoadTrajectoryArg(FileArg(obj, "trajectory"), py_scene);
  }
  throw InputError("trajectory must be a Trajectory or a trajectory file's path, got " +
                   TypeName(obj));
}

namespace {

// ---- planning ----------------------------------------------------------------------------------

// The planner's keywords: its settings in the registry (planners/registry.h: the ranges the
// command line's flags check too), and the two switches, smooth and keep_trees.
void ApplyPlannerOptions(const std::string& planner, const py::kwargs& kwargs,
                         PlannerOptions* options) {
  struct Keys : SettingsVisitor {
    std::vector<std::string> names, integers;
    void Real(const SettingInfo& info, double&) override { names.push_back(info.key); }
    void Integer(const SettingInfo& info, int&) override {
      names.push_back(info.key);
      integers.push_back(info.key);
    }
    void Integer64(const SettingInfo& info, std::int64_t&) override {
      names.push_back(info.key);
      integers.push_back(info.key);
    }
  } keys;
  PlannerOptions scratch;
  DescribePlannerSettings(planner, scratch, keys);  // an unknown planner: the list of planners
  keys.names.push_back("smooth");
  keys.names.push_back("keep_trees");
  for (const auto& [key_obj, value] : kwargs) {
    const std::string key = py::str(key_obj);
    if (key == "smooth") {
      options->smooth = BoolArg(value, key);
    } else if (key == "keep_trees") {
      options->keep_trees = BoolArg(value, key);
    } else if (std::find(keys.names.begin(), keys.names.end(), key) != keys.names.end()) {
      // A count takes an integer (numpy's too), not 500.0; the range is the registry's.
      const bool integer =
          std::find(keys.integers.begin(), keys.integers.end(), key) != keys.integers.end();
      const double x =
          integer ? static_cast<double>(IntArg(value, key, std::numeric_limits<long long>::min(),
                                               std::numeric_limits<long long>::max()))
                  : NumberArg(value, key, /*finite=*/false);
      SetPlannerSetting(planner, *options, key, x);
    } else {
      throw InputError("planner '" + planner + "' has no setting '" + key +
                       "'; its settings are: " + JoinNames(keys.names));
    }
  }
}

// Ctrl-C while planning in the main thread: the search polls options.stop (with the GIL
// released); every 100 ms it takes the GIL for Python's signal handlers, and a
// KeyboardInterrupt stops the search, to be raised when the call returns. Other threads get no
// signals, so they do not poll (taking the GIL would slow them beside busy Python threads).
class SignalWatch {
 public:
  explicit SignalWatch(PlannerOptions* options) {
    const py::module_ threading = py::module_::import("threading");
    if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) return;
    options->stop = options->stop || StopCondition::When([this] { return Poll(); });
  }
  // Raises the KeyboardInterrupt (or whatever a handler raised); call with the GIL held.
  void RaiseIfInterrupted() {
    if (error_) throw *error_;
  }

 private:
  bool Poll() {
    if (error_) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return false;
    next_ = now + std::chrono::milliseconds(100);
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return false;
    error_.emplace();  // fetches the exception the handler raised
    return true;
  }
  std::chrono::steady_clock::time_point next_ = std::chrono::steady_clock::now();
  std::optional<py::error_already_set> error_;
};

// The planner, seed, time limit and settings of plan() and plan_many().
void PlannerRequestArg(py::handle planner_arg, py::handle seed, py::handle time_limit,
                       const py::kwargs& settings, PlanRequest* request) {
  request->planner = StringArg(planner_arg, "planner");
  PlannerOptions& options = request->options;
  options.seed =
      static_cast<std::uint64_t>(IntArg(seed, "seed", 0, std::numeric_limits<long long>::max()));
  options.time_limit = RangeArg(time_limit, "time_limit", 0.001, 86400.0);
  ApplyPlannerOptions(request->planner, settings, &options);
}

// The Trajectory of a plan (not an invalid start or goal, which the callers refuse).
PyTrajectory TrajectoryOf(const std::shared_ptr<PyScene>& py_scene, PlanOutcome outcome,
                          const PlanRequest& request) {
  const PlanResult& result = outcome.result;
  PyTrajectory t;
  t.scene = py_scene;
  t.file = std::move(outcome.trajectory);
  t.status = ToString(result.status);
  t.message = result.message;
  t.plan_ms = result.stats.plan_ms;
  t.total_ms = result.stats.total_ms;
  // A failed plan's file records nothing; its figures and settings are still worth seeing.
  if (t.file.stats.is_null()) t.file.stats = ToJson(result);
  if (t.file.planner.is_null()) t.file.planner = PlannerJson(request.planner, request.options);
  return t;
}

PyTrajectory PlanArg(py::handle scene_arg, py::handle start_arg, py::handle goal_arg,
                     py::handle planner_arg, py::handle seed, py::handle time_limit,
                     const py::kwargs& kwargs) {
  const std::shared_ptr<PyScene> py_scene = SceneArg(scene_arg);
  const bool deg = kwargs.contains("deg") && BoolArg(kwargs["deg"], "deg");
  const JointVector start = Radians(JointsArg(start_arg, "start"), deg);
  const Scene& scene = *py_scene->scene();
  scene.RequireWithinLimits(start, "start", deg);
  PlanRequest request;
  // The goal pose's keywords and deg are not planner settings.
  py::kwargs settings;
  py::object goal_frame = py::str("base"), goal_mm = py::bool_(false), goal_site = py::none();
  std::string goal_branch = "nearest";
  for (const auto& [key_obj, value] : kwargs) {
    const std::string key = py::str(key_obj);
    if (key == "goal_frame") {
      goal_frame = py::reinterpret_borrow<py::object>(value);
    } else if (key == "goal_mm") {
      goal_mm = py::reinterpret_borrow<py::object>(value);
    } else if (key == "goal_site") {
      goal_site = py::reinterpret_borrow<py::object>(value);
    } else if (key == "goal_branch") {
      goal_branch = StringArg(value, "goal_branch");
      if (goal_branch != "nearest" && goal_branch != "any") {
        throw InputError("goal_branch '" + goal_branch + "': give 'nearest' or 'any'");
      }
    } else if (key != "deg") {
      settings[key_obj] = value;
    }
  }
  JointVector goal = JointVector::Zero();
  // A str is a pose ("p[...]"); a dict is a problem's goal_pose; a sequence of six is joints.
  // goal_frame/goal_mm/goal_site describe a pose: with six numbers they are refused, not taken to
  // turn joint values into a pose.
  const bool pose_keywords =
      kwargs.contains("goal_frame") || kwargs.contains("goal_mm") || kwargs.contains("goal_site");
  if (pose_keywords && !py::isinstance<py::str>(goal_arg) && !py::isinstance<py::dict>(goal_arg)) {
    throw InputError(
        "goal: six numbers are joint values, and goal_frame, goal_mm and goal_site describe a "
        "pose; give the pose as \"p[x, y, z, rx, ry, rz]\" or {'pose': [...]}, or drop them");
  }
  if (py::isinstance<py::dict>(goal_arg)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(goal_arg);
    for (const auto& [k, v] : d) {
      const std::string key = py::str(k);
      if (key == "frame")
        goal_frame = py::reinterpret_borrow<py::object>(v);
      else if (key == "mm")
        goal_mm = py::reinterpret_borrow<py::object>(v);
      else if (key == "site")
        goal_site = py::reinterpret_borrow<py::object>(v);
      else if (key == "branch" && !kwargs.contains("goal_branch"))
        goal_branch = StringArg(v, "branch");
      else if (key != "pose" && key != "branch") {
        throw InputError("goal: unknown key '" + key + "' (known: pose, frame, mm, site, branch)");
      }
    }
    if (!d.contains("pose")) throw InputError("goal: a dict needs 'pose'");
    request.goal_pose = GoalPoseRequest{
        PoseTargetArg(d["pose"], goal_frame, goal_mm, goal_site, "goal"), goal_branch};
  } else if (py::isinstance<py::str>(goal_arg)) {
    request.goal_pose = GoalPoseRequest{
        PoseTargetArg(goal_arg, goal_frame, goal_mm, goal_site, "goal"), goal_branch};
  } else {
    goal = Radians(JointsArg(goal_arg, "goal"), deg);
    if (kwargs.contains("goal_branch")) {
      throw InputError("goal_branch is for a goal pose; goal is joint values");
    }
    scene.RequireWithinLimits(goal, "goal", deg);
  }
  PlannerRequestArg(planner_arg, seed, time_limit, settings, &request);
  if (request.goal_pose && request.goal_pose->branch == "any" &&
      !MakeSearchAlgorithm(request.planner)->MultipleGoals()) {
    throw InputError("goal_branch='any': planner '" + request.planner +
                     "' plans to one goal; use planner='rrt-connect', or goal_branch='nearest'");
  }
  SignalWatch signals(&request.options);

  PlanOutcome outcome;
  {
    py::gil_scoped_release release;
    outcome = Plan(py_scene->scene(), start, goal, request);
  }
  signals.RaiseIfInterrupted();
  const PlanResult& result = outcome.result;
  if (result.status == PlanStatus::kInvalidStart || result.status == PlanStatus::kInvalidGoal) {
    throw InputError(result.message);
  }
  return TrajectoryOf(py_scene, std::move(outcome), request);
}

// plan_many: every (start, goal) pair with the same planner and options, on `threads` C++
// threads with the GIL released; the trajectories in order, each as plan() gives it.
// plan_many: one result per row, each with its own status; rows plan with seeds[i] (default
// seed + i); a progress callback and Ctrl-C are served on the calling thread every 0.1 s while
// `threads` C++ threads plan with the GIL released, and an interrupt stops the plans at their
// next poll and returns what finished.
py::list PlanManyArg(py::handle scene_arg, py::handle starts_arg, py::handle goals_arg,
                     py::handle planner_arg, py::handle seed, py::handle time_limit,
                     py::handle threads_arg, py::handle seeds_arg, py::handle progress,
                     const py::kwargs& kwargs) {
  const std::shared_ptr<PyScene> py_scene = SceneArg(scene_arg);
  const bool deg = kwargs.contains("deg") && BoolArg(kwargs["deg"], "deg");
  const Path starts = Radians(BatchArg(starts_arg, "starts"), deg);
  const Path goals = Radians(BatchArg(goals_arg, "goals"), deg);
  if (starts.size() != goals.size()) {
    throw InputError("starts and goals must have as many rows: " + std::to_string(starts.size()) +
                     " and " + std::to_string(goals.size()));
  }
  const std::size_t n = starts.size();
  const int threads = static_cast<int>(IntArg(threads_arg, "threads", 1, 256));
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) {
    throw ArgumentTypeError("progress must be a callable progress(done, total), or None");
  }
  PlanRequest request;
  py::kwargs settings;
  for (const auto& [key, value] : kwargs) {
    if (py::str(key).cast<std::string>() != "deg") settings[key] = value;
  }
  PlannerRequestArg(planner_arg, seed, time_limit, settings, &request);
  std::vector<std::uint64_t> seeds(n);
  if (seeds_arg.is_none()) {
    for (std::size_t i = 0; i < n; ++i) seeds[i] = request.options.seed + i;
  } else {
    if (!py::isinstance<py::sequence>(seeds_arg) || py::isinstance<py::str>(seeds_arg)) {
      throw ArgumentTypeError("seeds must be a sequence of one seed per row, or None");
    }
    const py::sequence list = py::reinterpret_borrow<py::sequence>(seeds_arg);
    if (static_cast<std::size_t>(py::len(list)) != n) {
      throw InputError("seeds must have one seed per row: " + std::to_string(py::len(list)) +
                       " for " + std::to_string(n) + " rows");
    }
    for (std::size_t i = 0; i < n; ++i) {
      seeds[i] = static_cast<std::uint64_t>(IntArg(list[i], "seeds[" + std::to_string(i) + "]", 0,
                                                   std::numeric_limits<long long>::max()));
    }
  }
  // A row outside the limits is that row's status, not the batch's exception.
  std::vector<std::string> refused(n);
  std::vector<PlanStatus> refused_status(n, PlanStatus::kInvalidStart);
  for (std::size_t i = 0; i < n; ++i) {
    try {
      py_scene->scene()->RequireWithinLimits(starts[i], "starts[" + std::to_string(i) + "]", deg);
    } catch (const InputError& e) {
      refused[i] = e.what();
      continue;
    }
    try {
      py_scene->scene()->RequireWithinLimits(goals[i], "goals[" + std::to_string(i) + "]", deg);
    } catch (const InputError& e) {
      refused[i] = e.what();
      refused_status[i] = PlanStatus::kInvalidGoal;
    }
  }
  std::vector<PlanOutcome> outcomes(n);
  std::vector<std::string> errors(n);
  std::vector<char> ran(n, 0);
  std::atomic<bool> interrupted{false};
  std::atomic<std::size_t> next{0}, done{0};
  std::optional<py::error_already_set> pending;  // raised once the threads have stopped
  request.options.stop = request.options.stop || StopCondition::When([&interrupted] {
                           return interrupted.load(std::memory_order_relaxed);
                         });
  {
    py::gil_scoped_release release;
    auto work = [&] {
      for (std::size_t i = next++; i < n; i = next++) {
        if (interrupted) break;
        if (refused[i].empty()) {
          PlanRequest row = request;
          row.options.seed = seeds[i];
          try {
            outcomes[i] = Plan(py_scene->scene(), starts[i], goals[i], row);
          } catch (const std::exception& e) {
            errors[i] = e.what();
          }
          ran[i] = 1;
        }
        ++done;
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < std::min<int>(threads, static_cast<int>(std::max<std::size_t>(n, 1)));
         ++t) {
      pool.emplace_back(work);
    }
    // The calling thread serves the progress callback and Ctrl-C until every row is done; an
    // interrupt lets no row start and stops the running ones at their next poll.
    std::size_t reported = static_cast<std::size_t>(-1);
    while (done < n) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      py::gil_scoped_acquire acquire;
      try {
        if (PyErr_CheckSignals() != 0) {
          if (!PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) throw py::error_already_set();
          PyErr_Clear();
          interrupted = true;
          next = n;
          break;
        }
        if (!progress.is_none() && done != reported) {
          reported = done;
          progress(reported, n);
        }
      } catch (py::error_already_set& e) {
        // Ctrl-C while the callback ran is Ctrl-C; another exception (a signal handler's, the
        // callback's) stops the plans and is raised once they have.
        if (!e.matches(PyExc_KeyboardInterrupt)) pending.emplace(std::move(e));
        interrupted = true;
        next = n;
        break;
      }
    }
    for (std::thread& t : pool) t.join();
  }
  if (pending) throw std::move(*pending);
  if (!progress.is_none() && !interrupted) progress(n, n);
  py::list out;
  std::size_t finished = 0;
  for (std::size_t i = 0; i < n; ++i) {
    PyTrajectory t;
    if (!refused[i].empty() || !errors[i].empty() || !ran[i]) {
      PlanOutcome empty;
      empty.result.status = refused_status[i];
      const auto& names = py_scene->scene()->joint_names();
      empty.trajectory.joint_names.assign(names.begin(), names.end());
      t = TrajectoryOf(py_scene, std::move(empty), request);
      t.status = !refused[i].empty()  ? ToString(refused_status[i])
                 : !errors[i].empty() ? "error"
                                      : "interrupted";
      t.message = !refused[i].empty()  ? refused[i]
                  : !errors[i].empty() ? errors[i]
                                       : "not planned: the batch was interrupted (Ctrl-C)";
    } else {
      const bool stopped = interrupted && outcomes[i].result.status == PlanStatus::kTimeout;
      t = TrajectoryOf(py_scene, std::move(outcomes[i]), request);
      if (stopped) {
        t.status = "interrupted";
        t.message = "stopped by Ctrl-C before its time limit";
      } else {
        ++finished;
      }
    }
    if (t.file.stats.is_object()) t.file.stats["status"] = t.status;
    out.append(py::cast(std::move(t)));
  }
  if (interrupted) {
    const std::string text = "urplan.plan_many: interrupted (Ctrl-C): " + std::to_string(finished) +
                             " of " + std::to_string(n) +
                             " rows finished; the others are 'interrupted'";
    if (PyErr_WarnEx(PyExc_RuntimeWarning, text.c_str(), 1) < 0) throw py::error_already_set();
  }
  return out;
}

}  // namespace

void BindPlanning(py::module_& m) {
  py::class_<PyTrajectory>(
      m, "Trajectory",
      "Trajectory(scene, positions): waypoints [rad] for the scene's arm (any (N, 6) array-like),\n"
      "with nothing else recorded. plan() and load_trajectory() give ones with times, the\n"
      "planner and its statistics: a trajectory file's fields, written by save() as `urplan\n"
      "plan` writes them.")
      .def(py::init([](py::handle scene_arg, py::handle positions, py::handle deg) {
             const std::shared_ptr<PyScene> scene = SceneArg(scene_arg);
             PyTrajectory t;
             t.scene = scene;
             t.file = MakeTrajectoryFile(
                 *scene->scene(),
                 Radians(WaypointsArg(positions, "positions"), BoolArg(deg, "deg")));
             t.status = RecordedStatus(t.file);
             return t;
           }),
           py::arg("scene"), py::arg("positions"), py::arg("deg") = false,
           "__init__(self, scene, positions, deg=False)\n--\n\n"
           "Waypoints [rad] for the scene's arm, any (N, 6) array-like, with nothing else "
           "recorded.")
      // Value semantics: the scene and the trajectory file's JSON; equal when both are.
      .def(py::pickle(
          [](const PyTrajectory& t) {
            return py::make_tuple(SceneState(*t.scene), t.file.Text(), t.file.source, t.status,
                                  t.message, t.plan_ms, t.total_ms);
          },
          [](const py::tuple& state) {
            if (state.size() != 7) throw InputError("a pickled Trajectory must hold 7 fields");
            PyTrajectory t;
            t.scene = SceneFromState(state[0].cast<py::tuple>());
            t.file = ParseTrajectoryFile(state[1].cast<std::string>(), "(a pickled trajectory)",
                                         *t.scene->scene());
            t.file.source = state[2].cast<std::string>();
            t.status = state[3].cast<std::string>();
            t.message = state[4].cast<std::string>();
            t.plan_ms = state[5].cast<double>();
            t.total_ms = state[6].cast<double>();
            return t;
          }))
      .def("__copy__", [](const PyTrajectory& t) { return t; })
      .def(
          "__deepcopy__", [](const PyTrajectory& t, py::dict) { return t; }, py::arg("memo"))
      .def(
          "__eq__",
          [](const PyTrajectory& a, py::handle other) -> py::object {
            if (!py::isinstance<PyTrajectory>(other))
              return py::reinterpret_borrow<py::object>(Py_NotImplemented);
            const PyTrajectory& b = other.cast<const PyTrajectory&>();
            // Key order aside (a file read back keeps its objects' keys sorted).
            auto unordered = [](const TrajectoryFile& f) {
              return nlohmann::json::parse(f.ToJson().dump());
            };
            return py::bool_(a.scene->scene()->path() == b.scene->scene()->path() &&
                             unordered(a.file) == unordered(b.file) && a.status == b.status);
          },
          py::arg("other"))
      .def_readonly("status", &PyTrajectory::status,
                    "'solved', 'timeout', 'max_iterations' or 'uncertified' (a loaded file: its\n"
                    "stats' status, 'unknown' without).")
      .def_readonly("message", &PyTrajectory::message, "Why planning failed; empty when solved.")
      .def_readonly("scene", &PyTrajectory::scene, "The scene it is for.")
      .def_property_readonly(
          "positions",
          [](const PyTrajectory& t) {
            return Cached(t.positions_cache, [&] { return PathArray(t.file.path); });
          },
          "Waypoints [rad], ndarray (N, 6), float64 (N = 0 when planning failed); read-only, the\n"
          "same array at every access.")
      .def_property_readonly(
          "time_from_start",
          [](const PyTrajectory& t) {
            return Cached(t.times_cache, [&] {
              const auto& times = t.file.time_from_start;
              return Array(times.data(), {static_cast<py::ssize_t>(times.size())});
            });
          },
          "Seconds from the start at each waypoint (movej model), ndarray (N,); empty when the\n"
          "trajectory records no times. Read-only.")
      .def(
          "sample",
          [](const PyTrajectory& t, py::handle dt_arg) {
            const double dt = RangeArg(dt_arg, "dt", 1e-6, 3600.0);
            const MoveParameters move = t.file.timing ? t.file.timing->move : MoveParameters();
            PathSamples s;
            {
              py::gil_scoped_release release;
              s = SamplePath(t.file.path, move, dt);
            }
            return py::make_tuple(
                ReadOnly(Array(s.times.data(), {static_cast<py::ssize_t>(s.times.size())})),
                ReadOnly(PathArray(s.positions)), ReadOnly(PathArray(s.velocities)));
          },
          py::arg("dt"),
          "sample(self, dt)\n--\n\n"
          "sample(dt) -> (times, positions, velocities): the motion as the controller runs it\n"
          "(movej with the trajectory's a and v, else a = v = 1; r = 0, a stop at every\n"
          "waypoint), every dt seconds from 0 and at its end: times (K,) [s], positions (K, 6)\n"
          "[rad], velocities (K, 6) [rad/s].")
      .def_property_readonly(
          "duration",
          [](const PyTrajectory& t) -> py::object {
            if (t.file.timing) return py::float_(t.file.timing->duration_s);
            if (!t.file.time_from_start.empty()) return py::float_(t.file.time_from_start.back());
            return py::none();
          },
          "Seconds from start to goal, or None without times.")
      .def_property_readonly(
          "raw_path",
          [](const PyTrajectory& t) {
            return Cached(t.raw_cache, [&] { return PathArray(t.file.raw_path); });
          },
          "The path as the search found it, ndarray (M, 6); read-only.")
      .def_property_readonly(
          "stats", [](const PyTrajectory& t) { return ToPython(t.file.stats); },
          "The planner's figures as the trajectory file has them (no wall times), or None.")
      .def_property_readonly(
          "planner", [](const PyTrajectory& t) { return ToPython(t.file.planner); },
          "The planner's name, seed and options as recorded, or None.")
      .def_property_readonly(
          "timing",
          [](const PyTrajectory& t) -> py::object {
            const nlohmann::ordered_json doc = t.file.ToJson();
            return doc.contains("timing") ? ToPython(doc["timing"]) : py::none();
          },
          "How the times were computed (movej a, v, r, duration, peaks), or None.")
      .def_property_readonly(
          "problem", [](const PyTrajectory& t) { return ToPython(t.file.problem); },
          "The scene, start and goal it was planned for, or None.")
      .def_readonly("plan_ms", &PyTrajectory::plan_ms, "Wall time of the search [ms].")
      .def_readonly("total_ms", &PyTrajectory::total_ms,
                    "Wall time of the whole planning call in C++ [ms].")
      .def_property_readonly(
          "source", [](const PyTrajectory& t) { return t.file.source; },
          "The file it was read from; empty when made in memory.")
      .def_property_readonly(
          "trees",
          [](const PyTrajectory& t) {
            py::list out;
            for (const SearchTree& tree : t.file.trees) {
              out.append(py::make_tuple(PathArray(tree.nodes), py::cast(tree.parents)));
            }
            return out;
          },
          "With keep_trees=True: each search tree as (nodes ndarray (K, 6), parents list).")
      .def(
          "save",
          [](const PyTrajectory& t, py::handle path, py::handle csv) {
            if (t.file.path.empty()) {
              throw InputError("the trajectory has no points (planning: " + t.status +
                               "); nothing to save");
            }
            const std::string file = FileArg(path, "path");
            const std::string csv_file = csv.is_none() ? "" : FileArg(csv, "csv");
            py::gil_scoped_release release;
            WriteTrajectoryFile(t.file, file, csv_file);
          },
          py::arg("path"), py::arg("csv") = py::none(),
          "save(self, path, csv=None)\n--\n\n"
          "save(path, csv=None): writes the trajectory JSON as `urplan plan --out` does (and the\n"
          "i x 6 CSV matrix), atomically: both files or neither.")
      .def(
          "to_json", [](const PyTrajectory& t) { return t.file.Text(); },
          "to_json(self)\n--\n\n"
          "The trajectory file's text.")
      .def("__len__", [](const PyTrajectory& t) { return t.file.path.size(); })
      .def("__repr__", [](const PyTrajectory& t) {
        return "Trajectory(status=" + py::repr(py::str(t.status)).cast<std::string>() +
               ", waypoints=" + std::to_string(t.file.path.size()) + ")";
      });

  m.def("plan", &PlanArg, py::arg("scene"), py::arg("start"), py::arg("goal"),
        py::arg("planner") = "rrt-connect", py::arg("seed") = 1, py::arg("time_limit") = 5.0,
        "plan(scene, start, goal, planner='rrt-connect', seed=1, time_limit=5.0, **options)\n--\n\n"
        "plan(scene, start, goal, planner='rrt-connect', seed=1, time_limit=5.0, **options)\n"
        "-> Trajectory, as `urplan plan`: a certified collision-free path; the same seed gives\n"
        "the same path. options: the planner's settings by key (planner_settings(planner): for\n"
        "every planner max_iterations, padding [m], resolution [rad], shortcut_attempts; rrt\n"
        "step, goal_tolerance, goal_bias, max_extend_steps; rrt-connect step; pf zeta, eta,\n"
        "rho0, d_star, step, window, walk_length, joint_weight), and smooth, keep_trees. A start\n"
        "or goal outside the limits or in collision raises InputError; a search that fails\n"
        "returns a Trajectory whose status says why. Ctrl-C stops it (KeyboardInterrupt).\n"
        "goal may be a TCP pose instead: \"p[x,y,z,rx,ry,rz]\" (the arm's base frame, metres,\n"
        "rotation vector in radians), or a Problem's goal_pose dict; goal_frame='world',\n"
        "goal_mm=True, goal_site='flange' and goal_branch='any' (rrt-connect: toward every\n"
        "collision-free solution at once) say more; the path ends on the collision-free\n"
        "inverse-kinematics solution nearest the start. deg=True: start and a joint goal in\n"
        "degrees (the trajectory is in radians).");
  m.def(
      "planner_settings",
      [](py::handle planner_arg) {
        const std::string planner = StringArg(planner_arg, "planner");
        struct Describe : SettingsVisitor {
          py::dict out;
          void Add(const SettingInfo& info, py::object value, bool integer) {
            py::dict d;
            d["default"] = value;
            d["min"] = info.min;
            d["max"] = info.max;
            d["above_min"] = info.above_min;
            d["integer"] = integer;
            d["help"] = info.help;
            out[py::str(info.key)] = d;
          }
          void Real(const SettingInfo& info, double& v) override {
            Add(info, py::float_(v), false);
          }
          void Integer(const SettingInfo& info, int& v) override { Add(info, py::int_(v), true); }
          void Integer64(const SettingInfo& info, std::int64_t& v) override {
            Add(info, py::int_(v), true);
          }
        } describe;
        PlannerOptions defaults;
        DescribePlannerSettings(planner, defaults, describe);
        return describe.out;
      },
      py::arg("planner") = "rrt-connect",
      "planner_settings(planner='rrt-connect')\n--\n\n"
      "planner_settings(planner='rrt-connect') -> dict: the numeric keywords plan() takes for\n"
      "this planner, each {'default', 'min', 'max', 'above_min', 'integer', 'help'} (besides\n"
      "them: smooth, keep_trees).");
  m.def(
      "load_trajectory",
      [](py::handle path, py::handle scene) {
        return LoadTrajectoryArg(FileArg(path, "path"),
                                 scene.is_none() ? nullptr : SceneArg(scene));
      },
      py::arg("path"), py::arg("scene") = py::none(),
      "load_trajectory(path, scene=None)\n--\n\n"
      "load_trajectory(path, scene=None) -> Trajectory: a trajectory JSON file, checked against\n"
      "the scene's arm joints. Without a scene, the one the file records (its problem file,\n"
      "else its scene file; relative paths from the working folder, then the file's folder).");
  m.def("plan_many", &PlanManyArg, py::arg("scene"), py::arg("starts"), py::arg("goals"),
        py::arg("planner") = "rrt-connect", py::arg("seed") = 1, py::arg("time_limit") = 5.0,
        py::arg("threads") = 1, py::arg("seeds") = py::none(), py::arg("progress") = py::none(),
        "plan_many(scene, starts, goals, planner='rrt-connect', seed=1, time_limit=5.0, threads=1, "
        "seeds=None, progress=None, **options)\n--\n\n"
        "plan_many(scene, starts, goals, planner='rrt-connect', seed=1, time_limit=5.0,\n"
        "threads=1, seeds=None, progress=None, **options) -> list[Trajectory]: plan() for\n"
        "every row of starts and goals ((N, 6) each, joint goals) with the same planner and\n"
        "options, on `threads` C++ threads with the GIL released. One result per row, in\n"
        "order, each with its own .status and .message: a row outside the limits is\n"
        "'invalid_start' or 'invalid_goal', one in collision the planner's status, an error\n"
        "'error'; no row raises for the batch. Row i plans with seeds[i], by default seed + i\n"
        "(plan(scene, starts[i], goals[i], seed=seed + i) gives the same path). progress:\n"
        "progress(done, total), called on this thread about every 0.1 s. Ctrl-C stops the\n"
        "plans at their next poll and returns what finished (the rest 'interrupted', with a\n"
        "RuntimeWarning). Raises InputError for starts and goals of different lengths.");
  m.def("planners", &PlannerNames,
        "planners()\n--\n\n"
        "The planner names plan() takes.");
}

}  // namespace urplan::python
