// The Python module urplan._urplan (python/urplan/__init__.py re-exports it): scenes, checks,
// kinematics, planning, verification, export and rendering from the library, for Python.
//
// The boundary rules: every C++ exception becomes urplan.Error (urplan.InputError for bad input)
// with the message the command line prints after "urplan COMMAND: ", so nothing unwinds into
// the interpreter; joint vectors come in as any sequence of six numbers and go out as numpy
// arrays (numpy is imported when the first array is made, not by `import urplan`); planning,
// verification and rendering release the GIL, so Python threads plan side by side, and Ctrl-C
// stops a plan in the main thread. The application's policies (trajectory files, export,
// reports, planner settings) are the library's (src/app, planners/registry): the CLI and Python
// give the same bytes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "planners/planner.h"
#include "planners/registry.h"
#include "planners/settings.h"
#include "src/app/check.h"
#include "src/app/export.h"
#include "src/app/ik.h"
#include "src/app/plan.h"
#include "src/app/scene_code.h"
#include "src/app/send.h"
#include "src/app/task.h"
#include "src/app/verify.h"
#include "src/certify/verifier.h"
#include "src/collision/collision_checker.h"
#include "src/core/joint_input.h"
#include "src/core/timing.h"
#include "src/core/types.h"
#include "src/io/rtde.h"
#include "src/io/task_program.h"
#include "src/io/trajectory_file.h"
#include "src/kinematics/kinematics.h"
#include "src/model/mujoco_handlers.h"
#include "src/model/problem.h"
#include "src/model/scene.h"
#include "src/model/task_file.h"
#include "src/platform/atomic_file.h"

#ifdef URPLAN_HAVE_RENDER
#include "src/render/egl_context.h"
#include "src/render/playback.h"
#include "src/render/png_io.h"
#include "src/render/renderer.h"
#endif

namespace py = pybind11;

namespace urplan::python {
namespace {

// The Python exception classes, made in the module's init.
PyObject* g_error = nullptr;             // urplan.Error(Exception)
PyObject* g_input_error = nullptr;       // urplan.InputError(Error, ValueError)
PyObject* g_render_error = nullptr;      // urplan.RenderError(InputError)
PyObject* g_controller_error = nullptr;  // urplan.ControllerError(Error, ConnectionError)
PyObject* g_type_error = nullptr;        // urplan.ArgumentTypeError(InputError, TypeError)
PyObject* g_missing_file = nullptr;      // urplan.MissingFileError(InputError, FileNotFoundError)

// An argument of the wrong type: urplan.ArgumentTypeError, a TypeError.
class ArgumentTypeError : public InputError {
 public:
  using InputError::InputError;
};
PyObject* g_not_verified = nullptr;  // urplan.NotVerified(Error)

// ---- arguments in ------------------------------------------------------------------------------

std::string TypeName(py::handle obj) { return py::str(py::type::of(obj).attr("__name__")); }

bool IsSequence(py::handle obj) {
  return PySequence_Check(obj.ptr()) && !py::isinstance<py::str>(obj) &&
         !py::isinstance<py::bytes>(obj);
}

// The shape of an array-like as numpy would give it: an ndarray's own, a sequence's lengths
// down its first elements. Throws InputError for something that is neither.
py::tuple ShapeOf(py::handle obj, const std::string& name, const std::string& expected) {
  if (py::hasattr(obj, "shape") && py::hasattr(obj, "dtype")) return py::tuple(obj.attr("shape"));
  if (!IsSequence(obj)) {
    throw ArgumentTypeError(name + " must be a sequence or array of shape " + expected + ", got " +
                            TypeName(obj));
  }
  py::list dims;
  py::object level = py::reinterpret_borrow<py::object>(obj);
  while (IsSequence(level)) {
    const py::ssize_t n = py::len(level);
    dims.append(n);
    if (n == 0) break;
    level = level[py::int_(0)];
  }
  return py::tuple(dims);
}

std::string ShapeText(const py::tuple& shape) { return py::str(py::object(shape)); }

// True and False, and numpy's bool_, are not numbers here (nor numbers truth values).
bool IsBool(py::handle obj) {
  if (py::isinstance<py::bool_>(obj)) return true;
  if (!py::hasattr(obj, "dtype") || py::hasattr(obj, "__len__")) return false;
  try {
    return py::str(obj.attr("dtype").attr("kind")).cast<std::string>() == "b";
  } catch (const py::error_already_set&) {
    return false;
  }
}

// Any real Python can make a float of (int, float, numpy scalars, ...), not bools or strings.
double ToDouble(py::handle item, const std::string& where) {
  if (IsBool(item) || py::isinstance<py::str>(item) || py::isinstance<py::bytes>(item)) {
    throw ArgumentTypeError(where + " is not a number (" + TypeName(item) + ")");
  }
  // A complex number (Python's or numpy's) would lose its imaginary part: not a real number.
  if (PyComplex_Check(item.ptr()) ||
      (py::hasattr(item, "dtype") &&
       py::str(item.attr("dtype").attr("kind")).cast<std::string>() == "c")) {
    throw ArgumentTypeError(where + " is a complex number (" + TypeName(item) +
                            "); give a real one");
  }
  PyObject* f = PyNumber_Float(item.ptr());
  if (!f) {
    PyErr_Clear();
    throw ArgumentTypeError(where + " is not a number (" + TypeName(item) + ")");
  }
  const double x = PyFloat_AsDouble(f);
  Py_DECREF(f);
  return x;
}

// Six joint values in radians from any sequence or ndarray of shape (6,); NaN and infinities are
// refused with the command line's message ("q: value 3 is not a finite number").
JointVector JointsArg(py::handle obj, const std::string& name) {
  const py::tuple shape = ShapeOf(obj, name, "(6,)");
  if (shape.size() != 1 || shape[0].cast<py::ssize_t>() != kArmJoints) {
    throw InputError(name + " must have shape (6,), got " + ShapeText(shape));
  }
  std::vector<double> values;
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  for (int i = 0; i < kArmJoints; ++i) {
    values.push_back(ToDouble(seq[i], name + "[" + std::to_string(i) + "]"));
  }
  return ToJointVector(values, false, name);
}

// A finite number (int or float, not bool) for an option.
double NumberArg(py::handle obj, const std::string& name, bool finite = true) {
  if (IsBool(obj) || !(py::isinstance<py::int_>(obj) || py::isinstance<py::float_>(obj) ||
                       py::hasattr(obj, "__float__") || py::hasattr(obj, "__index__"))) {
    throw ArgumentTypeError(name + " must be a number, got " + TypeName(obj));
  }
  const double x = ToDouble(obj, name);
  if (finite && !std::isfinite(x)) throw InputError(name + " must be a finite number");
  return x;
}

// Within [lo, hi] (or (lo, hi] when lo_open).
double RangeArg(py::handle obj, const std::string& name, double lo, double hi,
                bool lo_open = false) {
  const double x = NumberArg(obj, name);
  if (x < lo || x > hi || (lo_open && x == lo)) {
    std::string range = (lo_open ? "(" : "[") + py::str(py::float_(lo)).cast<std::string>() + ", " +
                        py::str(py::float_(hi)).cast<std::string>() + "]";
    throw InputError(name + " = " + py::str(py::float_(x)).cast<std::string>() + " is not in " +
                     range);
  }
  return x;
}

// Any integer Python can index with (int, numpy integers: operator.index), not bools or floats.
long long IntArg(py::handle obj, const std::string& name, long long lo, long long hi) {
  if (IsBool(obj) || !py::hasattr(obj, "__index__")) {
    throw ArgumentTypeError(name + " must be an integer, got " + TypeName(obj));
  }
  PyObject* index = PyNumber_Index(obj.ptr());
  if (!index) {
    PyErr_Clear();
    throw ArgumentTypeError(name + " must be an integer, got " + TypeName(obj));
  }
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(index, &overflow);
  Py_DECREF(index);
  if (overflow != 0) throw InputError(name + " is out of range");
  if (x < lo || x > hi) {
    throw InputError(name + " = " + std::to_string(x) + " is not in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return x;
}

// True or False (numpy's bool_ too); not 0, 1 or None.
bool BoolArg(py::handle obj, const std::string& name) {
  if (!IsBool(obj)) {
    throw ArgumentTypeError(name + " must be True or False, got " + TypeName(obj));
  }
  return PyObject_IsTrue(obj.ptr()) == 1;
}

std::string StringArg(py::handle obj, const std::string& name) {
  if (!py::isinstance<py::str>(obj))
    throw ArgumentTypeError(name + " must be a str, got " + TypeName(obj));
  return obj.cast<std::string>();
}

// A file name argument: str or os.PathLike.
std::string FileArg(py::handle obj, const std::string& name) {
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (py::hasattr(obj, "__fspath__")) {
    py::object p = obj.attr("__fspath__")();
    if (py::isinstance<py::str>(p)) return p.cast<std::string>();
  }
  throw ArgumentTypeError(name + " must be a path (str or os.PathLike), got " + TypeName(obj));
}

// Keyword options checked against a table: an unknown name is bad input, naming it and the
// known ones.
using OptionSetters = std::vector<std::pair<std::string, std::function<void(py::handle)>>>;

void ApplyOptions(const py::kwargs& kwargs, const OptionSetters& setters, const std::string& what) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    bool found = false;
    for (const auto& [known, set] : setters) {
      if (known == name) {
        set(value);
        found = true;
        break;
      }
    }
    if (!found) {
      std::vector<std::string> names;
      for (const auto& s : setters) names.push_back(s.first);
      throw InputError("unknown " + what + " '" + name + "'; " + what +
                       "s are: " + JoinNames(names));
    }
  }
}

// ---- values out --------------------------------------------------------------------------------

py::array_t<double> Array(const double* data, std::vector<py::ssize_t> shape) {
  py::array_t<double> out(shape);
  std::copy(data, data + out.size(), out.mutable_data());
  return out;
}

py::array_t<double> JointsArray(const JointVector& q) { return Array(q.data(), {kArmJoints}); }

py::array_t<double> PathArray(const Path& path) {
  py::array_t<double> out({static_cast<py::ssize_t>(path.size()), py::ssize_t{kArmJoints}});
  double* p = out.mutable_data();
  for (const JointVector& q : path) p = std::copy(q.data(), q.data() + kArmJoints, p);
  return out;
}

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

// ---- scenes ------------------------------------------------------------------------------------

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

// ---- scenes built in code (src/app/scene_code.h) ------------------------------------------------

// N finite numbers from a sequence or ndarray of shape (N,).
template <int N>
Eigen::Matrix<double, N, 1> FixedArg(py::handle obj, const std::string& name) {
  const std::string want = "(" + std::to_string(N) + ",)";
  const py::tuple shape = ShapeOf(obj, name, want);
  if (shape.size() != 1 || shape[0].cast<py::ssize_t>() != N) {
    throw InputError(name + " must have shape " + want + ", got " + ShapeText(shape));
  }
  Eigen::Matrix<double, N, 1> out;
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  for (int i = 0; i < N; ++i) {
    out[i] = ToDouble(seq[i], name + "[" + std::to_string(i) + "]");
    if (!std::isfinite(out[i])) {
      throw InputError(name + "[" + std::to_string(i) + "] is not a finite number");
    }
  }
  return out;
}

py::dict ObstacleDict(const Obstacle& o) {
  auto list = [](const auto& v) {
    py::list out;
    for (int i = 0; i < v.size(); ++i) out.append(v[i]);
    return out;
  };
  py::dict d;
  d["name"] = o.name;
  d["type"] = TypeName(o.type);
  if (HasSegment(o.type)) {
    d["from"] = list(o.from);
    d["to"] = list(o.to);
  } else {
    d["pos"] = list(o.pos);
  }
  if (o.type == ObstacleType::kBox) {
    d["size"] = list(o.size);
    d["quat"] = list(o.quat);
  } else {
    d["radius"] = o.radius;
  }
  return d;
}

// {"type": "box", "pos", "size", "quat"?, "name"?}, {"type": "sphere", "pos", "radius"},
// {"type": "capsule" | "cylinder", "from", "to", "radius"}.
Obstacle ObstacleArg(py::handle obj, const std::string& name) {
  if (!py::isinstance<py::dict>(obj)) {
    throw ArgumentTypeError(name +
                            " must be a dict such as {'type': 'box', 'pos': [x, y, z], "
                            "'size': [hx, hy, hz]}, got " +
                            TypeName(obj));
  }
  const py::dict d = py::reinterpret_borrow<py::dict>(obj);
  if (!d.contains("type") || !py::isinstance<py::str>(d["type"])) {
    throw InputError(name + ": 'type' must be 'box', 'sphere', 'capsule' or 'cylinder'");
  }
  const std::string type = d["type"].cast<std::string>();
  Obstacle o;
  std::set<std::string> keys;
  if (type == "box") {
    o.type = ObstacleType::kBox;
    keys = {"type", "name", "pos", "size", "quat"};
  } else if (type == "sphere") {
    o.type = ObstacleType::kSphere;
    keys = {"type", "name", "pos", "radius"};
  } else if (type == "capsule" || type == "cylinder") {
    o.type = type == "capsule" ? ObstacleType::kCapsule : ObstacleType::kCylinder;
    keys = {"type", "name", "from", "to", "radius"};
  } else {
    throw InputError(name + ": type '" + type +
                     "' is none of 'box', 'sphere', 'capsule', 'cylinder'");
  }
  for (const auto& [key, value] : d) {
    const std::string k = py::str(key);
    if (!keys.count(k)) throw InputError(name + ": '" + k + "' is not a field of a " + type);
  }
  auto need = [&](const char* key) {
    if (!d.contains(key)) throw InputError(name + ": a " + type + " needs '" + key + "'");
    return d[key];
  };
  if (d.contains("name")) o.name = StringArg(d["name"], name + "['name']");
  if (HasSegment(o.type)) {
    o.from = FixedArg<3>(need("from"), name + "['from']");
    o.to = FixedArg<3>(need("to"), name + "['to']");
  } else {
    o.pos = FixedArg<3>(need("pos"), name + "['pos']");
  }
  if (o.type == ObstacleType::kBox) {
    o.size = FixedArg<3>(need("size"), name + "['size']");
    if (d.contains("quat")) o.quat = FixedArg<4>(d["quat"], name + "['quat']");
  } else {
    o.radius = NumberArg(need("radius"), name + "['radius']");
  }
  CheckObstacle(o, name);
  return o;
}

// add_box and its siblings: with_obstacles of the one obstacle `d` (named when `name` is given).
py::object WithOneObstacle(const PyScene& self, py::dict d, py::handle name) {
  if (!name.is_none()) d["name"] = name;
  return py::cast(self).attr("with_obstacles")(py::make_tuple(d));
}

// add_capsule and add_cylinder: a segment and a radius.
py::object WithSegmentObstacle(const PyScene& self, const char* type, py::handle start,
                               py::handle end, py::handle radius, py::handle name) {
  py::dict d;
  d["type"] = type;
  d["from"] = start;
  d["to"] = end;
  d["radius"] = radius;
  return WithOneObstacle(self, d, name);
}

// A urplan.Scene argument (any other object is bad input, not pybind11's TypeError).
std::shared_ptr<PyScene> SceneArg(py::handle obj, const std::string& name = "scene") {
  if (!py::isinstance<PyScene>(obj)) {
    throw InputError(name + " must be a urplan.Scene, got " + TypeName(obj));
  }
  return obj.cast<std::shared_ptr<PyScene>>();
}

std::optional<std::string> OptionalStringArg(py::handle obj, const std::string& name) {
  if (obj.is_none()) return std::nullopt;
  return StringArg(obj, name);
}

// Joint names: None, or a sequence of str.
std::optional<std::vector<std::string>> NamesArg(py::handle obj, const std::string& name) {
  if (obj.is_none()) return std::nullopt;
  if (!IsSequence(obj)) {
    throw InputError(name + " must be a list of six joint names, got " + TypeName(obj));
  }
  std::vector<std::string> names;
  for (py::handle item : py::reinterpret_borrow<py::sequence>(obj)) {
    names.push_back(StringArg(item, name + "[" + std::to_string(names.size()) + "]"));
  }
  return names;
}

// Body pairs: None, or a sequence of "A:B" strings or (A, B) pairs of str.
std::vector<std::pair<std::string, std::string>> ExcludeArg(py::handle obj) {
  std::vector<std::pair<std::string, std::string>> out;
  if (obj.is_none()) return out;
  if (!IsSequence(obj)) {
    throw InputError("exclude must be a list of body pairs ('A:B' or (A, B)), got " +
                     TypeName(obj));
  }
  for (py::handle item : py::reinterpret_borrow<py::sequence>(obj)) {
    const std::string at = "exclude[" + std::to_string(out.size()) + "]";
    if (py::isinstance<py::str>(item)) {
      out.push_back(ParseBodyPair(item.cast<std::string>(), at));
    } else if (IsSequence(item) && py::len(item) == 2) {
      auto seq = py::reinterpret_borrow<py::sequence>(item);
      out.emplace_back(StringArg(seq[0], at + "[0]"), StringArg(seq[1], at + "[1]"));
    } else {
      throw InputError(at + " must be 'A:B' or a pair of body names, got " + TypeName(item));
    }
  }
  return out;
}

SceneOptions SceneOptionsArg(const std::optional<std::string>& tcp,
                             const std::optional<std::vector<std::string>>& joints,
                             py::handle exclude = py::none()) {
  SceneOptions options;
  if (tcp) options.tcp = *tcp;
  if (joints) options.joint_names = *joints;
  options.exclude = ExcludeArg(exclude);
  return options;
}

// A scene as pickle keeps it: its file and the options that load it again (the TCP's name, the
// arm's joints, the user's exclusions).
py::tuple SceneState(const PyScene& s) {
  const Scene& scene = *s.scene();
  py::list joints, exclude;
  for (const std::string& j : scene.joint_names()) joints.append(j);
  for (const std::string& pair : scene.user_excluded()) exclude.append(pair);
  return py::make_tuple(scene.path(), scene.tcp_name(), joints, exclude);
}

std::shared_ptr<PyScene> SceneFromState(const py::tuple& state) {
  if (state.size() != 4) throw InputError("a pickled Scene must hold 4 fields");
  SceneOptions options;
  options.tcp = state[1].cast<std::string>();
  options.joint_names = state[2].cast<std::vector<std::string>>();
  for (const auto& pair : state[3]) {
    options.exclude.push_back(ParseBodyPair(pair.cast<std::string>(), "a pickled exclusion"));
  }
  return PyScene::Load(state[0].cast<std::string>(), options);
}

// What `urplan check` says about one configuration.
// Joint values given in degrees (deg=True) in radians; messages then speak degrees too.
JointVector Radians(JointVector q, bool deg) {
  if (deg) q *= kPi / 180.0;
  return q;
}
Path Radians(Path path, bool deg) {
  for (JointVector& q : path) q = Radians(q, deg);
  return path;
}

struct CheckResult {
  JointVector q = JointVector::Zero();
  bool valid = false;
  bool within_limits = false;
  double clearance = 0.0;
  std::vector<std::pair<std::string, std::string>> contacts;  // geom names
  std::vector<double> contact_distances;                      // metres, negative: depth
  std::vector<std::string> limit_violations;                  // messages
};

CheckResult CheckOne(PyScene& py_scene, py::handle q_arg, double padding, bool deg = false) {
  const JointVector q = Radians(JointsArg(q_arg, "q"), deg);
  const Scene& scene = *py_scene.scene();
  CollisionChecker& checker = py_scene.Checker(padding);
  const ConfigurationCheck check = CheckConfiguration(checker, q);
  CheckResult r;
  r.q = q;
  r.within_limits = check.within_limits;
  for (const auto& v : check.violations) {
    r.limit_violations.push_back(scene.DescribeViolation(v, deg));
  }
  r.valid = check.valid;
  r.clearance = check.clearance;
  for (const Contact& c : check.contacts) {
    r.contacts.emplace_back(scene.GeomName(c.geom1), scene.GeomName(c.geom2));
    r.contact_distances.push_back(c.dist);
  }
  return r;
}

// Whether an array-like is a batch of configurations: two dimensions, (N, 6).
bool IsBatch(py::handle obj) {
  if (py::isinstance<py::str>(obj)) return false;
  if (!(py::hasattr(obj, "shape") || IsSequence(obj))) return false;
  return ShapeOf(obj, "q", "(6,) or (N, 6)").size() == 2;
}

// The configurations of an (N, 6) batch, every value finite; InputError naming the row.
Path BatchArg(py::handle obj, const std::string& name) {
  const py::tuple shape = ShapeOf(obj, name, "(N, 6)");
  if (shape.size() != 2 || shape[1].cast<py::ssize_t>() != kArmJoints) {
    throw InputError(name + " must have shape (N, 6), got " + ShapeText(shape));
  }
  // A complex array would be cast with its imaginary part dropped: refused, as a number is.
  if (const py::array raw = py::array::ensure(obj); raw && raw.dtype().kind() == 'c') {
    throw ArgumentTypeError(name + " holds complex numbers; give real ones");
  }
  const py::array_t<double, py::array::c_style | py::array::forcecast> a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) throw ArgumentTypeError(name + " must be an array of numbers");
  Path out(static_cast<std::size_t>(a.shape(0)));
  const double* data = a.data();
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (int j = 0; j < kArmJoints; ++j) {
      const double x = data[i * kArmJoints + j];
      if (!std::isfinite(x)) {
        throw InputError(name + "[" + std::to_string(i) + ", " + std::to_string(j) +
                         "] is not a finite number");
      }
      out[i][j] = x;
    }
  }
  return out;
}

// check of an (N, 6) batch with the GIL released, on a checker of its own (so that other
// Python threads may query the scene meanwhile): {"valid", "within_limits"} bool (N,),
// {"clearance"} float (N,).
py::dict CheckBatch(const std::shared_ptr<const Scene>& scene, const Path& qs, double padding) {
  py::array_t<bool> valid(static_cast<py::ssize_t>(qs.size())),
      within(static_cast<py::ssize_t>(qs.size()));
  py::array_t<double> clearance(static_cast<py::ssize_t>(qs.size()));
  bool* v = valid.mutable_data();
  bool* w = within.mutable_data();
  double* c = clearance.mutable_data();
  {
    py::gil_scoped_release release;
    CheckerOptions options;
    options.padding = padding;
    CollisionChecker checker(scene, options);
    for (std::size_t i = 0; i < qs.size(); ++i) {
      // Ctrl-C between blocks of rows (KeyboardInterrupt, as Python code would raise it).
      if (i % 4096 == 4095) {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      }
      const ConfigurationCheck check = CheckConfiguration(checker, qs[i]);
      v[i] = check.valid;
      w[i] = check.within_limits;
      c[i] = check.clearance;
    }
  }
  py::dict out;
  out["valid"] = valid;
  out["within_limits"] = within;
  out["clearance"] = clearance;
  return out;
}

// A query on the scene's cached checker and kinematics, which a MujocoError leaves unusable.
template <typename Query>
auto Discarding(Query query) {
  return [query](PyScene& scene, py::handle q, py::handle option, py::handle deg) {
    try {
      return query(scene, q, option, deg);
    } catch (const MujocoError&) {
      scene.Discard();
      throw;
    }
  };
}

// check(q) -> CheckResult; check of an (N, 6) batch -> dict of arrays.
py::object CheckQuery(PyScene& py_scene, py::handle q_arg, py::handle padding_arg,
                      py::handle deg_arg) {
  const double padding = RangeArg(padding_arg, "padding", 0.0, 1000.0);
  const bool deg = BoolArg(deg_arg, "deg");
  if (IsBatch(q_arg)) {
    return CheckBatch(py_scene.scene(), Radians(BatchArg(q_arg, "q"), deg), padding);
  }
  return py::cast(CheckOne(py_scene, q_arg, padding, deg));
}

py::tuple FkQuery(PyScene& py_scene, py::handle q_arg, py::handle site_arg, py::handle deg_arg) {
  const std::optional<std::string> site = OptionalStringArg(site_arg, "site");
  const bool deg = BoolArg(deg_arg, "deg");
  const Scene& scene = *py_scene.scene();
  if (IsBatch(q_arg)) {
    // (N, 6) in: pos (N, 3), quat (N, 4) out, with the GIL released on a Kinematics of its own.
    const Path qs = Radians(BatchArg(q_arg, "q"), deg);
    const int site_id = site ? scene.FindSite(*site) : -1;
    if (!site) scene.tcp();
    for (std::size_t i = 0; i < qs.size(); ++i) {
      scene.RequireWithinLimits(qs[i], "q[" + std::to_string(i) + "]", deg);
    }
    const py::ssize_t n = static_cast<py::ssize_t>(qs.size());
    py::array_t<double> pos({n, py::ssize_t{3}}), quat({n, py::ssize_t{4}});
    double* pp = pos.mutable_data();
    double* qq = quat.mutable_data();
    {
      py::gil_scoped_release release;
      Kinematics kinematics(py_scene.scene());
      for (std::size_t i = 0; i < qs.size(); ++i) {
        const Pose p = site ? kinematics.SitePose(qs[i], site_id) : kinematics.TcpPose(qs[i]);
        const Eigen::Vector4d w = p.quat();
        for (int k = 0; k < 3; ++k) pp[3 * i + k] = p.pos[k];
        for (int k = 0; k < 4; ++k) qq[4 * i + k] = w[k];
      }
    }
    return py::make_tuple(pos, quat);
  }
  const JointVector q = Radians(JointsArg(q_arg, "q"), deg);
  const int site_id = site ? scene.FindSite(*site) : -1;
  if (!site) scene.tcp();                  // no TCP: the message lists the sites and bodies
  scene.RequireWithinLimits(q, "q", deg);  // as `urplan fk`
  Kinematics& kinematics = py_scene.kinematics();
  const Pose p = site ? kinematics.SitePose(q, site_id) : kinematics.TcpPose(q);
  const Eigen::Vector4d quat = p.quat();
  return py::make_tuple(Array(p.pos.data(), {3}), Array(quat.data(), {4}));
}

// A pose as the pendant writes it: "p[x, y, z, rx, ry, rz]" or six numbers (a sequence or an
// ndarray), x, y, z in metres (millimetres with mm).
PendantPose PoseArg(py::handle obj, const std::string& name, bool mm) {
  if (py::isinstance<py::str>(obj)) return ParsePendantPose(obj.cast<std::string>(), mm, name);
  const py::tuple shape = ShapeOf(obj, name, "(6,)");
  if (shape.size() != 1 || shape[0].cast<py::ssize_t>() != 6) {
    throw InputError(name + " must be \"p[x, y, z, rx, ry, rz]\" or have shape (6,), got " +
                     ShapeText(shape));
  }
  std::vector<double> values;
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  for (int i = 0; i < 6; ++i) {
    values.push_back(ToDouble(seq[i], name + "[" + std::to_string(i) + "]"));
  }
  return ToPendantPose(values, mm, name);
}

PoseTarget PoseTargetArg(py::handle pose, py::handle frame, py::handle mm, py::handle site,
                         const std::string& name) {
  PoseTarget target;
  target.pose = PoseArg(pose, name, BoolArg(mm, "mm"));
  target.frame = ParsePoseFrame(StringArg(frame, "frame"), "frame");
  if (const auto s = OptionalStringArg(site, "site")) target.site = *s;
  return target;
}

py::object IkQuery(PyScene& py_scene, py::handle pose, py::handle site, py::handle frame,
                   py::handle mm, py::handle near, py::handle padding, py::handle numeric,
                   py::handle deg_arg) {
  const PoseTarget target = PoseTargetArg(pose, frame, mm, site, "pose");
  const bool deg = BoolArg(deg_arg, "deg");
  IkOptions options;
  if (!near.is_none()) options.near = Radians(JointsArg(near, "near"), deg);
  options.force_numeric = BoolArg(numeric, "numeric");
  CheckerOptions checker_options;
  checker_options.padding = RangeArg(padding, "padding", 0.0, 1.0);
  const std::shared_ptr<const Scene>& scene = py_scene.scene();
  nlohmann::ordered_json doc;
  {
    py::gil_scoped_release release;
    CollisionChecker checker(scene, checker_options);
    const IkReport report = SolvePose(scene, target, checker, options);
    doc = ToJson(*scene, target, report);
    if (report.candidates.empty()) doc["message"] = "no solution: " + report.outcome.message;
  }
  // The solutions' joints as ndarrays (6,), as every other configuration urplan returns.
  py::dict out = ToPython(doc);
  for (py::handle solution : out["solutions"].cast<py::list>()) {
    py::dict d = solution.cast<py::dict>();
    for (const char* key : {"q", "q_deg"}) {
      if (!d.contains(key)) continue;
      const std::vector<double> q = d[key].cast<std::vector<double>>();
      if (q.size() == kArmJoints) d[key] = Array(q.data(), {kArmJoints});
    }
    if (deg && !d.contains("q_deg")) {
      JointVector q = JointsArg(d["q"], "q");
      q *= 180.0 / kPi;
      d["q_deg"] = JointsArray(q);
    }
  }
  return out;
}

// The base-frame pose [x, y, z, rx, ry, rz] of the TCP (or a site) at q.
py::array PoseQuery(PyScene& py_scene, py::handle q_arg, py::handle site_arg, py::handle deg_arg) {
  const std::optional<std::string> site = OptionalStringArg(site_arg, "site");
  const bool deg = BoolArg(deg_arg, "deg");
  const Scene& scene = *py_scene.scene();
  const Tcp frame = TargetFrame(scene, site ? *site : "");
  if (IsBatch(q_arg)) {
    // (N, 6) in, (N, 6) poses out, with the GIL released on a Kinematics of its own.
    const Path qs = Radians(BatchArg(q_arg, "q"), deg);
    for (std::size_t i = 0; i < qs.size(); ++i) {
      scene.RequireWithinLimits(qs[i], "q[" + std::to_string(i) + "]", deg);
    }
    py::array_t<double> out({static_cast<py::ssize_t>(qs.size()), py::ssize_t{6}});
    double* o = out.mutable_data();
    {
      py::gil_scoped_release release;
      Kinematics kinematics(py_scene.scene());
      for (std::size_t i = 0; i < qs.size(); ++i) {
        const PendantPose p = ToPendant(WorldToBase(scene, kinematics.FramePose(qs[i], frame)));
        for (int k = 0; k < 6; ++k) o[6 * i + k] = p[k];
      }
    }
    return out;
  }
  const JointVector q = Radians(JointsArg(q_arg, "q"), deg);
  scene.RequireWithinLimits(q, "q", deg);
  const PendantPose p = ToPendant(WorldToBase(scene, py_scene.kinematics().FramePose(q, frame)));
  return Array(p.data(), {6});
}

// ---- problems ----------------------------------------------------------------------------------

struct PyProblem {
  std::string path;
  std::shared_ptr<PyScene> scene;
  JointVector start = JointVector::Zero();
  JointVector goal = JointVector::Zero();
  std::optional<PoseTarget> goal_pose;
  std::string goal_branch = "nearest";
  bool degrees = false;
};

PyProblem LoadProblemArg(const std::string& path, const std::optional<std::string>& tcp,
                         const std::optional<std::vector<std::string>>& joints,
                         py::handle exclude = py::none()) {
  SceneOverrides overrides;
  if (joints) overrides.joints = *joints;
  overrides.exclude = ExcludeArg(exclude);
  overrides.tcp = tcp;
  ProblemScene loaded;
  {
    py::gil_scoped_release release;
    loaded = LoadProblemScene(path, overrides);
  }
  PyProblem out;
  out.path = loaded.problem.path;
  out.scene = std::make_shared<PyScene>(loaded.scene);
  out.start = loaded.problem.start;
  out.goal = loaded.problem.goal;
  out.goal_pose = loaded.problem.goal_pose;
  out.goal_branch = loaded.problem.goal_branch;
  out.degrees = loaded.problem.degrees;
  return out;
}

// ---- trajectories ------------------------------------------------------------------------------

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

// `array` made read-only.
py::array ReadOnly(py::array array) {
  array.attr("setflags")(py::arg("write") = false);
  return array;
}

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

// ---- verification and export ------------------------------------------------------------------

// The command line's --clearance --a --v --t --r --max-speed --max-accel, and --problem (or
// start and goal directly) whose start and goal the motion must match.
void AddVerifySetters(const Scene& scene, VerifyOptions& v, OptionSetters* setters) {
  setters->insert(
      setters->end(),
      {{"a", [&](py::handle x) { v.move.a = RangeArg(x, "a", 0.0, 1e6, true); }},
       {"v", [&](py::handle x) { v.move.v = RangeArg(x, "v", 0.0, 1e6, true); }},
       {"t", [&](py::handle x) { v.move.t = RangeArg(x, "t", 0.0, 1e6); }},
       {"r", [&](py::handle x) { v.move.r = RangeArg(x, "r", 0.0, 2.0); }},
       {"max_speed", [&](py::handle x) { v.max_speed = RangeArg(x, "max_speed", 0.0, 1e6, true); }},
       {"max_accel", [&](py::handle x) { v.max_accel = RangeArg(x, "max_accel", 0.0, 1e6, true); }},
       {"problem",
        [&](py::handle x) { ApplyProblem(LoadProblem(FileArg(x, "problem")), scene, &v); }},
       {"start", [&](py::handle x) { v.start = JointsArg(x, "start"); }},
       {"goal", [&](py::handle x) { v.goal = JointsArg(x, "goal"); }}});
}

py::dict VerifyArg(py::handle scene_arg, py::handle trajectory, py::handle clearance,
                   const py::kwargs& kwargs) {
  const std::shared_ptr<PyScene> py_scene = SceneArg(scene_arg);
  const std::shared_ptr<const Scene>& scene = py_scene->scene();
  VerifyOptions base;
  base.clearance = RangeArg(clearance, "clearance", 0.0, 1.0);
  OptionSetters setters;
  AddVerifySetters(*scene, base, &setters);
  ApplyOptions(kwargs, setters, "verify option");
  // A program is verified with its own movej parameters, blends and sleeps (ReadMotionToVerify).
  MotionToVerify motion;
  if (py::isinstance<PyTrajectory>(trajectory)) {
    motion.motion =
        ProgramMotion::Uniform(TrajectoryArg(trajectory, py_scene).file.path, base.move);
    motion.options = base;
  } else if (py::isinstance<py::str>(trajectory) || py::hasattr(trajectory, "__fspath__")) {
    const std::string file = FileArg(trajectory, "trajectory");
    py::gil_scoped_release release;
    motion = ReadMotionToVerify(file, *scene, base);
  } else {
    throw InputError(
        "trajectory must be a Trajectory, or a trajectory JSON or program file's "
        "path, got " +
        TypeName(trajectory));
  }
  for (const std::string& note : motion.notes) {
    if (PyErr_WarnEx(PyExc_UserWarning, ("urplan.verify: " + note).c_str(), 1) < 0) {
      throw py::error_already_set();
    }
  }
  nlohmann::ordered_json doc;
  {
    py::gil_scoped_release release;
    const VerifyReport report = Verify(scene, motion.motion, motion.options);
    doc = VerifyReportJson(*scene, report, motion.options, motion.program);
  }
  return ToPython(doc);
}

// Raised as urplan.NotVerified, with the report.
struct NotVerifiedError : std::runtime_error {
  NotVerifiedError(const std::string& message, nlohmann::ordered_json report)
      : std::runtime_error(message), report(std::move(report)) {}
  nlohmann::ordered_json report;
};

std::string ExportArg(py::handle scene_arg, py::handle trajectory, const py::kwargs& kwargs) {
  const std::shared_ptr<PyScene> py_scene = SceneArg(scene_arg);
  const std::shared_ptr<const Scene>& scene = py_scene->scene();
  ProgramOptions o;
  OptionSetters setters = {
      {"clearance", [&](py::handle x) { o.verify.clearance = RangeArg(x, "clearance", 0.0, 1.0); }},
      {"sleep", [&](py::handle x) { o.sleep_s = RangeArg(x, "sleep", 0.0, 3600.0); }},
      {"one_way", [&](py::handle x) { o.one_way = BoolArg(x, "one_way"); }},
      {"bare", [&](py::handle x) { o.bare = BoolArg(x, "bare"); }},
      {"start_guard", [&](py::handle x) { o.start_guard = BoolArg(x, "start_guard"); }},
      {"start_tolerance",
       [&](py::handle x) {
         o.start_tolerance = RangeArg(x, "start_tolerance", 1e-9, kMaxStartTolerance);
       }},
      {"name", [&](py::handle x) { o.name = StringArg(x, "name"); }}};
  // follow_tube (rad) and the stop it certifies (src/certify/follow_tube.h).
  FollowTube follow;
  double follow_tube = 0.0;
  setters.push_back({"follow_tube", [&](py::handle x) {
                       follow_tube = RangeArg(x, "follow_tube", kMinFollowTube, kMaxStartTolerance);
                     }});
  setters.push_back({"follow_silence", [&](py::handle x) {
                       follow.silence = RangeArg(x, "follow_silence", 0.008, 10.0);
                     }});
  setters.push_back({"stop_deadline", [&](py::handle x) {
                       follow.stop_deadline = RangeArg(x, "stop_deadline", 1e-3, 1.0);
                     }});
  setters.push_back(
      {"stop_decel", [&](py::handle x) { follow.decel = RangeArg(x, "stop_decel", 0.1, 40.0); }});
  AddVerifySetters(*scene, o.verify, &setters);
  ApplyOptions(kwargs, setters, "export option");
  if (follow_tube > 0) {
    follow.tube = follow_tube;
    o.verify.follow_tube = follow;
  } else if (kwargs.contains("follow_silence") || kwargs.contains("stop_deadline") ||
             kwargs.contains("stop_decel")) {
    throw InputError("follow_silence, stop_deadline and stop_decel go with follow_tube");
  }
  if (kwargs.contains("start_tolerance") && (o.bare || !o.start_guard)) {
    throw InputError(std::string("start_tolerance with ") +
                     (o.bare ? "bare=True: a bare program" : "start_guard=False: the program") +
                     " has no start guard");
  }
  const PyTrajectory t = TrajectoryArg(trajectory, py_scene);
  ExportedProgram exported;
  {
    py::gil_scoped_release release;
    exported = ExportProgram(scene, t.file, o);
  }
  if (!exported.verified) {
    std::string message = "not verified";
    for (std::size_t i = 0; i < exported.report.violations.size(); ++i) {
      message += (i ? "; " : ": ") + exported.report.violations[i].message;
    }
    throw NotVerifiedError(message, VerifyReportJson(*scene, exported.report, o.verify));
  }
  return exported.text;
}

// ---- tasks -------------------------------------------------------------------------------------

struct PyTask {
  TaskSpec spec;
};

struct PyTaskResult {
  std::shared_ptr<const Scene> scene;
  TaskResultFile file;
  bool certified = false;
  std::string failure;
  nlohmann::ordered_json figures;  // per step: plan_ms, certify_ms
};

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

// ---- rendering ---------------------------------------------------------------------------------

#ifdef URPLAN_HAVE_RENDER

py::array_t<std::uint8_t> ImageArray(const Image& image) {
  py::array_t<std::uint8_t> out(
      {py::ssize_t{image.height}, py::ssize_t{image.width}, py::ssize_t{3}});
  std::copy(image.rgb.begin(), image.rgb.end(), out.mutable_data());
  return out;
}

Image ImageArg(py::handle obj) {
  const bool ok = py::isinstance<py::array_t<std::uint8_t>>(obj) &&
                  py::reinterpret_borrow<py::array>(obj).ndim() == 3 &&
                  py::reinterpret_borrow<py::array>(obj).shape(2) == 3;
  if (!ok) {
    std::string got = TypeName(obj);
    if (py::hasattr(obj, "shape")) got = ShapeText(py::tuple(obj.attr("shape")));
    if (py::hasattr(obj, "dtype")) got += " " + py::str(obj.attr("dtype")).cast<std::string>();
    throw InputError("image must be an array of shape (height, width, 3), dtype uint8, got " + got);
  }
  const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> a =
      py::reinterpret_borrow<py::array>(obj);
  Image image;
  image.height = static_cast<int>(a.shape(0));
  image.width = static_cast<int>(a.shape(1));
  image.rgb.assign(a.data(), a.data() + a.size());
  return image;
}

// The picture's options (width, height, camera, quality, trace), as render() takes them.
RenderOptions RenderOptionsArg(py::handle width_arg, py::handle height_arg,
                               const py::kwargs& kwargs, std::string* quality_out,
                               bool* trace_out) {
  RenderOptions ro;
  ro.width = static_cast<int>(IntArg(width_arg, "width", 16, 8192));
  ro.height = static_cast<int>(IntArg(height_arg, "height", 16, 8192));
  std::string quality = "auto";
  bool trace = true;
  ApplyOptions(
      kwargs,
      {{"camera", [&](py::handle v) { ro.camera.name = StringArg(v, "camera"); }},
       {"azimuth", [&](py::handle v) { ro.camera.azimuth = NumberArg(v, "azimuth"); }},
       {"elevation", [&](py::handle v) { ro.camera.elevation = NumberArg(v, "elevation"); }},
       {"distance",
        [&](py::handle v) { ro.camera.distance = RangeArg(v, "distance", 0.0, 1e6, true); }},
       {"lookat",
        [&](py::handle v) {
          const py::tuple shape = ShapeOf(v, "lookat", "(3,)");
          if (shape.size() != 1 || shape[0].cast<py::ssize_t>() != 3) {
            throw InputError("lookat must have shape (3,), got " + ShapeText(shape));
          }
          Eigen::Vector3d p;
          const py::sequence seq = py::reinterpret_borrow<py::sequence>(v);
          for (int i = 0; i < 3; ++i) p[i] = NumberArg(seq[i], "lookat[" + std::to_string(i) + "]");
          ro.camera.lookat = p;
        }},
       {"quality",
        [&](py::handle v) {
          quality = StringArg(v, "quality");
          if (quality != "auto" && quality != "high" && quality != "fast") {
            throw InputError("quality must be 'auto', 'high' or 'fast', got '" + quality + "'");
          }
        }},
       {"trace", [&](py::handle v) { trace = BoolArg(v, "trace"); }}},
      "render option");
  if (!ro.camera.name.empty() && ro.camera.free()) {
    throw InputError("camera names a model camera; the free camera options go without it");
  }
  *quality_out = quality;
  *trace_out = trace;
  return ro;
}

// What a picture shows: the arm at q, or a trajectory's overview (start, ghosts, goal, trace).
struct PictureRequest {
  bool overview = false;
  JointVector q = JointVector::Zero();
  Path path;
  MoveParameters move;
};

PictureRequest PictureArg(const std::shared_ptr<PyScene>& py_scene, py::handle what, bool deg) {
  PictureRequest out;
  out.overview = py::isinstance<PyTrajectory>(what);
  if (out.overview) {
    const PyTrajectory t = TrajectoryArg(what, py_scene);
    out.path = t.file.path;
    // Timed with its recorded movej parameters, as `urplan play` does.
    if (t.file.timing) {
      out.move.a = t.file.timing->move.a;
      out.move.v = t.file.timing->move.v;
      out.move.t = t.file.timing->move.t;
    }
  } else if (py::isinstance<py::str>(what) || py::hasattr(what, "__fspath__")) {
    throw InputError(
        "render takes a configuration or a Trajectory; read a file with "
        "load_trajectory(path, scene)");
  } else {
    out.q = Radians(JointsArg(what, "q"), deg);
  }
  return out;
}

// The picture on a renderer (the GIL released by the caller).
Image RenderPicture(const std::shared_ptr<const Scene>& scene, Renderer& renderer,
                    const PictureRequest& request, bool trace) {
  Overlay overlay;
  JointVector q = request.q;
  if (request.overview) {
    const Timeline timeline = Timeline::OfPath(request.path, request.move);
    if (trace) overlay.trace = TcpTrace(scene, timeline);
    AddOverviewGhosts(request.path, &overlay);
    q = request.path.front();
  }
  return renderer.Render(q, overlay);
}

py::array_t<std::uint8_t> RenderArg(py::handle scene_arg, py::handle what, py::handle width_arg,
                                    py::handle height_arg, const py::kwargs& kwargs) {
  const std::shared_ptr<PyScene> py_scene = SceneArg(scene_arg);
  const std::shared_ptr<const Scene>& scene = py_scene->scene();
  std::string quality;
  bool trace = true;
  py::kwargs options;
  bool deg = false;
  for (const auto& [key, value] : kwargs) {
    if (py::str(key).cast<std::string>() == "deg") {
      deg = BoolArg(value, "deg");
    } else {
      options[key] = value;
    }
  }
  RenderOptions ro = RenderOptionsArg(width_arg, height_arg, options, &quality, &trace);
  const PictureRequest request = PictureArg(py_scene, what, deg);
  Image image;
  {
    py::gil_scoped_release release;
    EglContext context;
    ro.high_quality =
        quality == "high" || (quality == "auto" && (!context.software() || request.overview));
    Renderer renderer(scene, ro, context);
    image = RenderPicture(scene, renderer, request, trace);
  }
  return ImageArray(image);
}

// urplan.Renderer: an EGL context and a renderer kept for many pictures (one thread at a time:
// each call makes the context current on its thread, under a lock).
class PyRenderer {
 public:
  PyRenderer(std::shared_ptr<PyScene> scene, RenderOptions options, const std::string& quality,
             bool trace)
      : scene_(std::move(scene)), trace_(trace) {
    py::gil_scoped_release release;
    context_ = std::make_unique<EglContext>();
    options.high_quality = quality == "high" || (quality == "auto" && !context_->software());
    renderer_ = std::make_unique<Renderer>(scene_->scene(), options, *context_);
    width_ = options.width;
    height_ = options.height;
  }
  py::array_t<std::uint8_t> Render(py::handle what, bool deg) {
    if (!renderer_) throw InputError("this Renderer was closed");
    const PictureRequest request = PictureArg(scene_, what, deg);
    Image image;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      context_->MakeCurrent();
      image = RenderPicture(scene_->scene(), *renderer_, request, trace_);
    }
    return ImageArray(image);
  }
  void Close() {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    if (context_) context_->MakeCurrent();
    renderer_.reset();
    context_.reset();
  }
  std::string RendererName() const { return context_ ? context_->renderer() : "closed"; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  std::shared_ptr<PyScene> scene_;
  bool trace_ = true;
  int width_ = 0, height_ = 0;
  std::mutex mutex_;
  std::unique_ptr<EglContext> context_;
  std::unique_ptr<Renderer> renderer_;
};

#endif  // URPLAN_HAVE_RENDER

// ---- errors ------------------------------------------------------------------------------------

void TranslateExceptions(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const py::error_already_set&) {
    throw;  // a Python exception on its way through: pybind11 restores it
  } catch (const py::builtin_exception&) {
    throw;  // pybind11's own (cast errors, stop_iteration): its translator maps them
  } catch (const NotVerifiedError& e) {
    py::object error = py::reinterpret_borrow<py::object>(g_not_verified)(e.what());
    error.attr("report") = ToPython(e.report);
    PyErr_SetObject(g_not_verified, error.ptr());
  } catch (const RenderError& e) {
    PyErr_SetString(g_render_error, e.what());
  } catch (const NetworkError& e) {
    PyErr_SetString(g_controller_error, e.what());
  } catch (const ArgumentTypeError& e) {
    PyErr_SetString(g_type_error, e.what());
  } catch (const MissingFileError& e) {
    PyErr_SetString(g_missing_file, e.what());
  } catch (const InputError& e) {
    PyErr_SetString(g_input_error, e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that the system refuses (the command line's wording).
    const std::string message = e.code().message() + ": '" + e.path1().string() + "'";
    PyErr_SetString(g_input_error, message.c_str());
  } catch (const MujocoError& e) {
    const std::string message = std::string("internal error in MuJoCo: ") + e.what();
    PyErr_SetString(g_error, message.c_str());
  } catch (const std::bad_alloc&) {
    PyErr_SetString(PyExc_MemoryError, "urplan: out of memory");
  } catch (const std::exception& e) {
    PyErr_SetString(g_error, (std::string("internal error: ") + e.what()).c_str());
  } catch (...) {
    PyErr_SetString(g_error, "internal error: an unknown C++ exception");
  }
}

// `bases`: one exception class, or a tuple of them.
PyObject* NewException(py::module_& m, const char* name, PyObject* bases, const char* doc) {
  const std::string qualified = std::string("urplan.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

void InitModule(py::module_& m) {
  m.doc() = "urplan's C++ library for Python; import urplan, not this module.";
  m.attr("__version__") = URPLAN_VERSION;
  // Arguments are taken as Python objects and converted here (so that a wrong type is
  // urplan.InputError): pybind11's signatures would read "handle"; each docstring's first
  // line gives the call instead, in CPython's text-signature form ("name(sig)\n--\n\n"), which
  // inspect.signature and help() read.
  py::options options;
  options.disable_function_signatures();

  g_error = NewException(m, "Error", PyExc_Exception,
                         "Anything urplan refuses or cannot do; the message says what and where.");
  g_input_error = NewException(
      m, "InputError",
      py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)).release().ptr(),
      "Bad input: a file, field, value or option (the command line's "
      "exit status 2), with the command line's message. A ValueError.");
  g_type_error = NewException(
      m, "ArgumentTypeError",
      py::make_tuple(py::handle(g_input_error), py::handle(PyExc_TypeError)).release().ptr(),
      "An argument of the wrong type (a TypeError and an InputError).");
  g_missing_file =
      NewException(m, "MissingFileError",
                   py::make_tuple(py::handle(g_input_error), py::handle(PyExc_FileNotFoundError))
                       .release()
                       .ptr(),
                   "A file that does not exist (a FileNotFoundError and an InputError).");
  g_render_error = NewException(m, "RenderError", g_input_error,
                                "Rendering cannot start or go on (no EGL display, a size the GL "
                                "cannot make); the message says what to install or change.");
  g_not_verified = NewException(m, "NotVerified", g_error,
                                "The motion could not be verified (export refuses it); .report "
                                "holds the verification report.");
  g_controller_error = NewException(
      m, "ControllerError",
      py::make_tuple(py::handle(g_error), py::handle(PyExc_ConnectionError)).release().ptr(),
      "The controller cannot be reached, timed out, or answered "
      "outside the RTDE protocol (the command line's exit status "
      "1, with its message).");
  py::register_exception_translator(&TranslateExceptions);

  py::class_<CheckResult>(m, "CheckResult", "What `urplan check` says about a configuration.")
      .def(py::pickle(
          [](const CheckResult& r) {
            return py::make_tuple(JointsArray(r.q), r.valid, r.within_limits, r.clearance,
                                  r.contacts, r.contact_distances, r.limit_violations);
          },
          [](const py::tuple& t) {
            if (t.size() != 7) throw InputError("a pickled CheckResult must hold 7 fields");
            CheckResult r;
            r.q = JointsArg(t[0], "q");
            r.valid = t[1].cast<bool>();
            r.within_limits = t[2].cast<bool>();
            r.clearance = t[3].cast<double>();
            r.contacts = t[4].cast<std::vector<std::pair<std::string, std::string>>>();
            r.contact_distances = t[5].cast<std::vector<double>>();
            r.limit_violations = t[6].cast<std::vector<std::string>>();
            return r;
          }))
      .def("__copy__", [](const CheckResult& r) { return r; })
      .def(
          "__deepcopy__", [](const CheckResult& r, py::dict) { return r; }, py::arg("memo"))
      .def_property_readonly(
          "q", [](const CheckResult& r) { return JointsArray(r.q); },
          "The configuration (radians), ndarray (6,).")
      .def_readonly("valid", &CheckResult::valid,
                    "Within the joint limits and no checked geom pair closer than the padding.")
      .def_readonly("within_limits", &CheckResult::within_limits)
      .def_readonly("clearance", &CheckResult::clearance,
                    "Smallest signed distance [m] between the arm and anything it can touch, "
                    "capped at 1 m (a lower bound).")
      .def_readonly("contacts", &CheckResult::contacts,
                    "The geom pairs closer than the padding, as (geom1, geom2) names.")
      .def_readonly("contact_distances", &CheckResult::contact_distances,
                    "Signed distance [m] of each contact (negative: penetration depth).")
      .def_readonly("limit_violations", &CheckResult::limit_violations,
                    "A message per joint outside its range.")
      .def("__bool__", [](const CheckResult& r) { return r.valid; })
      .def("__repr__", [](const CheckResult& r) {
        return "CheckResult(valid=" + std::string(r.valid ? "True" : "False") +
               ", within_limits=" + (r.within_limits ? "True" : "False") +
               ", clearance=" + py::repr(py::float_(r.clearance)).cast<std::string>() +
               ", contacts=" + py::repr(py::cast(r.contacts)).cast<std::string>() + ")";
      });

  py::class_<PyScene, std::shared_ptr<PyScene>>(
      m, "Scene",
      "Scene(path, tcp=None, joints=None, exclude=None): an MJCF or URDF model and its six-joint\n"
      "arm.\n\n"
      "exclude: body pairs ('A:B' or (A, B)) urplan does not check although MuJoCo collides them\n"
      "(URDF cannot say <contact><exclude>).\n"
      "tcp: the tool centre point, a site or BODY[:X,Y,Z] (default 'tcp'); joints: the arm's six\n"
      "hinge joints, base to tip (default: auto-detected). Raises urplan.InputError naming what\n"
      "is wrong with the file.")
      .def(py::init([](py::handle path, py::handle tcp, py::handle joints, py::handle exclude) {
             auto scene = PyScene::Load(FileArg(path, "path"),
                                        SceneOptionsArg(OptionalStringArg(tcp, "tcp"),
                                                        NamesArg(joints, "joints"), exclude));
             // A TCP asked for by name must be there (the scene's own default may be absent).
             if (!tcp.is_none() && !scene->scene()->has_tcp()) scene->scene()->tcp();
             return scene;
           }),
           py::arg("path"), py::arg("tcp") = py::none(), py::arg("joints") = py::none(),
           py::arg("exclude") = py::none(),
           "__init__(self, path, tcp=None, joints=None, exclude=None)\n--\n\n"
           "Loads the MJCF or URDF scene at path; tcp, joints and exclude as Scene's class doc.")
      // Value semantics: a pickle (multiprocessing) or a copy loads the same file with the same
      // options again, into a scene of its own.
      .def(py::pickle([](const PyScene& s) { return SceneState(s); },
                      [](const py::tuple& t) { return SceneFromState(t); }))
      .def("__copy__", [](const PyScene& s) { return SceneFromState(SceneState(s)); })
      .def(
          "__deepcopy__", [](const PyScene& s, py::dict) { return SceneFromState(SceneState(s)); },
          py::arg("memo"))
      .def_static(
          "from_xml",
          [](py::handle text, py::handle assets, py::handle tcp, py::handle joints,
             py::handle exclude) {
            const std::string xml = StringArg(text, "text");
            std::map<std::string, std::string> files;
            if (!assets.is_none()) {
              if (!py::isinstance<py::dict>(assets)) {
                throw ArgumentTypeError("assets must be a dict of file name -> str or bytes");
              }
              for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(assets)) {
                const std::string file = StringArg(key, "an asset's name");
                if (py::isinstance<py::bytes>(value)) {
                  files[file] = value.cast<py::bytes>();
                } else if (py::isinstance<py::str>(value)) {
                  files[file] = value.cast<std::string>();
                } else {
                  throw ArgumentTypeError("assets['" + file + "'] must be str or bytes, got " +
                                          TypeName(value));
                }
              }
            }
            const std::string path = SceneFromXml(xml, files);
            return PyScene::Load(path, SceneOptionsArg(OptionalStringArg(tcp, "tcp"),
                                                       NamesArg(joints, "joints"), exclude));
          },
          py::arg("text"), py::arg("assets") = py::none(), py::arg("tcp") = py::none(),
          py::arg("joints") = py::none(), py::arg("exclude") = py::none(),
          "from_xml(text, assets=None, tcp=None, joints=None, exclude=None)\n--\n\n"
          "Scene.from_xml(text, assets=None, ...) -> Scene: a scene from MJCF text. assets: the\n"
          "files it names (includes, meshes, textures), relative name -> str or bytes, such as\n"
          "urplan.data.assets('ur5') for the shipped UR5 ('ur5/ur5_common.xml' and\n"
          "'ur5/ur5_arm.xml'; MuJoCo 2.2 resolves every include relative to the model's\n"
          "folder). The text and assets are written, content-addressed, under urplan's scenes\n"
          "folder, so the scene is a file (its .path) like any other.")
      .def(
          "with_obstacles",
          [](const PyScene& self, py::handle obstacles) {
            if (!py::isinstance<py::sequence>(obstacles) || py::isinstance<py::str>(obstacles)) {
              throw ArgumentTypeError("obstacles must be a list of obstacle dicts");
            }
            std::vector<Obstacle> list;
            const py::sequence seq = py::reinterpret_borrow<py::sequence>(obstacles);
            for (std::size_t i = 0; i < py::len(seq); ++i) {
              list.push_back(ObstacleArg(seq[i], "obstacles[" + std::to_string(i) + "]"));
            }
            std::string path;
            {
              py::gil_scoped_release release;
              path = SceneWithObstacles(self.scene()->path(), list);
            }
            return PyScene::Load(path, self.scene()->options());
          },
          py::arg("obstacles"),
          "with_obstacles(self, obstacles)\n--\n\n"
          "with_obstacles(obstacles) -> Scene: a new scene, this one with the obstacles added\n"
          "(as `urplan scene add-box` and the others add them: named, checked, compiled); this\n"
          "one is unchanged. Each obstacle is a dict: {'type': 'box', 'pos': [x, y, z], 'size':\n"
          "[hx, hy, hz] (half extents), 'quat': [w, x, y, z]}, {'type': 'sphere', 'pos',\n"
          "'radius'}, {'type': 'capsule' or 'cylinder', 'from': [x, y, z], 'to', 'radius'};\n"
          "'name' optional (obstacle_N). Metres, the world frame.")
      .def(
          "add_box",
          [](const PyScene& self, py::handle pos, py::handle size, py::handle quat,
             py::handle name) {
            py::dict d;
            d["type"] = "box";
            d["pos"] = pos;
            d["size"] = size;
            if (!quat.is_none()) d["quat"] = quat;
            return WithOneObstacle(self, d, name);
          },
          py::arg("pos"), py::arg("size"), py::arg("quat") = py::none(),
          py::arg("name") = py::none(),
          "add_box(self, pos, size, quat=None, name=None)\n--\n\n"
          "add_box(pos, size, quat=None, name=None) -> Scene: with_obstacles of one box (size:\n"
          "half extents, metres; quat w, x, y, z).")
      .def(
          "add_sphere",
          [](const PyScene& self, py::handle pos, py::handle radius, py::handle name) {
            py::dict d;
            d["type"] = "sphere";
            d["pos"] = pos;
            d["radius"] = radius;
            return WithOneObstacle(self, d, name);
          },
          py::arg("pos"), py::arg("radius"), py::arg("name") = py::none(),
          "add_sphere(self, pos, radius, name=None)\n--\n\n"
          "add_sphere(pos, radius, name=None) -> Scene: with_obstacles of one sphere.")
      .def(
          "add_capsule",
          [](const PyScene& self, py::handle start, py::handle end, py::handle radius,
             py::handle name) {
            return WithSegmentObstacle(self, "capsule", start, end, radius, name);
          },
          py::arg("start"), py::arg("end"), py::arg("radius"), py::arg("name") = py::none(),
          "add_capsule(self, start, end, radius, name=None)\n--\n\n"
          "add_capsule(start, end, radius, name=None) -> Scene: with_obstacles of one capsule\n"
          "(the report's row [x1 y1 z1 x2 y2 z2 r]).")
      .def(
          "add_cylinder",
          [](const PyScene& self, py::handle start, py::handle end, py::handle radius,
             py::handle name) {
            return WithSegmentObstacle(self, "cylinder", start, end, radius, name);
          },
          py::arg("start"), py::arg("end"), py::arg("radius"), py::arg("name") = py::none(),
          "add_cylinder(self, start, end, radius, name=None)\n--\n\n"
          "add_cylinder(start, end, radius, name=None) -> Scene: with_obstacles of one cylinder\n"
          "(flat ends at start and end).")
      .def_property_readonly(
          "obstacles",
          [](const PyScene& self) {
            py::list out;
            for (const Obstacle& o : SceneObstacles(self.scene()->path())) {
              out.append(ObstacleDict(o));
            }
            return out;
          },
          "The obstacles in the scene's file (its worldbody's capsule, box, cylinder and sphere\n"
          "geoms), as with_obstacles takes them.")
      .def_property_readonly("path", [](const PyScene& s) { return s.scene()->path(); })
      .def_property_readonly(
          "joint_names",
          [](const PyScene& s) {
            const auto& n = s.scene()->joint_names();
            return std::vector<std::string>(n.begin(), n.end());
          },
          "The arm's six joints, base to tip.")
      .def_property_readonly(
          "lower", [](const PyScene& s) { return ReadOnly(JointsArray(s.scene()->lower())); },
          "Lower joint limits [rad] (unlimited hinges: -2 pi).")
      .def_property_readonly(
          "upper", [](const PyScene& s) { return ReadOnly(JointsArray(s.scene()->upper())); },
          "Upper joint limits [rad] (unlimited hinges: 2 pi).")
      .def_property_readonly(
          "tcp",
          [](const PyScene& s) -> py::object {
            if (!s.scene()->has_tcp()) return py::none();
            return py::str(s.scene()->tcp_name());
          },
          "The TCP as named, or None when the scene has none.")
      .def("check", Discarding(&CheckQuery), py::arg("q"), py::arg("padding") = 0.0,
           py::arg("deg") = false,
           "check(self, q, padding=0.0, deg=False)\n--\n\n"
           "check(q, padding=0.0) -> CheckResult: joint limits, contacts and clearance of a\n"
           "configuration (radians), as `urplan check`. With q of shape (N, 6): a dict of\n"
           "arrays 'valid', 'within_limits' (bool) and 'clearance' (N,), computed with the GIL\n"
           "released (Ctrl-C raises KeyboardInterrupt within 4096 rows). deg=True: q in degrees\n"
           "(and the limit messages). padding 0 is contact itself; plan() keeps 1 mm by default\n"
           "(its padding=0.001), so a configuration valid here may be closer than a plan allows:\n"
           "check(q, padding=0.001) asks what plan() asks.")
      .def("fk", Discarding(&FkQuery), py::arg("q"), py::arg("site") = py::none(),
           py::arg("deg") = false,
           "fk(self, q, site=None, deg=False)\n--\n\n"
           "fk(q, site=None) -> (pos, quat): the world pose of the TCP (or a site) at q\n"
           "(radians, within the limits), as `urplan fk`: pos [m] ndarray (3,), quat (w, x, y, z)\n"
           "ndarray (4,) with w >= 0. With q of shape (N, 6): pos (N, 3) and quat (N, 4), the GIL\n"
           "released. deg=True: q in degrees.")
      .def("pose", Discarding(&PoseQuery), py::arg("q"), py::arg("site") = py::none(),
           py::arg("deg") = false,
           "pose(self, q, site=None, deg=False)\n--\n\n"
           "pose(q, site=None) -> ndarray (6,): the TCP's (or a site's) pose at q as the pendant\n"
           "writes it, [x, y, z, rx, ry, rz] in the arm's base frame (metres, rotation vector in\n"
           "radians), as `urplan fk`'s \"pose\". With q of shape (N, 6): ndarray (N, 6), the\n"
           "GIL released. deg=True: q in degrees.")
      .def("ik", &IkQuery, py::arg("pose"), py::arg("site") = py::none(), py::arg("frame") = "base",
           py::arg("mm") = false, py::arg("near") = py::none(), py::arg("padding") = 0.0,
           py::arg("numeric") = false, py::arg("deg") = false,
           "ik(self, pose, site=None, frame='base', mm=False, near=None, padding=0.0, "
           "numeric=False, deg=False)\n--\n\n"
           "ik(pose, site=None, frame='base', mm=False, near=None, padding=0.0, numeric=False)\n"
           "-> dict: every joint configuration within the limits that puts the TCP (or a site) at\n"
           "pose (\"p[x,y,z,rx,ry,rz]\" or six numbers; frame 'base' or 'world'), as `urplan ik`:\n"
           "{'method', 'singular', 'solutions': [{'q', 'branch', 'valid', 'clearance',\n"
           "'contacts'}]}, collision-free ones first, then nearest `near` (default zeros).")
      .def("__repr__", [](const PyScene& s) {
        return "Scene(" + py::repr(py::str(s.scene()->path())).cast<std::string>() + ")";
      });

  py::class_<PyProblem>(m, "Problem", "A planning problem: a scene, a start and a goal.")
      // A pickle loads the same file again, with the scene's options (TCP, joints, exclusions).
      .def(py::pickle(
          [](const PyProblem& p) { return py::make_tuple(p.path, SceneState(*p.scene)); },
          [](const py::tuple& t) {
            if (t.size() != 2) throw InputError("a pickled Problem must hold 2 fields");
            const py::tuple scene = t[1].cast<py::tuple>();
            if (scene.size() != 4) throw InputError("a pickled Problem's scene must hold 4 fields");
            return LoadProblemArg(t[0].cast<std::string>(), scene[1].cast<std::string>(),
                                  scene[2].cast<std::vector<std::string>>(), scene[3]);
          }))
      .def_readonly("path", &PyProblem::path)
      .def_readonly("scene", &PyProblem::scene)
      .def_property_readonly(
          "start", [](const PyProblem& p) { return JointsArray(p.start); },
          "Start configuration [rad], ndarray (6,).")
      .def_property_readonly(
          "goal",
          [](const PyProblem& p) -> py::object {
            if (p.goal_pose) return py::none();
            return JointsArray(p.goal);
          },
          "Goal configuration [rad], ndarray (6,); None when the goal is a pose (goal_pose).")
      .def_property_readonly(
          "goal_pose",
          [](const PyProblem& p) -> py::object {
            if (!p.goal_pose) return py::none();
            py::dict d;
            d["pose"] =
                py::cast(std::vector<double>(p.goal_pose->pose.begin(), p.goal_pose->pose.end()));
            d["frame"] = ToString(p.goal_pose->frame);
            d["site"] = p.goal_pose->site.empty() ? py::object(py::none())
                                                  : py::object(py::str(p.goal_pose->site));
            d["branch"] = p.goal_branch;
            return d;
          },
          "The goal as a pose, {'pose': [x, y, z, rx, ry, rz] (metres), 'frame', 'site',\n"
          "'branch'}, which plan() takes as its goal; None when the goal is joint values.")
      .def("__repr__", [](const PyProblem& p) {
        return "Problem(" + py::repr(py::str(p.path)).cast<std::string>() + ")";
      });

  m.def(
      "load_problem",
      [](py::handle path, py::handle tcp, py::handle joints, py::handle exclude) {
        return LoadProblemArg(FileArg(path, "path"), OptionalStringArg(tcp, "tcp"),
                              NamesArg(joints, "joints"), exclude);
      },
      py::arg("path"), py::arg("tcp") = py::none(), py::arg("joints") = py::none(),
      py::arg("exclude") = py::none(),
      "load_problem(path, tcp=None, joints=None, exclude=None)\n--\n\n"
      "load_problem(path, tcp=None, joints=None, exclude=None) -> Problem: a problem JSON file\n"
      "(scene, start, goal); tcp and joints override the file's, exclude adds body pairs.");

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
  m.def("verify", &VerifyArg, py::arg("scene"), py::arg("trajectory"), py::arg("clearance") = 0.0,
        "verify(scene, trajectory, clearance=0.0, **options)\n--\n\n"
        "verify(scene, trajectory, clearance=0.0, **options) -> dict: the report `urplan verify`\n"
        "prints ('verified', 'min_clearance', 'min_clearance_at', 'segments', 'checks', 'blends',\n"
        "'duration_s', 'clearance_required', 'violations'; 'program' for a program). trajectory:\n"
        "a Trajectory, or a trajectory JSON or URScript program's path (a program with its own\n"
        "movej parameters). options: a, v, t, r, max_speed, max_accel; problem (a file), or\n"
        "start and goal, that the motion must begin and end at.");
  m.def(
      "export_urscript",
      [](py::handle scene, py::handle trajectory, const py::kwargs& kwargs) -> std::string {
        if (py::isinstance<PyTaskResult>(scene)) {
          if (!trajectory.is_none()) {
            throw ArgumentTypeError("export_urscript(task_result, **options) takes no trajectory");
          }
          return ExportTaskArg(scene.cast<const PyTaskResult&>(), kwargs);
        }
        if (trajectory.is_none())
          throw ArgumentTypeError("export_urscript(scene, trajectory): give the trajectory");
        return ExportArg(scene, trajectory, kwargs);
      },
      py::arg("scene"), py::arg("trajectory") = py::none(),
      "export_urscript(scene, trajectory=None, **options)\n--\n\n"
      "export_urscript(scene, trajectory, **options) -> str: the verified URScript program,\n"
      "as `urplan export` writes it. options: a, v, t, r, clearance, sleep, one_way, bare,\n"
      "start_guard (True), start_tolerance (0.01 rad), name, max_speed, max_accel, problem,\n"
      "start, goal, follow_tube (rad: certify send(follow=True)'s tube and its stop) with\n"
      "follow_silence (0.1 s), stop_deadline (0.05 s), stop_decel (4 rad/s^2). Raises NotVerified "
      "(with .report) when the motion cannot be verified.\n"
      "export_urscript(task_result, name='urplan_task', start_tolerance=0.01) -> str: a\n"
      "certified task's program (movej, movel, outputs, sleeps), re-certified and read back.");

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
  m.def(
      "arm_status",
      [](py::handle host, py::handle port, py::handle timeout) {
        StatusRequest request;
        request.host = StringArg(host, "host");
        request.port = static_cast<int>(IntArg(port, "port", 1, 65535));
        request.timeout = RangeArg(timeout, "timeout", 0.001, 600.0);
        StatusOutcome status;
        {
          py::gil_scoped_release release;
          status = ControllerStatus(request);
        }
        if (!status.read) throw NetworkError(status.error);
        return ToPython(status.report);
      },
      py::arg("host"), py::arg("port") = rtde::kDefaultPort, py::arg("timeout") = 2.0,
      "arm_status(host, port=30004, timeout=2.0)\n--\n\n"
      "arm_status(host, port=30004, timeout=2.0) -> dict: the arm's state read over the\n"
      "controller's RTDE interface, as `urplan status` prints it: 'controller_version',\n"
      "'actual_q' (rad), 'actual_q_deg', 'actual_TCP_pose' (x, y, z [m], rotation vector\n"
      "[rad]), 'runtime_state', 'robot_mode', 'safety_mode', 'program_running', 'messages'.\n"
      "Raises ControllerError when it cannot be read.");
  m.def(
      "send",
      [](py::handle program, py::handle host, const py::kwargs& kwargs) {
        SendRequest request;
        request.program = FileArg(program, "program");
        request.host = StringArg(host, "host");
        OptionSetters setters;
        auto integer = [&](const char* key, int* out, int lo, int hi) {
          setters.push_back({key, [key, out, lo, hi](py::handle x) {
                               *out = static_cast<int>(IntArg(x, key, lo, hi));
                             }});
        };
        auto real = [&](const char* key, double* out, double lo, double hi) {
          setters.push_back(
              {key, [key, out, lo, hi](py::handle x) { *out = RangeArg(x, key, lo, hi); }});
        };
        auto flag = [&](const char* key, bool* out) {
          setters.push_back({key, [key, out](py::handle x) { *out = BoolArg(x, key); }});
        };
        integer("port", &request.port, 1, 65535);
        integer("rtde_port", &request.rtde_port, 1, 65535);
        integer("dashboard_port", &request.dashboard_port, 1, 65535);
        integer("robot_api_port", &request.robot_api_port, 1, 65535);
        real("timeout", &request.timeout, 0.001, 600.0);
        real("tolerance", &request.tolerance, 0.0, kMaxStartTolerance);
        real("tube", &request.tube, 0.0, 1.0);
        real("tcp_tolerance", &request.tcp_tolerance, 1e-9, 1.0);
        real("tcp_tolerance_rad", &request.tcp_tolerance_rad, 1e-9, kPi);
        real("start_timeout", &request.start_timeout, 0.0, 3600.0);
        real("follow_silence", &request.follow_silence, 0.008, 10.0);
        real("stop_deadline", &request.stop_deadline, 1e-3, 1.0);
        flag("wait", &request.wait);
        flag("follow", &request.follow);
        flag("no_pose_check", &request.no_pose_check);
        flag("allow_old_controller", &request.allow_old_controller);
        flag("replace", &request.replace);
        setters.push_back(
            {"scene", [&request](py::handle x) { request.scene = FileArg(x, "scene"); }});
        ApplyOptions(kwargs, setters, "send option");
        SendOutcome r;
        {
          py::gil_scoped_release release;
          r = SendProgram(request);
        }
        for (const std::string& note : r.notes) {
          if (PyErr_WarnEx(PyExc_UserWarning, ("urplan.send: " + note).c_str(), 1) < 0) {
            throw py::error_already_set();
          }
        }
        if (!r.sent) throw NetworkError(r.refusal);
        py::dict out = ToPython(r.report);
        // The followed samples as arrays: t (n,), actual_q and target_q (n, 6), distance (n,).
        const py::ssize_t n = static_cast<py::ssize_t>(r.samples.size());
        py::array_t<double> t({n}), distance({n}), actual({n, py::ssize_t{kArmJoints}}),
            target({n, py::ssize_t{kArmJoints}});
        for (py::ssize_t i = 0; i < n; ++i) {
          const RunSample& s = r.samples[static_cast<std::size_t>(i)];
          t.mutable_at(i) = s.t;
          distance.mutable_at(i) = s.distance;
          for (int j = 0; j < kArmJoints; ++j) {
            actual.mutable_at(i, j) = s.actual_q[j];
            target.mutable_at(i, j) = s.target_q[j];
          }
        }
        py::dict log;
        log["t"] = t;
        log["actual_q"] = actual;
        log["target_q"] = target;
        log["distance"] = distance;
        out["log"] = log;
        out["completed"] = r.completed;
        out["failure"] = r.failure.empty() ? py::object(py::none()) : py::cast(r.failure);
        out["stop_sent"] = r.stop_sent;
        out["stop_confirmed"] = r.stop_confirmed;
        if (!r.stopped_by.empty()) {
          out["stop_travel"] = r.stop_travel;
          out["stop_certified_radius"] = r.stop_certified_radius;
        }
        if (r.StopUnconfirmed()) {
          if (PyErr_WarnEx(PyExc_RuntimeWarning,
                           "urplan.send: THE STOP WAS NOT CONFIRMED: the arm may still be moving; "
                           "stop it at the pendant",
                           1) < 0) {
            throw py::error_already_set();
          }
        }
        return out;
      },
      py::arg("program"), py::arg("host"),
      "send(program, host, **options)\n--\n\n"
      "send(program, host, **options) -> dict: sends an exported program as `urplan send`\n"
      "does and, unless wait=False, follows it until it has run: the report, with\n"
      "'completed', 'failure' (what the controller did, or None), 'stop_sent' and\n"
      "'stop_confirmed' (follow=True: a stop after a fault or a lost sight, and whether RTDE\n"
      "confirmed it; an unconfirmed stop also warns, RuntimeWarning) and 'log' (arrays t,\n"
      "actual_q, target_q, distance of the samples followed with follow=True). options:\n"
      "port (30002), rtde_port (30004), dashboard_port (29999), robot_api_port (80, PolyScope X),\n"
      "timeout (2.0), scene,\n"
      "tolerance, tube, tcp_tolerance (0.002 m), tcp_tolerance_rad (0.01), start_timeout,\n"
      "follow_silence and stop_deadline (the program's certified follow tube's: follow=True\n"
      "needs a program exported with follow_tube), replace (False: a paused program is\n"
      "refused),\n"
      "wait (True), follow (False), no_pose_check, allow_old_controller. Raises\n"
      "ControllerError when nothing was sent (the refusal says why), InputError for bad\n"
      "input.");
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

#ifdef URPLAN_HAVE_RENDER
  py::class_<PyRenderer>(
      m, "Renderer",
      "Renderer(scene, width=640, height=480, **camera): an EGL context and renderer kept for\n"
      "many pictures, each in milliseconds after the first (render() sets one up per call).\n"
      "One thread at a time. camera as render() takes it (azimuth, elevation, distance, lookat\n"
      "or camera=NAME; quality; trace).")
      .def(py::init([](py::handle scene_arg, py::handle width, py::handle height,
                       const py::kwargs& kwargs) {
             const std::shared_ptr<PyScene> scene = SceneArg(scene_arg);
             std::string quality;
             bool trace = true;
             const RenderOptions ro = RenderOptionsArg(width, height, kwargs, &quality, &trace);
             return std::make_unique<PyRenderer>(scene, ro, quality, trace);
           }),
           py::arg("scene"), py::arg("width") = 640, py::arg("height") = 480,
           "__init__(self, scene, width=640, height=480, **camera)\n--\n\n"
           "Sets up the EGL context and the renderer for the scene's model.")
      .def(
          "render",
          [](PyRenderer& r, py::handle what, py::handle deg) {
            return r.Render(what, BoolArg(deg, "deg"));
          },
          py::arg("q_or_trajectory"), py::arg("deg") = false,
          "render(self, q_or_trajectory, deg=False)\n--\n\n"
          "render(q_or_trajectory, deg=False) -> ndarray (height, width, 3) uint8: the arm at q\n"
          "(degrees with deg=True), or a trajectory's overview picture, as urplan.render.")
      .def("close", &PyRenderer::Close, "close(self)\n--\n\nReleases the EGL context.")
      .def_property_readonly("width", &PyRenderer::width)
      .def_property_readonly("height", &PyRenderer::height)
      .def_property_readonly("renderer", &PyRenderer::RendererName,
                             "The OpenGL renderer (e.g. llvmpipe, a GPU's name).")
      .def(
          "__enter__", [](PyRenderer& r) -> PyRenderer& { return r; },
          py::return_value_policy::reference)
      .def("__exit__", [](PyRenderer& r, py::args) { r.Close(); });
  m.def("render", &RenderArg, py::arg("scene"), py::arg("q_or_trajectory"), py::arg("width") = 640,
        py::arg("height") = 480,
        "render(scene, q_or_trajectory, width=640, height=480, **camera)\n--\n\n"
        "render(scene, q_or_trajectory, width=640, height=480, **camera) -> ndarray (height,\n"
        "width, 3) uint8: the arm at q, or a trajectory's overview picture (as `urplan play\n"
        "--image`: start, ghosts, goal, TCP trace). camera: azimuth, elevation [deg], distance\n"
        "[m], lookat (x, y, z), or camera=NAME; quality 'auto' | 'high' | 'fast'; trace;\n"
        "deg=True for q in degrees. Sets up an EGL context per call: urplan.Renderer keeps one.");
  m.def(
      "encode_png",
      [](py::handle image, py::handle level) {
        Image img = ImageArg(image);
        const int l = static_cast<int>(IntArg(level, "level", 0, 9));
        std::string bytes;
        {
          py::gil_scoped_release release;
          bytes = EncodePng(img, l);
        }
        return py::bytes(bytes);
      },
      py::arg("image"), py::arg("level") = 6,
      "encode_png(image, level=6)\n--\n\n"
      "encode_png(image, level=6) -> bytes: a PNG of an (h, w, 3) uint8 image (libpng).");
  m.def(
      "write_png",
      [](py::handle path, py::handle image) {
        const std::string file = FileArg(path, "path");
        // A folder that is not there is the OSError it would be in Python (FileNotFoundError).
        const std::filesystem::path folder = std::filesystem::path(file).parent_path();
        if (!folder.empty() && !std::filesystem::is_directory(folder)) {
          throw MissingFileError(file + ": the folder " + folder.string() + " does not exist");
        }
        Image img = ImageArg(image);
        py::gil_scoped_release release;
        WriteFileAtomically(file, EncodePng(img, 6));
      },
      py::arg("path"), py::arg("image"),
      "write_png(path, image)\n--\n\n"
      "write_png(path, image): writes an (h, w, 3) uint8 image as a PNG file (whole or not at "
      "all).");
  m.attr("have_render") = true;
#else
  m.attr("have_render") = false;
#endif
}

}  // namespace
}  // namespace urplan::python

PYBIND11_MODULE(_urplan, m) { urplan::python::InitModule(m); }
