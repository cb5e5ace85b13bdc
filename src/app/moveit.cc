#include "src/app/moveit.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "src/edit/mjcf_file.h"
#include "src/edit/new_scene.h"
#include "src/edit/scene_parts.h"
#include "src/model/moveit_yaml.h"
#include "src/model/mujoco_handlers.h"
#include "src/model/mujoco_ptr.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

using namespace moveit_yaml;
using Object = MoveItScene::Object;

// shape_msgs/SolidPrimitive's type: its number or name.
std::string PrimitiveType(const YAML::Node& n, const Where& w) {
  if (!n || !n.IsScalar()) w.Fail("expected a primitive type (box, sphere, cylinder, cone or 1-4)");
  std::string t = n.as<std::string>();
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t == "1") return "box";
  if (t == "2") return "sphere";
  if (t == "3") return "cylinder";
  if (t == "4") return "cone";
  if (t == "box" || t == "sphere" || t == "cylinder" || t == "cone") return t;
  w.Fail("unknown primitive type '" + n.as<std::string>() +
         "' (box, sphere, cylinder, cone or 1-4, as shape_msgs/SolidPrimitive numbers them)");
}

Obstacle Primitive(const std::string& type, const std::vector<double>& d,
                   const Eigen::Isometry3d& pose, const std::string& name, const Where& w) {
  auto need = [&](std::size_t n, const char* what) {
    if (d.size() != n) {
      (w / "dimensions")
          .Fail("a " + type + " has " + std::to_string(n) + " dimensions (" + what + "), got " +
                std::to_string(d.size()));
    }
  };
  Obstacle o;
  o.name = name;
  if (type == "box") {
    need(3, "x, y, z: full sizes");
    o.type = ObstacleType::kBox;
    o.pos = pose.translation();
    o.size = Eigen::Vector3d(d[0], d[1], d[2]) / 2;
    const Eigen::Quaterniond q(pose.linear());
    o.quat = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  } else if (type == "sphere") {
    need(1, "radius");
    o.type = ObstacleType::kSphere;
    o.pos = pose.translation();
    o.radius = d[0];
  } else if (type == "cylinder") {
    need(2, "height, radius");
    o.type = ObstacleType::kCylinder;
    const Eigen::Vector3d axis = pose.linear().col(2) * (d[0] / 2);
    o.from = pose.translation() - axis;
    o.to = pose.translation() + axis;
    o.radius = d[1];
  } else {
    w.Fail(
        "a cone: MuJoCo 2.2 has no cone geom; replace it with a cylinder of its height and "
        "base radius, which contains it");
  }
  CheckObstacle(o, w.file + ": " + w.key);
  return o;
}

// A mesh's vertices and triangles: at least 4 vertices not in one plane, indices in range.
void CheckMesh(const MoveItScene::Mesh& m, const Where& w) {
  const std::size_t n = m.vertices.size();
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    for (const int i : m.triangles[t]) {
      if (i < 0 || static_cast<std::size_t>(i) >= n) {
        ((w / "triangles")[t] / "vertex_indices")
            .Fail("vertex index " + std::to_string(i) + " out of range (the mesh has " +
                  std::to_string(n) + " vertices)");
      }
    }
  }
  bool flat = n < 4;
  if (!flat) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& v : m.vertices) mean += v;
    mean /= static_cast<double>(n);
    Eigen::MatrixXd centred(n, 3);
    for (std::size_t i = 0; i < n; ++i) centred.row(i) = (m.vertices[i] - mean).transpose();
    const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
    flat = !(s[2] > 1e-9 * std::max(1.0, s[0]));
  }
  if (flat) {
    (w / "vertices")
        .Fail("a degenerate mesh: " + std::to_string(n) +
              " vertices, expected at least 4 not in one plane (MuJoCo collides a mesh's "
              "convex hull, which needs volume)");
  }
}

// The plane a x + b y + c z + d = 0 as a frame: origin on the plane, z along (a, b, c).
Eigen::Isometry3d PlaneFrame(const std::vector<double>& coef, const Where& w) {
  if (coef.size() != 4) {
    w.Fail("a plane has 4 coefficients [a, b, c, d] (a x + b y + c z + d = 0), got " +
           std::to_string(coef.size()));
  }
  const Eigen::Vector3d n(coef[0], coef[1], coef[2]);
  if (!(n.norm() > 1e-12)) w.Fail("a plane's normal (a, b, c) must not be zero");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n.normalized())
                   .toRotationMatrix();
  t.translation() = -coef[3] / n.squaredNorm() * n;
  return t;
}

std::string Text(const YAML::Node& n, const Where& w) {
  if (!n || !n.IsScalar()) w.Fail("expected a name");
  return n.as<std::string>();
}

bool Bool(const YAML::Node& n, const Where& w) {
  if (!n || !n.IsScalar()) w.Fail("expected true or false");
  const std::string t = n.as<std::string>();
  if (t == "1") return true;
  if (t == "0") return false;
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    w.Fail("expected true or false, got '" + t + "'");
  }
}

std::vector<std::string> Names(const YAML::Node& n, const Where& w) {
  std::vector<std::string> out;
  if (!n) return out;
  if (!n.IsSequence()) w.Fail("expected a list of names");
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(Text(n[i], w[i]));
  return out;
}

// shape_msgs/Mesh: inline triangles and vertices; or, as some tools write it, a `resource` file
// with a `scale` (or `dimensions`).
MoveItScene::Mesh ReadMesh(const YAML::Node& n, const Where& w) {
  if (!n || !n.IsMap()) w.Fail("expected a mesh {triangles, vertices} or {resource}");
  MoveItScene::Mesh m;
  if (n["resource"]) {
    m.resource = Text(n["resource"], w / "resource");
    for (const char* key : {"scale", "dimensions"}) {
      if (!n[key]) continue;
      const std::vector<double> s = Numbers(n[key], w / key);
      if (s.size() != 3 || !(s[0] > 0 && s[1] > 0 && s[2] > 0)) {
        (w / key).Fail("expected 3 positive scale factors [x, y, z]");
      }
      m.scale = Eigen::Vector3d(s[0], s[1], s[2]);
    }
    return m;
  }
  const YAML::Node vertices = n["vertices"], triangles = n["triangles"];
  if (!vertices || !vertices.IsSequence()) (w / "vertices").Fail("expected a list of points");
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    m.vertices.push_back(Point(vertices[i], (w / "vertices")[i]));
  }
  if (triangles) {
    if (!triangles.IsSequence()) (w / "triangles").Fail("expected a list of triangles");
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      const Where tw = (w / "triangles")[t];
      const YAML::Node idx = triangles[t].IsMap() ? triangles[t]["vertex_indices"] : triangles[t];
      const Where iw = triangles[t].IsMap() ? tw / "vertex_indices" : tw;
      const std::vector<double> v = Numbers(idx, iw);
      if (v.size() != 3) {
        iw.Fail("a triangle has 3 vertex indices, got " + std::to_string(v.size()));
      }
      std::array<int, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        if (v[k] != std::floor(v[k])) iw.Fail("vertex indices are whole numbers");
        tri[k] = v[k] < 0 || v[k] > 1e9 ? -1 : static_cast<int>(v[k]);
      }
      m.triangles.push_back(tri);
    }
  }
  CheckMesh(m, w);
  return m;
}

// One moveit_msgs/CollisionObject's shapes, appended to *out; false for a REMOVE.
bool ReadObject(const YAML::Node& o, const Where& w, const std::string& fallback_id,
                std::vector<Object>* out, std::vector<std::string>* notes, bool planes_allowed) {
  if (!o || !o.IsMap()) w.Fail("expected a collision object");
  const std::string id = o["id"] ? Text(o["id"], w / "id") : fallback_id;
  const std::string frame = o["header"] && o["header"]["frame_id"]
                                ? Text(o["header"]["frame_id"], w / "header.frame_id")
                                : "";
  if (o["operation"] && o["operation"].IsScalar()) {
    const std::string op = o["operation"].as<std::string>();
    if (op == "1" || op == "remove" || op == "REMOVE") {
      notes->push_back(w.file + ": " + w.key + " '" + id + "': a REMOVE, skipped");
      return false;
    }
  }
  const Eigen::Isometry3d object_pose = PoseOf(o["pose"], w / "pose");
  // Each list of shapes with its list of poses, one each.
  auto list = [&](const char* shapes, const char* poses) {
    const YAML::Node s = o[shapes], p = o[poses];
    if (!s) return std::size_t{0};
    if (!s.IsSequence()) (w / shapes).Fail("expected a list");
    if (!p || !p.IsSequence() || p.size() != s.size()) {
      (w / poses).Fail("expected one pose per entry of " + std::string(shapes) + " (" +
                       std::to_string(s.size()) + "), got " +
                       std::to_string(p && p.IsSequence() ? p.size() : 0));
    }
    return static_cast<std::size_t>(s.size());
  };
  const std::size_t np = list("primitives", "primitive_poses"), nm = list("meshes", "mesh_poses"),
                    nl = list("planes", "plane_poses");
  const std::size_t total = np + nm + nl;
  std::size_t k = 0;
  auto name = [&]() { return total == 1 ? id : id + "_" + std::to_string(k++); };
  for (std::size_t i = 0; i < np; ++i) {
    const Where pw = (w / "primitives")[i];
    const YAML::Node prim = o["primitives"][i];
    if (!prim.IsMap()) pw.Fail("expected a primitive {type, dimensions}");
    const std::string type = PrimitiveType(prim["type"], pw / "type");
    const std::vector<double> d = Numbers(prim["dimensions"], pw / "dimensions");
    const Eigen::Isometry3d pose =
        object_pose * PoseOf(o["primitive_poses"][i], (w / "primitive_poses")[i]);
    Object part;
    part.frame = frame;
    part.id = id;
    part.where = pw.key;
    part.obstacle = Primitive(type, d, pose, name(), pw);
    out->push_back(part);
  }
  for (std::size_t i = 0; i < nm; ++i) {
    Object part;
    part.frame = frame;
    part.id = id;
    part.kind = Object::Kind::kMesh;
    part.where = ((w / "meshes")[i]).key;
    part.mesh = ReadMesh(o["meshes"][i], (w / "meshes")[i]);
    part.pose = object_pose * PoseOf(o["mesh_poses"][i], (w / "mesh_poses")[i]);
    part.obstacle.name = name();
    out->push_back(part);
  }
  for (std::size_t i = 0; i < nl; ++i) {
    const Where lw = (w / "planes")[i];
    if (!planes_allowed) {
      lw.Fail("a plane cannot be attached (MuJoCo's plane is a half-space of the world)");
    }
    const YAML::Node plane = o["planes"][i];
    const YAML::Node coef = plane.IsMap() ? plane["coef"] : plane;
    Object part;
    part.frame = frame;
    part.id = id;
    part.kind = Object::Kind::kPlane;
    part.where = lw.key;
    part.pose = object_pose * PoseOf(o["plane_poses"][i], (w / "plane_poses")[i]) *
                PlaneFrame(Numbers(coef, plane.IsMap() ? lw / "coef" : lw), lw / "coef");
    part.obstacle.name = name();
    out->push_back(part);
  }
  return true;
}

MoveItScene::CollisionMatrix ReadMatrix(const YAML::Node& n, const Where& w) {
  MoveItScene::CollisionMatrix acm;
  if (!n) return acm;
  if (!n.IsMap()) w.Fail("expected an allowed collision matrix {entry_names, entry_values}");
  acm.names = Names(n["entry_names"], w / "entry_names");
  const YAML::Node values = n["entry_values"];
  const std::size_t count = values && values.IsSequence() ? values.size() : 0;
  if ((values && !values.IsSequence()) || count != acm.names.size()) {
    (w / "entry_values")
        .Fail("expected one entry per name (" + std::to_string(acm.names.size()) + "), got " +
              std::to_string(count));
  }
  for (std::size_t i = 0; i < count; ++i) {
    const Where ew = (w / "entry_values")[i] / "enabled";
    const YAML::Node enabled = values[i].IsMap() ? values[i]["enabled"] : YAML::Node();
    if (!enabled || !enabled.IsSequence() || enabled.size() != acm.names.size()) {
      ew.Fail("expected " + std::to_string(acm.names.size()) + " true/false values, one per name");
    }
    std::vector<bool> row;
    for (std::size_t j = 0; j < enabled.size(); ++j) row.push_back(Bool(enabled[j], ew[j]));
    acm.allowed.push_back(row);
  }
  const std::vector<std::string> names = Names(n["default_entry_names"], w / "default_entry_names");
  const YAML::Node dv = n["default_entry_values"];
  const std::size_t dcount = dv && dv.IsSequence() ? dv.size() : 0;
  if ((dv && !dv.IsSequence()) || dcount != names.size()) {
    (w / "default_entry_values")
        .Fail("expected one value per default entry name (" + std::to_string(names.size()) +
              "), got " + std::to_string(dcount));
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    acm.defaults[names[i]] = Bool(dv[i], (w / "default_entry_values")[i]);
  }
  return acm;
}

bool LooksLikeSceneText(const std::string& path) {
  const std::filesystem::path p(path);
  if (p.extension() == ".scene") return true;
  if (p.extension() == ".yaml" || p.extension() == ".yml") return false;
  // By content: a .scene file's second non-empty line starts an object ("* id") or ends it.
  const std::string text = ReadFileBytes(path);
  std::size_t at = text.find('\n');
  while (at != std::string::npos && at + 1 < text.size() && text[at + 1] == '\n') ++at;
  return at != std::string::npos && at + 1 < text.size() &&
         (text.compare(at + 1, 2, "* ") == 0 || text.compare(at + 1, 1, ".") == 0);
}

}  // namespace

MoveItScene ReadMoveItScene(const std::string& path) {
  if (LooksLikeSceneText(path)) return ReadMoveItSceneText(path);
  const YAML::Node doc = Load(path);
  MoveItScene out;
  if (!doc["world"] && !doc["robot_state"]) {
    throw InputError(path +
                     ": not a planning scene (moveit_msgs/PlanningScene has world and "
                     "robot_state)");
  }
  const YAML::Node state = doc["robot_state"];
  if (state && state["joint_state"]) {
    out.robot_state = JointState(state["joint_state"], Where{path, "robot_state.joint_state"});
    out.has_robot_state = !out.robot_state.empty();
  }
  if (state && state["attached_collision_objects"]) {
    const YAML::Node list = state["attached_collision_objects"];
    const Where lw{path, "robot_state.attached_collision_objects"};
    if (!list.IsSequence()) lw.Fail("expected a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Where aw = lw[i];
      if (!list[i].IsMap()) aw.Fail("expected an attached collision object {link_name, object}");
      MoveItScene::Attached a;
      a.link = Text(list[i]["link_name"], aw / "link_name");
      a.where = aw.key;
      a.touch_links = Names(list[i]["touch_links"], aw / "touch_links");
      if (!ReadObject(list[i]["object"], aw / "object", "attached" + std::to_string(i), &a.parts,
                      &out.notes, false)) {
        continue;
      }
      a.id = a.parts.empty() ? (list[i]["object"]["id"] ? list[i]["object"]["id"].as<std::string>()
                                                        : "attached" + std::to_string(i))
                             : a.parts[0].id;
      if (a.parts.empty()) {
        out.notes.push_back(path + ": " + aw.key + " '" + a.id + "' has no shapes, skipped");
        continue;
      }
      out.attached.push_back(a);
    }
  }
  out.acm = ReadMatrix(doc["allowed_collision_matrix"], Where{path, "allowed_collision_matrix"});
  const YAML::Node objects = doc["world"] ? doc["world"]["collision_objects"] : YAML::Node();
  if (!objects || objects.IsNull()) return out;  // YAML::Node() is a null node, not undefined
  if (!objects.IsSequence()) Where{path, "world.collision_objects"}.Fail("expected a list");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    ReadObject(objects[i], Where{path, "world.collision_objects"}[i], "object" + std::to_string(i),
               &out.objects, &out.notes, true);
  }
  return out;
}

namespace {

// MoveIt's .scene text, token by token with line numbers.
class SceneText {
 public:
  explicit SceneText(const std::string& path) : path_(path) {
    const std::string text = ReadFileBytes(path);
    std::size_t at = 0;
    while (at <= text.size()) {
      std::size_t end = text.find('\n', at);
      if (end == std::string::npos) end = text.size();
      std::string line = text.substr(at, end - at);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(line);
      at = end + 1;
    }
  }
  [[noreturn]] void Fail(const std::string& what) const { FailAt(line_ + 1, what); }
  [[noreturn]] void FailAt(std::size_t line, const std::string& what) const {
    throw InputError(path_ + ": line " + std::to_string(line) + ": " + what);
  }
  std::size_t line() const { return line_ + 1; }
  const std::vector<std::string>& lines() const { return lines_; }
  // The next whitespace-separated token; fails at the end of the file.
  std::string Next(const std::string& what) {
    while (line_ < lines_.size()) {
      const std::string& l = lines_[line_];
      while (col_ < l.size() && std::isspace(static_cast<unsigned char>(l[col_]))) ++col_;
      if (col_ < l.size()) {
        const std::size_t b = col_;
        while (col_ < l.size() && !std::isspace(static_cast<unsigned char>(l[col_]))) ++col_;
        return l.substr(b, col_ - b);
      }
      ++line_;
      col_ = 0;
    }
    // At the end: the last line that holds anything.
    line_ = lines_.empty() ? 0 : lines_.size() - 1;
    while (line_ > 0 && lines_[line_].find_first_not_of(" \t") == std::string::npos) --line_;
    Fail("expected " + what + ", but the file ends (a .scene file ends with a line '.')");
  }
  double Number(const std::string& what) {
    const std::string t = Next(what);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(v)) {
      Fail("expected " + what + " (a number), got '" + t + "'");
    }
    return v;
  }
  std::size_t Count(const std::string& what) {
    const std::string t = Next(what);
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) {
      Fail("expected " + what + " (a whole number), got '" + t + "'");
    }
    return static_cast<std::size_t>(std::stoul(t));
  }
  // The rest of the current line, trimmed; moves to the next line.
  std::string RestOfLine() {
    std::string rest = line_ < lines_.size() ? lines_[line_].substr(col_) : "";
    ++line_;
    col_ = 0;
    const std::size_t b = rest.find_first_not_of(" \t"), e = rest.find_last_not_of(" \t");
    return b == std::string::npos ? "" : rest.substr(b, e - b + 1);
  }
  // Position "x y z" and orientation "x y z w" (unit within 1e-5: MoveIt writes 6 significant
  // digits, which moves a unit quaternion's norm by up to about 1e-6).
  Eigen::Isometry3d Pose(const std::string& what) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 3; ++i) t.translation()[i] = Number(what + "'s position x y z");
    double q[4];
    for (double& v : q) v = Number(what + "'s orientation x y z w");
    const Eigen::Quaterniond r(q[3], q[0], q[1], q[2]);
    if (std::abs(r.norm() - 1) > 1e-5) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.9g", r.norm());
      Fail(what + ": a quaternion of norm " + buf + ", not a unit one (1 within 1e-5)");
    }
    t.linear() = r.normalized().toRotationMatrix();
    return t;
  }

 private:
  std::string path_;
  std::vector<std::string> lines_;
  std::size_t line_ = 0, col_ = 0;
};

}  // namespace

MoveItScene ReadMoveItSceneText(const std::string& path) {
  SceneText in(path);
  MoveItScene out;
  in.RestOfLine();  // the scene's name
  // As MoveIt tells the formats apart: in the newer one the line after the first "* ID" is the
  // object's position (numbers with spaces), in the older one the count of shapes.
  bool with_pose = false;
  const auto& lines = in.lines();
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
    if (!lines[i].empty() && lines[i][0] == '*') {
      std::string next = lines[i + 1];
      const std::size_t b = next.find_first_not_of(" \t"), e = next.find_last_not_of(" \t");
      next = b == std::string::npos ? "" : next.substr(b, e - b + 1);
      with_pose = next.find(' ') != std::string::npos;
      break;
    }
  }
  while (true) {
    const std::string marker = in.Next("'* ID' (an object) or '.' (the end)");
    if (marker == ".") break;
    if (marker != "*") {
      in.Fail("expected '* ID' (an object) or '.' (the end), got '" + marker + "'");
    }
    const std::size_t id_line = in.line();
    const std::string id = in.RestOfLine();
    if (id.empty()) in.FailAt(id_line, "an object without an id ('* ID')");
    const std::string what = "object '" + id + "'";
    const Eigen::Isometry3d object_pose = with_pose ? in.Pose(what) : Eigen::Isometry3d::Identity();
    const std::size_t count = in.Count(what + "'s number of shapes");
    for (std::size_t k = 0; k < count; ++k) {
      const std::string type = in.Next(what + "'s shape type");
      const std::size_t type_line = in.line();
      const Where w{path, "line " + std::to_string(type_line) + " (" + type + " of '" + id + "')"};
      Object part;
      part.frame = "world";
      part.id = id;
      part.where = w.key;
      const std::string name = count == 1 ? id : id + "_" + std::to_string(k);
      std::vector<double> d;
      if (type == "box") {
        for (const char* c : {"x", "y", "z"})
          d.push_back(in.Number("a box's size " + std::string(c)));
      } else if (type == "sphere") {
        d.push_back(in.Number("a sphere's radius"));
      } else if (type == "cylinder" || type == "cone") {
        const double r = in.Number("a " + type + "'s radius");
        d = {in.Number("a " + type + "'s length"), r};  // SolidPrimitive's order: height, radius
      } else if (type == "plane") {
        for (int i = 0; i < 4; ++i) d.push_back(in.Number("a plane's coefficients a b c d"));
      } else if (type == "mesh") {
        const std::size_t nv = in.Count("a mesh's vertex count"),
                          nt = in.Count("a mesh's triangle count");
        for (std::size_t i = 0; i < nv; ++i) {
          Eigen::Vector3d v;
          for (int c = 0; c < 3; ++c) v[c] = in.Number("vertex " + std::to_string(i) + "'s x y z");
          part.mesh.vertices.push_back(v);
        }
        for (std::size_t i = 0; i < nt; ++i) {
          std::array<int, 3> tri{};
          for (int& t : tri) {
            const std::size_t index =
                in.Count("triangle " + std::to_string(i) + "'s vertex indices");
            if (index >= nv) {
              in.Fail("vertex index " + std::to_string(index) + " out of range (the mesh has " +
                      std::to_string(nv) + " vertices)");
            }
            t = static_cast<int>(index);
          }
          part.mesh.triangles.push_back(tri);
        }
        CheckMesh(part.mesh, w);
      } else {
        in.FailAt(type_line, "unknown shape '" + type +
                                 "' (box, sphere, cylinder, cone, mesh or plane, as MoveIt writes "
                                 "them)");
      }
      const Eigen::Isometry3d pose = object_pose * in.Pose("the " + type + "'s pose");
      for (int c = 0; c < 4; ++c) in.Number("the " + type + "'s colour r g b a");
      if (type == "mesh") {
        part.kind = Object::Kind::kMesh;
        part.pose = pose;
        part.obstacle.name = name;
      } else if (type == "plane") {
        part.kind = Object::Kind::kPlane;
        part.pose = pose * PlaneFrame(d, w);
        part.obstacle.name = name;
      } else {
        part.obstacle = Primitive(type, d, pose, name, w);
      }
      out.objects.push_back(part);
    }
    if (with_pose) {
      const std::size_t subframes = in.Count(what + "'s number of subframes");
      for (std::size_t i = 0; i < subframes; ++i) {
        in.Next(what + "'s subframe name");
        in.Pose(what + "'s subframe");
      }
      if (subframes > 0) {
        out.notes.push_back(path + ": object '" + id + "': " + std::to_string(subframes) +
                            " subframes, not used (urplan has no named frames on obstacles)");
      }
    }
  }
  return out;
}

namespace {

Eigen::Vector4d Wxyz(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return {q.w(), q.x(), q.y(), q.z()};
}

// A primitive moved by `t` (from its frame to another).
Obstacle Moved(Obstacle o, const Eigen::Isometry3d& t) {
  o.pos = t * o.pos;
  o.from = t * o.from;
  o.to = t * o.to;
  o.quat = Wxyz(t.linear() *
                Eigen::Quaterniond(o.quat[0], o.quat[1], o.quat[2], o.quat[3]).toRotationMatrix());
  return o;
}

// A direction's component for a message: rounded to 1e-12, without a sign on zero.
double Tidy(double x) { return std::round(x * 1e12) / 1e12 + 0.0; }

bool IsWorld(const std::string& frame) {
  return frame.empty() || frame == "world" || frame == "/world";
}

}  // namespace

std::string ImportMoveItScene(const std::string& scene_path, const std::string& robot,
                              const std::string& out, const UrdfImportOptions& urdf,
                              std::vector<std::string>* notes) {
  const MoveItScene moveit = ReadMoveItScene(scene_path);
  std::vector<std::string> robot_notes, more;
  // The robot's scene compiled alone, at the scene's robot state, only when something needs
  // where its bodies are: a frame other than the world, a plane, an attached object, the matrix.
  ModelPtr model;
  DataPtr data;
  std::string state_said;
  auto frames = [&]() {
    if (model) return;
    const std::string bare =
        NewScene(robot, out, {}, 0.0, Eigen::Vector3d::Zero(), urdf, &robot_notes);
    InstallMujocoHandlers();
    const std::string temp = TemporaryBeside(out, "frames", bare);
    char error[1000] = "";
    model.reset(mj_loadXML(temp.c_str(), nullptr, error, sizeof error));
    unlink(temp.c_str());
    if (!model) throw InputError(out + ": the robot's scene does not compile: " + error);
    data = MakeData(model.get());
    std::vector<std::string> unknown;
    for (const auto& [name, value] : moveit.robot_state) {
      const int j = mj_name2id(model.get(), mjOBJ_JOINT, name.c_str());
      const int type = j < 0 ? -1 : model->jnt_type[j];
      if (type == mjJNT_HINGE || type == mjJNT_SLIDE) {
        data->qpos[model->jnt_qposadr[j]] = value;
      } else {
        unknown.push_back(name);
      }
    }
    if (!unknown.empty()) {
      more.push_back(scene_path +
                     ": robot_state.joint_state: joints the model lacks (or fixed), "
                     "not used: " +
                     JoinNames(unknown));
    }
    state_said = moveit.has_robot_state ? "robot_state.joint_state"
                                        : "the model's qpos0 (the scene gives no joint_state)";
    mj_kinematics(model.get(), data.get());
  };
  auto body_of = [&](const std::string& frame) {
    frames();
    const std::string name = frame[0] == '/' ? frame.substr(1) : frame;
    return mj_name2id(model.get(), mjOBJ_BODY, name.c_str());
  };
  auto pose_of = [&](int body) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(data->xpos + 3 * body);
    t.linear() =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->xmat + 9 * body);
    return t;
  };
  auto body_name = [&](int b) {
    const char* n = mj_id2name(model.get(), mjOBJ_BODY, b);
    return std::string(n ? n : "");
  };

  // Every world object's parts, in the world.
  struct Placed {
    Object part;
    Eigen::Isometry3d world = Eigen::Isometry3d::Identity();  // the frame's pose
  };
  std::vector<Placed> placed;
  std::vector<std::string> object_ids;
  bool any_plane = false;
  for (const Object& part : moveit.objects) {
    Placed p{part};
    if (!IsWorld(part.frame)) {
      const int body = body_of(part.frame);
      if (body < 0) {
        throw InputError(scene_path + ": object '" + part.id + "': its frame '" + part.frame +
                         "' is neither the world nor a link of the robot");
      }
      if (model->body_weldid[body] != 0) {
        throw InputError(scene_path + ": object '" + part.id + "': its frame '" + part.frame +
                         "' moves with the robot: attach it (robot_state.attached_collision_objects"
                         " with link_name " +
                         part.frame + ")");
      }
      p.world = pose_of(body);
    }
    any_plane = any_plane || part.kind == Object::Kind::kPlane;
    if (std::find(object_ids.begin(), object_ids.end(), part.id) == object_ids.end()) {
      object_ids.push_back(part.id);
    }
    placed.push_back(p);
  }
  if (any_plane || !moveit.attached.empty() || !moveit.acm.empty()) frames();

  // The allowed collision matrix: which pairs of names MoveIt does not check. An explicit entry
  // decides; else the default entries (both given: allowed only when both allow).
  std::set<std::string> in_body;  // world objects that need a body of their own
  SceneParts parts;
  std::set<std::pair<std::string, std::string>> excluded;
  auto add_exclude = [&](const std::string& a, const std::string& b, const std::string& why) {
    const auto key = std::minmax(a, b);
    if (a == b || !excluded.insert(key).second) return;
    parts.excludes.push_back({a, b, why});
  };
  std::vector<std::string> attached_ids;
  for (const auto& a : moveit.attached) attached_ids.push_back(a.id);
  if (!moveit.acm.empty()) {
    const auto& acm = moveit.acm;
    enum class Kind { kLink, kObject, kAttached, kUnknown };
    auto kind = [&](const std::string& n) {
      if (std::find(attached_ids.begin(), attached_ids.end(), n) != attached_ids.end())
        return Kind::kAttached;
      if (std::find(object_ids.begin(), object_ids.end(), n) != object_ids.end())
        return Kind::kObject;
      const int b = mj_name2id(model.get(), mjOBJ_BODY, n.c_str());
      return b > 0 ? Kind::kLink : Kind::kUnknown;
    };
    std::map<std::pair<std::string, std::string>, bool> entries;
    std::vector<std::string> unknown;
    std::vector<std::string> names = acm.names;
    for (const auto& [n, allowed] : acm.defaults) names.push_back(n);
    for (const std::string& n : names) {
      if (kind(n) == Kind::kUnknown &&
          std::find(unknown.begin(), unknown.end(), n) == unknown.end()) {
        unknown.push_back(n);
      }
    }
    for (std::size_t i = 0; i < acm.names.size(); ++i) {
      for (std::size_t j = i + 1; j < acm.names.size(); ++j) {
        entries[std::minmax(acm.names[i], acm.names[j])] = acm.allowed[i][j];
      }
    }
    // Every name a pair can have: the robot's bodies, the objects, the attached objects.
    std::vector<std::string> all;
    for (int b = 1; b < model->nbody; ++b) all.push_back(body_name(b));
    all.insert(all.end(), object_ids.begin(), object_ids.end());
    all.insert(all.end(), attached_ids.begin(), attached_ids.end());
    // The pairs the robot's scene excludes already.
    std::set<std::pair<std::string, std::string>> robot_excluded;
    for (int e = 0; e < model->nexclude; ++e) {
      const int sig = model->exclude_signature[e];  // ((b1 + 1) << 16) + b2 + 1 in 2.2.2
      robot_excluded.insert(std::minmax(body_name((sig >> 16) - 1), body_name((sig & 0xffff) - 1)));
    }
    std::vector<std::string> made, checked_but_excluded;
    for (std::size_t i = 0; i < all.size(); ++i) {
      for (std::size_t j = i + 1; j < all.size(); ++j) {
        const std::string &a = all[i], &b = all[j];
        if (a == b) continue;
        bool allowed = false;
        const auto e = entries.find(std::minmax(a, b));
        if (e != entries.end()) {
          allowed = e->second;
        } else {
          const auto da = acm.defaults.find(a), db = acm.defaults.find(b);
          if (da == acm.defaults.end() && db == acm.defaults.end()) continue;
          allowed =
              (da == acm.defaults.end() || da->second) && (db == acm.defaults.end() || db->second);
        }
        const Kind ka = kind(a), kb = kind(b);
        if (ka == Kind::kObject && kb == Kind::kObject) continue;  // never checked by urplan
        // An object and a body welded to the world (the robot's base): MuJoCo never collides
        // them.
        auto welded = [&](const std::string& n) {
          return model->body_weldid[mj_name2id(model.get(), mjOBJ_BODY, n.c_str())] == 0;
        };
        if ((ka == Kind::kObject && kb == Kind::kLink && welded(b)) ||
            (kb == Kind::kObject && ka == Kind::kLink && welded(a))) {
          continue;
        }
        if (ka == Kind::kLink && kb == Kind::kLink) {
          const int ba = mj_name2id(model.get(), mjOBJ_BODY, a.c_str()),
                    bb = mj_name2id(model.get(), mjOBJ_BODY, b.c_str());
          if (model->body_weldid[ba] == model->body_weldid[bb]) continue;  // one rigid body
          if (robot_excluded.count(std::minmax(a, b))) {
            if (!allowed) checked_but_excluded.push_back(a + ":" + b);
            continue;
          }
        }
        if (!allowed) continue;
        if (ka == Kind::kObject) in_body.insert(a);
        if (kb == Kind::kObject) in_body.insert(b);
        add_exclude(a, b, "allowed_collision_matrix: " + a + " and " + b);
        made.push_back(a + ":" + b);
      }
    }
    if (!unknown.empty()) {
      more.push_back(scene_path +
                     ": allowed_collision_matrix: names that are neither a body of the robot nor "
                     "an object, skipped: " +
                     JoinNames(unknown));
    }
    more.push_back(scene_path + ": allowed_collision_matrix: " + std::to_string(made.size()) +
                   " allowed pairs as <exclude>s" + (made.empty() ? "" : ": " + JoinNames(made)));
    if (!checked_but_excluded.empty()) {
      more.push_back(scene_path +
                     ": allowed_collision_matrix: checks pairs the robot's scene excludes (kept "
                     "excluded, as its SRDF or MJCF says): " +
                     JoinNames(checked_but_excluded));
    }
  }

  // Where the robot is, for a plane's free side: the mean of its bodies' origins.
  Eigen::Vector3d robot_centre = Eigen::Vector3d::Zero();
  if (model && model->nbody > 1) {
    for (int b = 1; b < model->nbody; ++b) robot_centre += Eigen::Vector3d(data->xpos + 3 * b);
    robot_centre /= model->nbody - 1;
  }
  std::vector<Obstacle> direct;
  std::map<std::string, std::size_t> bodies;  // object id -> index in parts.bodies
  auto mesh_asset = [&](const Object& part, const std::string& name) {
    PartMesh m;
    m.name = name;
    m.vertices = part.mesh.vertices;
    m.faces = part.mesh.triangles;
    m.scale = part.mesh.scale;
    if (!part.mesh.resource.empty()) {
      m.file = std::filesystem::absolute(
                   ResolveUrdfPath(part.mesh.resource, scene_path, urdf.package_paths))
                   .string();
    }
    parts.meshes.push_back(m);
    more.push_back(scene_path + ": object '" + part.id +
                   "': a mesh; MuJoCo collides its convex hull, so a concave mesh blocks more "
                   "than it does in MoveIt (conservative)");
  };
  auto geom = [&](const Object& part, const Eigen::Isometry3d& t, const std::string& owner) {
    PartGeom g;
    g.name = part.obstacle.name;
    const Eigen::Isometry3d pose = t * part.pose;
    g.pos = pose.translation();
    g.quat = Wxyz(pose.linear());
    if (part.kind == Object::Kind::kPrimitive) {
      g.primitive = Moved(part.obstacle, t);
    } else if (part.kind == Object::Kind::kMesh) {
      g.kind = PartGeom::Kind::kMesh;
      g.mesh = owner.empty() ? part.obstacle.name : owner + "_" + part.obstacle.name;
      mesh_asset(part, g.mesh);
    } else {
      g.kind = PartGeom::Kind::kPlane;
      const Eigen::Vector3d n = pose.linear().col(2);
      const double side = n.dot(robot_centre - pose.translation());
      std::string said = "the side its coefficients' normal points to";
      if (side < -1e-9) {
        // Turned about its x axis: the robot on the free side (z > 0 of the geom).
        const Eigen::Matrix3d flipped =
            pose.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
        g.quat = Wxyz(flipped);
        said = "the side against its coefficients' normal";
      }
      const Eigen::Vector3d free = side < -1e-9 ? Eigen::Vector3d(-n) : Eigen::Vector3d(n);
      more.push_back(
          scene_path + ": object '" + part.id +
          "': a plane; MuJoCo's plane is a "
          "half-space: free toward (" +
          Numbers({Tidy(free[0]), Tidy(free[1]), Tidy(free[2])}) + "), " + said +
          (std::abs(side) <= 1e-9 ? " (the robot's centre is on it)" : ", where the robot is") +
          "; the other side is solid");
    }
    return g;
  };
  for (const Placed& p : placed) {
    if (in_body.count(p.part.id)) {
      auto [it, fresh] = bodies.try_emplace(p.part.id, parts.bodies.size());
      if (fresh) {
        if (body_of(p.part.id) >= 0) {
          throw InputError(scene_path + ": object '" + p.part.id +
                           "' takes part in the allowed collision matrix and needs a body of its "
                           "own, but the robot has a body of that name");
        }
        parts.bodies.push_back({p.part.id,
                                "",
                                "MoveIt object " + p.part.id +
                                    ", in a body of "
                                    "its own for its <exclude>s",
                                {}});
      }
      parts.bodies[it->second].geoms.push_back(geom(p.part, p.world, ""));
    } else if (p.part.kind == Object::Kind::kPrimitive) {
      direct.push_back(Moved(p.part.obstacle, p.world));
    } else {
      parts.world_geoms.push_back(geom(p.part, p.world, ""));
    }
  }
  // Attached objects: a body inside the link's, the parts at their pose in the link's frame.
  for (const MoveItScene::Attached& a : moveit.attached) {
    const int link = body_of(a.link);
    if (link <= 0) {
      throw InputError(scene_path + ": " + a.where + ".link_name: '" + a.link +
                       "' is not a body of the robot");
    }
    if (body_of(a.id) >= 0 || bodies.count(a.id)) {
      throw InputError(scene_path + ": " + a.where + ".object.id: '" + a.id +
                       "' is also the name of a body or object; attached objects need a body of "
                       "their own");
    }
    PartBody body{a.id, a.link, "MoveIt attached object " + a.id + ", fixed to " + a.link, {}};
    const Eigen::Isometry3d link_pose = pose_of(link);
    std::set<std::string> frames_used;
    for (const Object& part : a.parts) {
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      if (!part.frame.empty() && part.frame != a.link) {
        Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
        if (!IsWorld(part.frame)) {
          const int b = body_of(part.frame);
          if (b < 0) {
            throw InputError(scene_path + ": " + a.where + ".object.header.frame_id: '" +
                             part.frame + "' is neither the world nor a link of the robot");
          }
          frame = pose_of(b);
        }
        t = link_pose.inverse() * frame;
        frames_used.insert(part.frame);
      }
      body.geoms.push_back(geom(part, t, a.id));
    }
    for (const std::string& f : frames_used) {
      more.push_back(scene_path + ": attached object '" + a.id + "': placed on " + a.link +
                     " from the frame '" + f + "' at " + state_said);
    }
    parts.bodies.push_back(body);
    std::vector<std::string> missing;
    for (const std::string& touch : a.touch_links) {
      if (body_of(touch) <= 0) {
        missing.push_back(touch);
        continue;
      }
      add_exclude(a.id, touch, "attached object " + a.id + " touches " + touch);
    }
    if (!missing.empty()) {
      more.push_back(scene_path + ": " + a.where +
                     ".touch_links: not bodies of the robot, "
                     "skipped: " +
                     JoinNames(missing));
    }
  }
  std::string text = NewScene(robot, out, direct, 0.0, Eigen::Vector3d::Zero(), urdf, &robot_notes);
  std::vector<std::string> inlined;
  text = AddSceneParts(text, out, parts, &inlined);
  for (const std::string& f : inlined) {
    more.push_back(out + ": the include " + f +
                   " is written out in the scene (a body in it "
                   "carries an attached object)");
  }
  if (notes) {
    *notes = robot_notes;
    notes->insert(notes->end(), moveit.notes.begin(), moveit.notes.end());
    notes->insert(notes->end(), more.begin(), more.end());
  }
  return text;
}

}  // namespace urplan
