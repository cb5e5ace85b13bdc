// Scenes (loaded, and built in code: src/app/scene_code.h), their checks, forward and inverse
// kinematics and poses, and planning problems.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "python/module/bindings.h"
#include "src/app/check.h"
#include "src/app/ik.h"
#include "src/app/scene_code.h"
#include "src/core/joint_input.h"
#include "src/model/mujoco_handlers.h"
#include "src/model/problem.h"

namespace urplan::python {

// A urplan.Scene argument (any other object is bad input, not pybind11's TypeError).
std::shared_ptr<PyScene> SceneArg(py::handle obj, const std::string& name) {
  if (!py::isinstance<PyScene>(obj)) {
    throw InputError(name + " must be a urplan.Scene, got " + TypeName(obj));
  }
  return obj.cast<std::shared_ptr<PyScene>>();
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

namespace {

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
    throw InputError(name + ": 'type' must be 'box', 'sphere', 'capsule', 'cylinder' or 'mesh'");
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
                     "' is none of 'box', 'sphere', 'capsule', 'cylinder', 'mesh'");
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

// A mesh's vertices: an array-like of shape (N, 3), N >= 4, every value finite.
std::vector<Eigen::Vector3d> VerticesArg(py::handle obj, const std::string& name) {
  const py::tuple shape = ShapeOf(obj, name, "(N, 3)");
  if (shape.size() != 2 || shape[1].cast<py::ssize_t>() != 3) {
    throw InputError(name + " must be vertices of shape (N, 3) or an STL file's path, got " +
                     ShapeText(shape));
  }
  const py::ssize_t n = shape[0].cast<py::ssize_t>();
  if (static_cast<std::size_t>(n) < kMinMeshVertices) {
    throw InputError(name + ": " + std::to_string(n) + " vertices; a mesh needs at least " +
                     std::to_string(kMinMeshVertices) + " (not all in one plane)");
  }
  if (const py::array raw = py::array::ensure(obj); raw && raw.dtype().kind() == 'c') {
    throw ArgumentTypeError(name + " holds complex numbers; give real ones");
  }
  const py::array_t<double, py::array::c_style | py::array::forcecast> a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) throw ArgumentTypeError(name + " must be an array of numbers");
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (int j = 0; j < 3; ++j) {
      const double x = a.data()[3 * i + j];
      if (!std::isfinite(x)) {
        throw InputError(name + "[" + std::to_string(i) + ", " + std::to_string(j) +
                         "] is not a finite number");
      }
      out[i][j] = x;
    }
  }
  if (!SpansSolid(out)) {
    throw InputError(name + ": the vertices lie in one plane (or on a line); MuJoCo makes no " +
                     "hull of them");
  }
  return out;
}

// {"type": "mesh", "mesh": vertices (N, 3) or an STL file's path, "pos", "quat"?, "name"?}.
MeshObstacle MeshObstacleArg(const py::dict& d, const std::string& name) {
  const std::set<std::string> keys = {"type", "name", "mesh", "pos", "quat"};
  for (const auto& [key, value] : d) {
    const std::string k = py::str(key);
    if (!keys.count(k)) throw InputError(name + ": '" + k + "' is not a field of a mesh");
  }
  auto need = [&](const char* key) {
    if (!d.contains(key)) throw InputError(name + ": a mesh needs '" + key + "'");
    return d[key];
  };
  MeshObstacle m;
  if (d.contains("name")) m.name = StringArg(d["name"], name + "['name']");
  const py::object mesh = need("mesh");
  if (py::isinstance<py::str>(mesh) || py::hasattr(mesh, "__fspath__")) {
    m.file = FileArg(mesh, name + "['mesh']");
    std::string ext = std::filesystem::path(m.file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext != ".stl") {
      throw InputError(name + "['mesh']: '" + m.file + "' is not an STL file (.stl)");
    }
    if (!std::filesystem::is_regular_file(m.file)) {
      throw MissingFileError(name + "['mesh']: no file '" + m.file + "'");
    }
  } else {
    m.vertices = VerticesArg(mesh, name + "['mesh']");
  }
  m.pos = FixedArg<3>(need("pos"), name + "['pos']");
  if (d.contains("quat")) {
    m.quat = FixedArg<4>(d["quat"], name + "['quat']");
    if (!(m.quat.norm() > 1e-9)) throw InputError(name + "['quat'] is no rotation (all 0)");
  }
  return m;
}

bool IsMeshDict(py::handle obj) {
  if (!py::isinstance<py::dict>(obj)) return false;
  const py::dict d = py::reinterpret_borrow<py::dict>(obj);
  return d.contains("type") && py::isinstance<py::str>(d["type"]) &&
         d["type"].cast<std::string>() == "mesh";
}

py::dict MeshDict(const MeshObstacle& m) {
  py::dict d;
  d["name"] = m.name;
  d["type"] = "mesh";
  if (m.file.empty()) {
    py::list vertices;
    for (const Eigen::Vector3d& v : m.vertices) vertices.append(py::make_tuple(v[0], v[1], v[2]));
    d["mesh"] = vertices;
  } else {
    d["mesh"] = m.file;
  }
  d["pos"] = py::make_tuple(m.pos[0], m.pos[1], m.pos[2]);
  d["quat"] = py::make_tuple(m.quat[0], m.quat[1], m.quat[2], m.quat[3]);
  return d;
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

// What `urplan check` says about one configuration.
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

}  // namespace

PoseTarget PoseTargetArg(py::handle pose, py::handle frame, py::handle mm, py::handle site,
                         const std::string& name) {
  PoseTarget target;
  target.pose = PoseArg(pose, name, BoolArg(mm, "mm"));
  target.frame = ParsePoseFrame(StringArg(frame, "frame"), "frame");
  if (const auto s = OptionalStringArg(site, "site")) target.site = *s;
  return target;
}

namespace {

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

}  // namespace

void BindScene(py::module_& m) {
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
            std::vector<MeshObstacle> meshes;
            const py::sequence seq = py::reinterpret_borrow<py::sequence>(obstacles);
            for (std::size_t i = 0; i < py::len(seq); ++i) {
              const std::string at = "obstacles[" + std::to_string(i) + "]";
              if (IsMeshDict(seq[i])) {
                meshes.push_back(MeshObstacleArg(seq[i].cast<py::dict>(), at));
              } else {
                list.push_back(ObstacleArg(seq[i], at));
              }
            }
            std::string path;
            {
              py::gil_scoped_release release;
              // The meshes after the other obstacles (src/app/scene_code.h: SceneWithMeshes).
              path = meshes.empty() || !list.empty()
                         ? SceneWithObstacles(self.scene()->path(), list)
                         : self.scene()->path();
              if (!meshes.empty()) path = SceneWithMeshes(path, meshes);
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
          "{'type': 'mesh', 'mesh': vertices (N, 3) or an STL file's path, 'pos', 'quat'}\n"
          "(add_mesh); 'name' optional (obstacle_N, mesh_N). Metres, the world frame.")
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
      .def(
          "add_mesh",
          [](const PyScene& self, py::handle mesh, py::handle pos, py::handle quat,
             py::handle name) {
            py::dict d;
            d["type"] = "mesh";
            d["mesh"] = mesh;
            d["pos"] = pos;
            if (!quat.is_none()) d["quat"] = quat;
            return WithOneObstacle(self, d, name);
          },
          py::arg("mesh"), py::arg("pos"), py::arg("quat") = py::none(),
          py::arg("name") = py::none(),
          "add_mesh(self, mesh, pos, quat=None, name=None)\n--\n\n"
          "add_mesh(mesh, pos, quat=None, name=None) -> Scene: with_obstacles of one mesh: mesh\n"
          "is its vertices, an (N, 3) array-like (N >= 4, metres, in the mesh's frame), written\n"
          "into the scene as a mesh asset, or an STL file's path (copied beside the scene); the\n"
          "geom at pos, turned by quat (w, x, y, z). MuJoCo collides a mesh as the convex hull\n"
          "of its vertices: a concave shape blocks its hull. Vertices all in one plane raise\n"
          "InputError (MuJoCo cannot make a hull of them).")
      .def_property_readonly(
          "obstacles",
          [](const PyScene& self) {
            py::list out;
            for (const Obstacle& o : SceneObstacles(self.scene()->path())) {
              out.append(ObstacleDict(o));
            }
            for (const MeshObstacle& m : SceneMeshObstacles(self.scene()->path())) {
              out.append(MeshDict(m));
            }
            return out;
          },
          "The obstacles in the scene's file (its worldbody's capsule, box, cylinder and sphere\n"
          "geoms, then its mesh geoms), as with_obstacles takes them.")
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
}

}  // namespace urplan::python
