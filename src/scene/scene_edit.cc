#include "src/scene/scene_edit.h"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "src/io/atomic_file.h"
#include "src/scene/mujoco_ptr.h"
#include "src/scene/scene.h"
#include "src/types.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;

// The shortest text that reads back as the same double.
std::string Number(double x) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  if (ec != std::errc()) throw std::runtime_error("number formatting failed");
  return std::string(buf, end);
}

std::string Numbers(std::initializer_list<double> values) {
  std::string out;
  for (const double v : values) out += (out.empty() ? "" : " ") + Number(v);
  return out;
}

// The space-separated numbers of an MJCF attribute (empty when one is not a number).
std::vector<double> ParseAttributeNumbers(const std::string& text) {
  std::vector<double> out;
  std::istringstream in(text);
  std::string item;
  while (in >> item) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (*end != '\0') return {};
    out.push_back(v);
  }
  return out;
}

// Parses MJCF text with tinyxml2 (the library MuJoCo reads MJCF with) and scans it for offsets;
// checks that both see the same elements.
XmlText ReadMjcf(const std::string& text, const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(path + ": not XML: line " + std::to_string(doc.ErrorLineNum()) + ": " +
                     doc.ErrorStr());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "mujoco") {
    throw InputError(path + ": not an MJCF file (root element <" +
                     std::string(root ? root->Name() : "none") + ">, expected <mujoco>)");
  }
  if (const tinyxml2::XMLElement* next = root->NextSiblingElement()) {
    throw InputError(path + ": line " + std::to_string(next->GetLineNum()) + ": <" + next->Name() +
                     "> after </mujoco>; an MJCF file has one top-level element");
  }
  XmlText scanned(text, path);
  std::vector<std::string> names;
  std::vector<const tinyxml2::XMLElement*> stack = {root};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    names.push_back(e->Name());
    std::vector<const tinyxml2::XMLElement*> children;
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) children.push_back(c);
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
  std::size_t i = 0;
  while (i < names.size() && i < scanned.tags().size() && names[i] == scanned.tags()[i].name) ++i;
  if (i != names.size() || i != scanned.tags().size()) {
    // Markup urplan's text scan reads differently from tinyxml2: editing it as text is unsafe.
    throw InputError(path + ": urplan cannot edit this file as text: element " +
                     std::to_string(i + 1) + " (<" + (i < names.size() ? names[i] : "none") +
                     ">) reads differently to its text scan and to tinyxml2; simplify the markup "
                     "there (comments, CDATA or declarations inside elements)");
  }
  return scanned;
}

ModelPtr Compile(const std::string& path, const std::string& shown) {
  char error[1024] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  if (!m) throw InputError(shown + ": MuJoCo does not accept it: " + error);
  return m;
}

// Rewrites the relative paths a file written at `from_dir` holds for a copy at `to_dir`.
void RewritePaths(XmlText& text, const fs::path& from_dir, const fs::path& to_dir) {
  if (fs::weakly_canonical(from_dir) == fs::weakly_canonical(to_dir)) return;
  bool meshdir = false, texturedir = false;
  for (const auto& t : text.tags()) {
    if (t.name == "compiler") {
      meshdir = meshdir || t.Find("meshdir");
      texturedir = texturedir || t.Find("texturedir");
    }
  }
  auto rewrite = [&](const XmlText::Tag& t, const char* attribute) {
    const XmlText::Attribute* a = t.Find(attribute);
    if (!a || a->value.empty() || fs::path(a->value).is_absolute()) return;
    const fs::path target = fs::weakly_canonical(from_dir / a->value);
    text.SetAttribute(t, attribute, fs::relative(target, fs::weakly_canonical(to_dir)).string());
  };
  for (const auto& t : text.tags()) {
    if (t.name == "include" || t.name == "skin") rewrite(t, "file");
    if (t.name == "compiler") {
      rewrite(t, "meshdir");
      rewrite(t, "texturedir");
    }
    if (t.name == "mesh" && !meshdir) rewrite(t, "file");
    if ((t.name == "texture" || t.name == "hfield") && !texturedir) rewrite(t, "file");
  }
}

fs::path FolderOf(const std::string& path) {
  const fs::path p = fs::absolute(path).parent_path();
  return p.empty() ? fs::current_path() : p;
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

bool HasSegment(ObstacleType t) {
  return t == ObstacleType::kCapsule || t == ObstacleType::kCylinder;
}

// Refuses what MuJoCo would compile into something else or not at all: a size that is not a
// positive finite number, a segment of zero length, an orientation that is no rotation.
void CheckObstacle(const Obstacle& o, const std::string& what) {
  const std::string type = TypeName(o.type);
  if (HasSegment(o.type)) {
    if (!Finite(o.from) || !Finite(o.to)) {
      throw InputError(what + ": the end points must be finite numbers");
    }
    if ((o.from - o.to).norm() < 1e-9) {
      throw InputError(what + ": from and to are the same point (use a sphere, not a " + type +
                       ")");
    }
  } else if (!Finite(o.pos)) {
    throw InputError(what + ": the position must be finite numbers");
  }
  if (o.type == ObstacleType::kBox) {
    for (int i = 0; i < 3; ++i) {
      if (!(o.size[i] > 0) || !std::isfinite(o.size[i])) {
        throw InputError(what + ": the half extents must be > 0 m (got " +
                         Numbers({o.size[0], o.size[1], o.size[2]}) + ")");
      }
    }
    if (!o.quat.allFinite() || !(o.quat.norm() > 1e-9)) {
      throw InputError(what + ": the orientation must be a nonzero quaternion of finite numbers");
    }
  } else if (!(o.radius > 0) || !std::isfinite(o.radius)) {
    throw InputError(what + ": the radius must be > 0 m (got " + Number(o.radius) + ")");
  }
}

// A quaternion as written, normalised only when it is not a unit one already: a quat urplan
// read and writes back stays the same text.
Eigen::Vector4d UnitQuat(const Eigen::Vector4d& q) {
  const double n = q.norm();
  return std::abs(n - 1) < 1e-12 ? q : Eigen::Vector4d(q / n);
}

// Writes `text` to a new temporary MJCF file beside `out` (so that relative includes resolve as
// they will for `out`) and returns its name; the caller removes it.
std::string TemporaryBeside(const std::string& out, const std::string& tag,
                            const std::string& text) {
  const fs::path folder = FolderOf(out);
  if (!fs::is_directory(folder)) {
    throw InputError("cannot write '" + out + "': the folder " + folder.string() +
                     " does not exist");
  }
  std::string temp =
      (folder / ("." + fs::path(out).filename().string() + "." + tag + ".XXXXXX.xml")).string();
  const int fd = mkstemps(temp.data(), 4);
  if (fd < 0) throw InputError("cannot write in " + folder.string() + ": " + std::strerror(errno));
  const bool ok = write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  close(fd);
  if (!ok) {
    unlink(temp.c_str());
    throw InputError("cannot write in " + folder.string());
  }
  return temp;
}

}  // namespace

const char* TypeName(ObstacleType type) {
  switch (type) {
    case ObstacleType::kCapsule:
      return "capsule";
    case ObstacleType::kBox:
      return "box";
    case ObstacleType::kCylinder:
      return "cylinder";
    case ObstacleType::kSphere:
      return "sphere";
  }
  return "capsule";
}

Eigen::Vector4d QuatFromEuler(const Eigen::Vector3d& euler) {
  // Lower-case axes rotate with the frame: each rotation multiplies on the right, as MuJoCo's
  // compiler does for eulerseq="xyz".
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int i = 0; i < 3; ++i) {
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(euler[i], Eigen::Vector3d::Unit(i)));
  }
  return {q.w(), q.x(), q.y(), q.z()};
}

Eigen::Vector3d EulerFromQuat(const Eigen::Vector4d& quat) {
  const Eigen::Matrix3d r =
      Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
  // R = Rx(a) Ry(b) Rz(c): R(0,2) = sin b, R(1,2) = -sin a cos b, R(2,2) = cos a cos b,
  // R(0,1) = -cos b sin c, R(0,0) = cos b cos c.
  return {std::atan2(-r(1, 2), r(2, 2)), std::asin(std::clamp(r(0, 2), -1.0, 1.0)),
          std::atan2(-r(0, 1), r(0, 0))};
}

void CompileAt(const std::string& text, const std::string& out) {
  const std::string temp = TemporaryBeside(out, "check", text);
  char error[1024] = "";
  const ModelPtr m(mj_loadXML(temp.c_str(), nullptr, error, sizeof error));
  unlink(temp.c_str());
  if (!m) throw InputError("the edited scene does not compile, MuJoCo says: " + std::string(error));
}

SceneFile::SceneFile(const std::string& path)
    : path_(path), text_(ReadMjcf(ReadFileBytes(path), path)) {
  const ModelPtr m = Compile(path, path);
  for (int g = 0; g < m->ngeom; ++g) {
    if (const char* n = mj_id2name(m.get(), mjOBJ_GEOM, g)) geom_names_.push_back(n);
  }
  const auto& tags = text_.tags();
  // The geoms written directly in the top-level <worldbody>, in order.
  std::vector<std::size_t> direct;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    if (tags[i].name == "default" && tags[i].Find("class") &&
        tags[i].Find("class")->value == "obstacle") {
      obstacle_class_ = true;
    }
    if (tags[i].depth != 1 || tags[i].name != "worldbody") continue;
    for (std::size_t j = i + 1; j < tags.size() && tags[j].begin < tags[i].element_end; ++j) {
      if (tags[j].depth == 2 && tags[j].name == "geom") direct.push_back(j);
    }
  }
  // They are the world body's geoms in the same order, unless an include adds others there.
  const int first = m->body_geomadr[0], count = m->body_geomnum[0];
  bool by_order = static_cast<int>(direct.size()) == count;
  for (std::size_t k = 0; by_order && k < direct.size(); ++k) {
    const XmlText::Attribute* n = tags[direct[k]].Find("name");
    const char* compiled = mj_id2name(m.get(), mjOBJ_GEOM, first + static_cast<int>(k));
    if (n && (!compiled || n->value != compiled)) by_order = false;
  }
  for (std::size_t k = 0; k < direct.size(); ++k) {
    const XmlText::Tag& tag = tags[direct[k]];
    const XmlText::Attribute* n = tag.Find("name");
    int g = -1;
    if (by_order) {
      g = first + static_cast<int>(k);
    } else if (n) {
      g = mj_name2id(m.get(), mjOBJ_GEOM, n->value.c_str());
    }
    if (g < 0) continue;
    Obstacle c;
    switch (m->geom_type[g]) {
      case mjGEOM_CAPSULE:
        c.type = ObstacleType::kCapsule;
        break;
      case mjGEOM_CYLINDER:
        c.type = ObstacleType::kCylinder;
        break;
      case mjGEOM_BOX:
        c.type = ObstacleType::kBox;
        break;
      case mjGEOM_SPHERE:
        c.type = ObstacleType::kSphere;
        break;
      default:
        continue;  // planes, meshes, ellipsoids, height fields: scenery, not obstacles
    }
    c.name = n ? n->value : "";
    // Numbers as written where the file has them (fromto, quat), so that what urplan lists
    // and exports is the file's text; else as MuJoCo compiled them.
    const Eigen::Vector3d pos(m->geom_pos + 3 * g);
    if (HasSegment(c.type)) {
      c.radius = m->geom_size[3 * g];
      const XmlText::Attribute* fromto = tag.Find("fromto");
      const std::vector<double> v =
          fromto ? ParseAttributeNumbers(fromto->value) : std::vector<double>{};
      if (v.size() == 6) {
        c.from = {v[0], v[1], v[2]};
        c.to = {v[3], v[4], v[5]};
      } else {
        mjtNum z[3], unit[3] = {0, 0, 1};
        mju_rotVecQuat(z, unit, m->geom_quat + 4 * g);
        const Eigen::Vector3d axis(z[0], z[1], z[2]);
        c.from = pos - axis * m->geom_size[3 * g + 1];
        c.to = pos + axis * m->geom_size[3 * g + 1];
      }
    } else if (c.type == ObstacleType::kSphere) {
      c.pos = pos;
      c.radius = m->geom_size[3 * g];
    } else {
      c.pos = pos;
      c.size = Eigen::Vector3d(m->geom_size + 3 * g);
      c.quat = Eigen::Vector4d(m->geom_quat + 4 * g);
      const XmlText::Attribute* quat = tag.Find("quat");
      const std::vector<double> v =
          quat && !tag.Find("fromto") ? ParseAttributeNumbers(quat->value) : std::vector<double>{};
      if (v.size() == 4) c.quat = UnitQuat({v[0], v[1], v[2], v[3]});
    }
    obstacles_.push_back(c);
    obstacle_tags_.push_back(direct[k]);
  }
  for (int t = 0; t < m->ntext; ++t) {
    const char* n = mj_id2name(m.get(), mjOBJ_TEXT, t);
    if (n && std::string(n) == kInflationRecord) {
      inflation_ = std::strtod(m->text_data + m->text_adr[t], nullptr);
    }
  }
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const XmlText::Attribute* n = tags[i].Find("name");
    if (tags[i].name == "text" && n && n->value == kInflationRecord) inflation_tag_ = i;
  }
  // The mount: the top-level body above the arm, when the scene has one.
  try {
    const auto scene = Scene::Load(path);
    const mjModel* sm = scene->model();
    int body = sm->jnt_bodyid[scene->joint_ids()[0]];
    while (sm->body_parentid[body] != 0) body = sm->body_parentid[body];
    Mount mount;
    mount.body = mj_id2name(sm, mjOBJ_BODY, body) ? mj_id2name(sm, mjOBJ_BODY, body) : "";
    mount.pos = Eigen::Vector3d(sm->body_pos + 3 * body);
    mount.quat = Eigen::Vector4d(sm->body_quat + 4 * body);
    const Eigen::Vector4d& q = mount.quat;
    mount.yaw = std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
    for (std::size_t i = 0; i < tags.size(); ++i) {
      const XmlText::Attribute* n = tags[i].Find("name");
      if (tags[i].name == "body" && tags[i].depth == 2 && n && n->value == mount.body) {
        mount.in_file = true;
        mount_tag_ = i;
      }
    }
    mount_ = mount;
  } catch (const InputError&) {
    // No arm in this scene: nothing to mount.
  }
}

const XmlText::Tag& SceneFile::WorldBody() const {
  for (const auto& t : text_.tags()) {
    if (t.depth == 1 && t.name == "worldbody") return t;
  }
  throw InputError(path_ + " has no <worldbody> to put obstacles in");
}

const XmlText::Tag& SceneFile::ObstacleTag(const std::string& name) const {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < obstacles_.size(); ++k) {
    if (obstacles_[k].name == name) return text_.tags()[obstacle_tags_[k]];
    if (!obstacles_[k].name.empty()) names.push_back(obstacles_[k].name);
  }
  if (std::find(geom_names_.begin(), geom_names_.end(), name) != geom_names_.end()) {
    throw InputError(path_ + ": geom '" + name +
                     "' is not an obstacle (a capsule, box, cylinder or sphere geom of this "
                     "file's <worldbody>; obstacles: " +
                     JoinNames(names) + ")");
  }
  throw InputError(path_ + ": no obstacle named '" + name + "' (obstacles: " + JoinNames(names) +
                   ")");
}

void SceneFile::RequireNewName(const std::string& name) const {
  if (name.empty() || name.find_first_of("\"<>&") != std::string::npos) {
    throw InputError("obstacle name '" + name + "' must be non-empty, without \" < > &");
  }
  if (std::find(geom_names_.begin(), geom_names_.end(), name) != geom_names_.end() ||
      std::find(added_names_.begin(), added_names_.end(), name) != added_names_.end()) {
    throw InputError(path_ + ": a geom named '" + name + "' already exists");
  }
}

std::string SceneFile::FreeName() const {
  for (int k = 1;; ++k) {
    const std::string n = "obs_" + std::to_string(k);
    if (std::find(geom_names_.begin(), geom_names_.end(), n) == geom_names_.end() &&
        std::find(added_names_.begin(), added_names_.end(), n) == added_names_.end()) {
      return n;
    }
  }
}

std::string SceneFile::ObstacleLine(const Obstacle& o) const {
  // The type is written even with class="obstacle": the class's default type is a capsule.
  std::string geometry;
  if (HasSegment(o.type)) {
    geometry = "fromto=\"" + Numbers({o.from[0], o.from[1], o.from[2], o.to[0], o.to[1], o.to[2]}) +
               "\" size=\"" + Number(o.radius) + "\"";
  } else if (o.type == ObstacleType::kSphere) {
    geometry =
        "pos=\"" + Numbers({o.pos[0], o.pos[1], o.pos[2]}) + "\" size=\"" + Number(o.radius) + "\"";
  } else {
    // quat, not euler: it means the same whatever the file's compiler angle and eulerseq.
    const Eigen::Vector4d q = UnitQuat(o.quat);
    geometry = "pos=\"" + Numbers({o.pos[0], o.pos[1], o.pos[2]}) + "\" size=\"" +
               Numbers({o.size[0], o.size[1], o.size[2]}) + "\" quat=\"" +
               Numbers({q[0], q[1], q[2], q[3]}) + "\"";
  }
  return "<geom name=\"" + o.name + "\"" + (obstacle_class_ ? " class=\"obstacle\"" : "") +
         " type=\"" + TypeName(o.type) + "\" " + geometry +
         (obstacle_class_ ? "" : " rgba=\"0.8 0.35 0.3 0.9\"") + "/>";
}

void SceneFile::Add(Obstacle c) {
  if (added_names_.size() + (replaced_ ? 0 : obstacles_.size()) >= kMaxObstacles) {
    throw InputError(path_ + ": more than " + std::to_string(kMaxObstacles) +
                     " obstacles, the most urplan takes in one scene");
  }
  if (c.name.empty()) c.name = FreeName();
  RequireNewName(c.name);
  CheckObstacle(c, "obstacle '" + c.name + "'");
  text_.InsertChildLine(WorldBody(), ObstacleLine(c));
  added_names_.push_back(c.name);
}

void SceneFile::Remove(const std::string& name) { text_.RemoveElement(ObstacleTag(name)); }

void SceneFile::Move(const std::string& name, const ObstacleChange& change) {
  const XmlText::Tag& tag = ObstacleTag(name);
  Obstacle moved;
  for (const Obstacle& o : obstacles_) {
    if (o.name == name) moved = o;
  }
  // The options that apply to each type, as the command line names them.
  const std::vector<std::pair<const char*, bool>> given = {
      {"--from", change.from.has_value()},     {"--to", change.to.has_value()},
      {"--radius", change.radius.has_value()}, {"--pos", change.pos.has_value()},
      {"--size", change.size.has_value()},     {"--euler", change.euler.has_value()}};
  std::set<std::string> allowed;
  if (HasSegment(moved.type)) {
    allowed = {"--from", "--to", "--radius"};
  } else if (moved.type == ObstacleType::kSphere) {
    allowed = {"--pos", "--radius"};
  } else {
    allowed = {"--pos", "--size", "--euler"};
  }
  const std::string what = path_ + ": obstacle '" + name + "' is a " + TypeName(moved.type);
  const std::string usage = HasSegment(moved.type)             ? "--from and --to [--radius]"
                            : moved.type == ObstacleType::kBox ? "--pos, --size, --euler"
                                                               : "--pos, --radius";
  bool any = false;
  for (const auto& [option, is_given] : given) {
    if (is_given && !allowed.count(option)) {
      throw InputError(what + ": " + option + " does not apply to it (move it with " + usage + ")");
    }
    any = any || is_given;
  }
  if (!any || (HasSegment(moved.type) && (!change.from || !change.to))) {
    throw InputError(what + ": move it with " + usage);
  }
  if (change.from) moved.from = *change.from;
  if (change.to) moved.to = *change.to;
  if (change.radius) moved.radius = *change.radius;
  if (change.pos) moved.pos = *change.pos;
  if (change.size) moved.size = *change.size;
  if (change.euler) {
    if (!Finite(*change.euler)) throw InputError("--euler must be three finite numbers");
    moved.quat = QuatFromEuler(*change.euler);
  }
  CheckObstacle(moved, "obstacle '" + name + "'");
  // Written in one form per type (as add-* writes it); the attributes that placed the geom
  // another way go.
  const Eigen::Vector3d& p = moved.pos;
  if (HasSegment(moved.type)) {
    for (const char* a : {"pos", "quat", "euler", "axisangle", "xyaxes", "zaxis"}) {
      text_.RemoveAttribute(tag, a);
    }
    text_.SetAttribute(tag, "fromto",
                       Numbers({moved.from[0], moved.from[1], moved.from[2], moved.to[0],
                                moved.to[1], moved.to[2]}));
    text_.SetAttribute(tag, "size", Number(moved.radius));
  } else if (moved.type == ObstacleType::kSphere) {
    text_.RemoveAttribute(tag, "fromto");
    text_.SetAttribute(tag, "pos", Numbers({p[0], p[1], p[2]}));
    text_.SetAttribute(tag, "size", Number(moved.radius));
  } else {
    for (const char* a : {"fromto", "euler", "axisangle", "xyaxes", "zaxis"}) {
      text_.RemoveAttribute(tag, a);
    }
    const Eigen::Vector4d q = UnitQuat(moved.quat);
    text_.SetAttribute(tag, "pos", Numbers({p[0], p[1], p[2]}));
    text_.SetAttribute(tag, "size", Numbers({moved.size[0], moved.size[1], moved.size[2]}));
    text_.SetAttribute(tag, "quat", Numbers({q[0], q[1], q[2], q[3]}));
  }
}

void SceneFile::Import(const std::vector<Obstacle>& capsules, bool replace) {
  if (replace) {
    for (const Obstacle& c : obstacles_) {
      geom_names_.erase(std::remove(geom_names_.begin(), geom_names_.end(), c.name),
                        geom_names_.end());
    }
    for (const std::size_t t : obstacle_tags_) text_.RemoveElement(text_.tags()[t]);
    replaced_ = true;
  }
  for (const Obstacle& c : capsules) Add(c);
}

void SceneFile::SetMount(double yaw, const std::optional<Eigen::Vector3d>& pos) {
  if (!mount_) throw InputError(path_ + " has no robot arm to mount");
  if (!mount_->in_file) {
    throw InputError(path_ + ": the robot's top body '" + mount_->body +
                     "' is not a body of this file's <worldbody> (it comes from an include): wrap "
                     "the robot in a <body> here to mount it");
  }
  if (!std::isfinite(yaw)) throw InputError("the yaw must be a finite number");
  const XmlText::Tag& tag = text_.tags()[mount_tag_];
  for (const char* a : {"euler", "axisangle", "xyaxes", "zaxis"}) text_.RemoveAttribute(tag, a);
  text_.SetAttribute(tag, "quat", Numbers({std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)}));
  if (pos) {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite((*pos)[i])) throw InputError("--xyz must be three finite numbers");
    }
    text_.SetAttribute(tag, "pos", Numbers({(*pos)[0], (*pos)[1], (*pos)[2]}));
  }
}

void SceneFile::Inflate(double margin, bool again) {
  if (!std::isfinite(margin) || margin == 0)
    throw InputError("--margin must be a nonzero number of metres");
  if (inflation_ && !again) {
    throw InputError(path_ + ": its obstacles are already inflated by " + Number(*inflation_) +
                     " m (recorded in <custom><text name=\"" + kInflationRecord +
                     "\">); pass --again to inflate them by " + Number(margin) + " m more");
  }
  if (obstacles_.empty()) throw InputError(path_ + " has no obstacles to inflate");
  // Rounded to a picometre, so that 0.06 + 0.01 is written 0.07.
  auto grown = [&](double x, const Obstacle& o, const char* what) {
    const double v = std::round((x + margin) * 1e12) / 1e12;
    if (!(v > 0)) {
      throw InputError("obstacle '" + o.name + "' (" + TypeName(o.type) + ") would get a " + what +
                       " of " + Number(v) + " m");
    }
    return v;
  };
  // Every obstacle grows to hold all points within `margin` of it. Capsules and spheres grown by
  // the radius are exactly that set; a box grown by M on each half extent and a cylinder grown
  // by M in radius and half-length contain it (their edges stay sharp where the offset set is
  // round), which is the conservative side for collision checking.
  for (std::size_t k = 0; k < obstacles_.size(); ++k) {
    const Obstacle& o = obstacles_[k];
    const XmlText::Tag& tag = text_.tags()[obstacle_tags_[k]];
    std::vector<double> size;
    if (const XmlText::Attribute* a = tag.Find("size")) size = ParseAttributeNumbers(a->value);
    std::string value;
    if (o.type == ObstacleType::kBox) {
      value = Numbers({grown(o.size[0], o, "half extent"), grown(o.size[1], o, "half extent"),
                       grown(o.size[2], o, "half extent")});
    } else {
      value = Number(grown(o.radius, o, "radius"));
      if (o.type == ObstacleType::kCylinder) {
        const Eigen::Vector3d axis = (o.to - o.from).normalized();
        const double half = (o.to - o.from).norm() / 2;
        grown(half, o, "half-length");
        if (tag.Find("fromto")) {
          // The ends move out along the axis by M each.
          const Eigen::Vector3d from = o.from - margin * axis, to = o.to + margin * axis;
          text_.SetAttribute(tag, "fromto",
                             Numbers({from[0], from[1], from[2], to[0], to[1], to[2]}));
        } else {
          value += " " + Number(grown(size.size() > 1 ? size[1] : half, o, "half-length"));
          size.clear();
        }
      }
      // The other numbers of size (a capsule's half-length) stay as written.
      for (std::size_t i = 1; i < size.size(); ++i) value += " " + Number(size[i]);
    }
    text_.SetAttribute(tag, "size", value);
  }
  const double total = std::round((inflation_.value_or(0.0) + margin) * 1e12) / 1e12;
  if (inflation_tag_) {
    text_.SetAttribute(text_.tags()[*inflation_tag_], "data", Number(total));
  } else {
    text_.InsertChildLine(text_.tags()[0], "<custom>\n    <text name=\"" +
                                               std::string(kInflationRecord) + "\" data=\"" +
                                               Number(total) + "\"/>\n  </custom>");
  }
}

std::string SceneFile::Result(const std::string& out) const {
  XmlText moved(text_.Edited(), path_);
  RewritePaths(moved, FolderOf(path_), FolderOf(out));
  const std::string result = moved.Edited();
  CompileAt(result, out);
  return result;
}

std::string NewScene(const std::string& robot, const std::string& out,
                     const std::vector<Obstacle>& obstacles, double yaw,
                     const Eigen::Vector3d& pos) {
  XmlText original = ReadMjcf(ReadFileBytes(robot), robot);
  RewritePaths(original, FolderOf(robot), FolderOf(out));
  const XmlText text(original.Edited(), robot);
  const std::string& t = text.text();
  const auto& tags = text.tags();
  std::set<std::string> bodies;
  for (const auto& tag : tags) {
    if (tag.name == "body" && tag.Find("name")) bodies.insert(tag.Find("name")->value);
  }
  std::string mount = "robot_mount";
  for (int k = 1; bodies.count(mount); ++k) mount = "robot_mount_" + std::to_string(k);

  // An element's text, moved from its depth to `depth` (two spaces a level).
  auto copy = [&](const XmlText::Tag& tag, int depth) {
    std::string body = t.substr(tag.begin, tag.element_end - tag.begin);
    const int shift = 2 * (depth - tag.depth);
    std::string out_text = std::string(2 * depth, ' ');
    for (std::size_t i = 0; i < body.size(); ++i) {
      out_text += body[i];
      if (body[i] == '\n' && shift > 0) out_text += std::string(shift, ' ');
    }
    return out_text + "\n";
  };
  std::string sections, lights, robot_bodies;
  bool visual = false, camera = false;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const auto& tag = tags[i];
    if (tag.depth != 1) continue;
    if (tag.name != "worldbody") {
      visual = visual || tag.name == "visual";
      sections += copy(tag, 1);
      continue;
    }
    for (std::size_t j = i + 1; j < tags.size() && tags[j].begin < tag.element_end; ++j) {
      if (tags[j].depth != 2) continue;
      if (tags[j].name == "light" || tags[j].name == "camera") {
        camera = camera || tags[j].name == "camera";
        lights += copy(tags[j], 2);
      } else {
        robot_bodies += copy(tags[j], 3);
      }
    }
  }
  if (robot_bodies.empty()) throw InputError(robot + ": its <worldbody> has no robot body");
  std::string s;
  s += "<!-- Written by urplan scene new from " + fs::path(robot).filename().string() +
       ": the robot on the body \"" + mount +
       "\" (urplan scene mount), and obstacles in metres: capsules [x1 y1 z1 x2 y2 z2 r], boxes, "
       "cylinders, spheres (urplan scene add-capsule, add-box, import, list). -->\n";
  s += "<mujoco model=\"" + fs::path(out).stem().string() + "\">\n";
  s += sections;
  if (!visual) s += "  <visual>\n    <global offwidth=\"1920\" offheight=\"1080\"/>\n  </visual>\n";
  s += "  <worldbody>\n" + lights;
  if (!camera) {
    s += "    <camera name=\"overview\" mode=\"targetbody\" target=\"" + mount + "\" pos=\"" +
         Numbers({pos[0] + 0.25, pos[1] - 1.95, pos[2] + 1.55}) + "\"/>\n";
  }
  s += "    <body name=\"" + mount + "\" pos=\"" + Numbers({pos[0], pos[1], pos[2]}) +
       "\" quat=\"" + Numbers({std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)}) + "\">\n";
  s += robot_bodies + "    </body>\n  </worldbody>\n</mujoco>\n";
  CompileAt(s, out);
  if (obstacles.empty()) return s;
  // Obstacles go in through the editor, with its names and checks.
  const std::string temp = TemporaryBeside(out, "new", s);
  try {
    SceneFile scene(temp);
    scene.Import(obstacles, false);
    s = scene.Result(out);
  } catch (...) {
    unlink(temp.c_str());
    throw;
  }
  unlink(temp.c_str());
  return s;
}

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (true) {
    const std::size_t c = line.find(',', b);
    out.push_back(Trim(line.substr(b, c == std::string::npos ? std::string::npos : c - b)));
    if (c == std::string::npos) break;
    b = c + 1;
  }
  return out;
}

bool ParseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s.c_str(), &end);
  return *end == '\0' && errno != ERANGE;
}

constexpr char kColumns[] = "x1,y1,z1,x2,y2,z2,r";

std::vector<Obstacle> ReadCsv(const std::string& text, const std::string& path) {
  std::vector<Obstacle> out;
  std::istringstream in(text);
  std::string line;
  int number = 0, name_column = -1;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> fields = SplitCsv(trimmed);
    const std::string where = path + ":" + std::to_string(number);
    double probe;
    if (header_allowed && !ParseDouble(fields[0], &probe) &&
        !(fields.size() == 8 && ParseDouble(fields[1], &probe))) {
      // A header: the seven columns, optionally with a name column.
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == "name") name_column = static_cast<int>(i);
      }
      const std::size_t expected = name_column >= 0 ? 8 : 7;
      if (fields.size() != expected) {
        throw InputError(where + ": a header of " + std::to_string(fields.size()) +
                         " columns; expected " + kColumns + " (and optionally name)");
      }
      header_allowed = false;
      continue;
    }
    header_allowed = false;
    if (name_column < 0 && fields.size() == 8) name_column = 0;  // name first, no header
    const std::size_t expected = name_column >= 0 ? 8 : 7;
    if (fields.size() != expected) {
      throw InputError(where + ": " + std::to_string(fields.size()) + " fields; expected " +
                       std::to_string(expected) + " (" + (name_column >= 0 ? "name," : "") +
                       kColumns + ")");
    }
    Obstacle c;
    double v[7];
    int k = 0;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (static_cast<int>(i) == name_column) {
        c.name = fields[i];
        continue;
      }
      if (!ParseDouble(fields[i], &v[k]) || !std::isfinite(v[k])) {
        throw InputError(where + ": column " + std::to_string(i + 1) + " ('" + fields[i] +
                         "') is not a finite number");
      }
      ++k;
    }
    c.from = {v[0], v[1], v[2]};
    c.to = {v[3], v[4], v[5]};
    c.radius = v[6];
    if (!(c.radius > 0))
      throw InputError(where + ": the radius (column " + std::to_string(name_column >= 0 ? 8 : 7) +
                       ") must be > 0 m");
    out.push_back(c);
  }
  return out;
}

// One JSON object of ReadJson: {"name", "type", ...} with its type's fields.
Obstacle ObstacleFromJson(const nlohmann::json& o, const std::string& where) {
  auto vec = [&](const char* field, int n) {
    const nlohmann::json& j = o[field];
    const std::string what = where + "." + field + " must be " + std::to_string(n) + " numbers";
    if (!j.is_array() || static_cast<int>(j.size()) != n) throw InputError(what);
    Eigen::Vector4d v = Eigen::Vector4d::Zero();
    for (int i = 0; i < n; ++i) {
      if (!j[i].is_number()) throw InputError(what);
      v[i] = j[i].get<double>();
    }
    return v;
  };
  Obstacle c;
  if (o.contains("type")) {
    const std::string type = o["type"].is_string() ? o["type"].get<std::string>() : "";
    if (type == "box") {
      c.type = ObstacleType::kBox;
    } else if (type == "cylinder") {
      c.type = ObstacleType::kCylinder;
    } else if (type == "sphere") {
      c.type = ObstacleType::kSphere;
    } else if (type != "capsule") {
      throw InputError(where +
                       ".type must be \"capsule\", \"box\", \"cylinder\" or \"sphere\" (got " +
                       o["type"].dump() + ")");
    }
  }
  // Each type's fields; another type's field is a mistake worth naming (a box given "radius").
  const std::vector<std::string> fields =
      HasSegment(c.type)                ? std::vector<std::string>{"from", "to", "radius"}
      : c.type == ObstacleType::kSphere ? std::vector<std::string>{"pos", "radius"}
                                        : std::vector<std::string>{"pos", "size"};
  for (const char* known : {"from", "to", "radius", "pos", "size", "quat", "euler_deg"}) {
    const bool own = std::find(fields.begin(), fields.end(), known) != fields.end() ||
                     (c.type == ObstacleType::kBox &&
                      (std::string(known) == "quat" || std::string(known) == "euler_deg"));
    if (o.contains(known) && !own) {
      throw InputError(where + ": a " + TypeName(c.type) + " has no \"" + known +
                       "\" (its fields: " + JoinNames(fields) +
                       (c.type == ObstacleType::kBox ? ", quat or euler_deg" : "") + ")");
    }
  }
  for (const std::string& f : fields) {
    if (!o.contains(f)) {
      throw InputError(where + ": a " + TypeName(c.type) + " needs \"" + f +
                       "\" (its fields: " + JoinNames(fields) + ")");
    }
  }
  if (HasSegment(c.type)) {
    c.from = vec("from", 3).head<3>();
    c.to = vec("to", 3).head<3>();
  } else {
    c.pos = vec("pos", 3).head<3>();
  }
  if (c.type == ObstacleType::kBox) {
    c.size = vec("size", 3).head<3>();
    if (o.contains("quat") && o.contains("euler_deg")) {
      throw InputError(where + ": give \"quat\" or \"euler_deg\", not both");
    }
    if (o.contains("quat")) c.quat = vec("quat", 4);
    if (o.contains("euler_deg")) {
      const Eigen::Vector4d e = vec("euler_deg", 3);
      c.quat = QuatFromEuler({DegToRad(e[0]), DegToRad(e[1]), DegToRad(e[2])});
    }
  } else {
    if (!o["radius"].is_number()) throw InputError(where + ".radius is not a number");
    c.radius = o["radius"].get<double>();
  }
  if (o.contains("name")) {
    if (!o["name"].is_string()) throw InputError(where + ".name is not a string");
    c.name = o["name"].get<std::string>();
  }
  CheckObstacle(c, where);
  return c;
}

std::vector<Obstacle> ReadJson(const std::string& text, const std::string& path) {
  auto doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded()) throw InputError(path + ": not valid JSON");
  if (doc.is_object() && doc.contains("obstacles")) doc = doc["obstacles"];
  if (!doc.is_array()) {
    throw InputError(path + ": expected an array of obstacles (or {\"obstacles\": [...]})");
  }
  std::vector<Obstacle> out;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const auto& o = doc[i];
    const std::string where = path + ": [" + std::to_string(i) + "]";
    Obstacle c;
    if (o.is_array()) {
      if (o.size() != 7) {
        throw InputError(where + " has " + std::to_string(o.size()) + " numbers; expected 7 (" +
                         kColumns + ")");
      }
      double v[7];
      for (int k = 0; k < 7; ++k) {
        if (!o[k].is_number())
          throw InputError(where + "[" + std::to_string(k) + "] is not a number");
        v[k] = o[k].get<double>();
      }
      c.from = {v[0], v[1], v[2]};
      c.to = {v[3], v[4], v[5]};
      c.radius = v[6];
    } else if (o.is_object()) {
      c = ObstacleFromJson(o, where);
      out.push_back(c);
      continue;
    } else {
      throw InputError(where + " is neither a 7-array nor an object");
    }
    if (!(c.radius > 0) || !std::isfinite(c.radius))
      throw InputError(where + ": the radius must be > 0 m");
    out.push_back(c);
  }
  return out;
}

}  // namespace

std::vector<Obstacle> ReadObstacles(const std::string& path) {
  return ParseObstacles(ReadFileBytes(path), path);
}

std::vector<Obstacle> ParseObstacles(const std::string& text, const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const bool json = ext == ".json" || (ext != ".csv" && first != std::string::npos &&
                                       (text[first] == '[' || text[first] == '{'));
  if (text.find('\0') != std::string::npos)
    throw InputError(path + ": a binary file, not CSV or JSON");
  std::vector<Obstacle> obstacles = json ? ReadJson(text, path) : ReadCsv(text, path);
  if (obstacles.size() > kMaxObstacles) {
    throw InputError(path + ": " + std::to_string(obstacles.size()) + " obstacles, more than the " +
                     std::to_string(kMaxObstacles) + " urplan takes in one scene");
  }
  return obstacles;
}

std::string NonCapsules(const std::vector<Obstacle>& obstacles) {
  std::string out;
  for (const Obstacle& o : obstacles) {
    if (o.type == ObstacleType::kCapsule) continue;
    out += (out.empty() ? "" : ", ") + (o.name.empty() ? std::string("(unnamed)") : o.name) + " (" +
           TypeName(o.type) + ")";
  }
  return out;
}

std::string ObstaclesCsv(const std::vector<Obstacle>& obstacles, bool names) {
  if (const std::string others = NonCapsules(obstacles); !others.empty()) {
    throw InputError("the N x 7 CSV holds capsules only; not capsules: " + others);
  }
  std::string out = names ? std::string("name,") + kColumns + "\n" : "";
  for (const Obstacle& c : obstacles) {
    if (names) out += c.name;
    bool first = !names;
    for (const double v : {c.from[0], c.from[1], c.from[2], c.to[0], c.to[1], c.to[2], c.radius}) {
      out += (first ? "" : ",") + Number(v);
      first = false;
    }
    out += "\n";
  }
  return out;
}

}  // namespace urplan
