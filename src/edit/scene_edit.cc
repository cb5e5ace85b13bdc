#include "src/edit/scene_edit.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "src/core/types.h"
#include "src/edit/mjcf_file.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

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

ModelPtr Compile(const std::string& path, const std::string& shown) {
  char error[1024] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  if (!m) throw InputError(shown + ": MuJoCo does not accept it: " + error);
  return m;
}

// A quaternion as written, normalised only when it is not a unit one already: a quat urplan
// read and writes back stays the same text.
Eigen::Vector4d UnitQuat(const Eigen::Vector4d& q) {
  const double n = q.norm();
  return std::abs(n - 1) < 1e-12 ? q : Eigen::Vector4d(q / n);
}

}  // namespace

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
  return "<geom name=\"" + o.name + "\"" + (obstacle_class_ ? " class=\"obstacle\"" : "") +
         " type=\"" + TypeName(o.type) + "\" " + ObstacleGeometry(o) +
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
    if (!change.euler->allFinite()) throw InputError("--euler must be three finite numbers");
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

}  // namespace urplan
