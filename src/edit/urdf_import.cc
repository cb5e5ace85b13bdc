#include "src/edit/urdf_import.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "src/core/types.h"
#include "src/edit/mjcf_file.h"
#include "src/edit/xml_text.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;

// A pose's attributes: pos and quat (w x y z), left out where they are the identity.
std::string PoseAttributes(const urdf::Pose& p) {
  std::string out;
  if (p.position.x != 0 || p.position.y != 0 || p.position.z != 0) {
    out += " pos=\"" + Numbers({p.position.x, p.position.y, p.position.z}) + "\"";
  }
  const urdf::Rotation& r = p.rotation;
  if (!(r.w == 1 && r.x == 0 && r.y == 0 && r.z == 0)) {
    out += " quat=\"" + Numbers({r.w, r.x, r.y, r.z}) + "\"";
  }
  return out;
}

std::vector<std::string> SplitPath(const char* value) {
  std::vector<std::string> out;
  if (!value) return out;
  std::stringstream in(value);
  std::string item;
  while (std::getline(in, item, ':')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// urdfdom's messages (console_bridge), while it reads a URDF: kept, each once, instead of printed
// (a bench reads the same URDF for every scene).
class UrdfdomMessages : public console_bridge::OutputHandler {
 public:
  UrdfdomMessages() { console_bridge::useOutputHandler(this); }
  ~UrdfdomMessages() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomMessages(const UrdfdomMessages&) = delete;
  UrdfdomMessages& operator=(const UrdfdomMessages&) = delete;
  void log(const std::string& text, console_bridge::LogLevel, const char*, int) override {
    if (std::find(messages.begin(), messages.end(), text) == messages.end()) {
      messages.push_back(text);
    }
  }
  std::vector<std::string> messages;
};

class Writer {
 public:
  Writer(const std::string& urdf_path, const std::string& folder, const UrdfImportOptions& o)
      : urdf_path_(urdf_path), folder_(folder), o_(o) {}

  UrdfImport Run() {
    const std::string text = ReadFileBytes(urdf_path_);
    if (!LooksLikeUrdf(text)) throw InputError(urdf_path_ + ": not a URDF (no <robot> root)");
    {
      UrdfdomMessages messages;
      model_ = urdf::parseURDF(text);
      std::string said;
      for (const std::string& m : messages.messages) said += (said.empty() ? "" : "; ") + m;
      if (!model_ || !model_->getRoot()) {
        throw InputError(urdf_path_ + ": urdfdom cannot read it as a URDF" +
                         (said.empty() ? std::string() : ": " + said));
      }
      for (const std::string& m : messages.messages)
        notes_.push_back(urdf_path_ + ": urdfdom: " + m);
    }
    ReadSrdf();
    std::string bodies;
    Link(model_->getRoot(), nullptr, 2, &bodies);
    std::string contact = Srdf();
    const std::string groups = Groups(), keys = GroupStates();
    UrdfImport out;
    std::string& s = out.mjcf;
    s += "<mujoco model=\"" + XmlText::Escape(model_->getName()) + "\">\n";
    s += "  <!-- Written by urplan from the URDF " + fs::path(urdf_path_).filename().string() +
         (o_.srdf.empty() ? "" : " and the SRDF " + fs::path(o_.srdf).filename().string()) +
         ": every number as urdfdom read it, at full precision. -->\n";
    // balanceinertia: many URDFs' inertias break the triangle inequality MuJoCo checks; planning
    // never uses them.
    s += "  <compiler angle=\"radian\" balanceinertia=\"true\"/>\n";
    if (!o_.srdf.empty()) {
      s += "  <!-- MoveIt checks every link pair its SRDF does not disable, parent and child "
           "included -->\n  <option>\n    <flag filterparent=\"disable\"/>\n  </option>\n";
    }
    if (!assets_.empty()) s += "  <asset>\n" + assets_ + "  </asset>\n";
    s += contact + groups + keys;
    s += "  <worldbody>\n" + bodies + "  </worldbody>\n</mujoco>\n";
    out.notes = notes_;
    return out;
  }

 private:
  std::string MeshAsset(const urdf::Mesh& mesh, bool* readable) {
    const std::string path = ResolveUrdfPath(mesh.filename, urdf_path_, o_.package_paths);
    const std::string ext = fs::path(path).extension().string();
    std::string lower;
    for (const char c : ext)
      lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    *readable = lower == ".stl" || lower == ".obj" || lower == ".msh";
    const std::string key = path + "|" + Numbers({mesh.scale.x, mesh.scale.y, mesh.scale.z});
    if (const auto it = meshes_.find(key); it != meshes_.end()) return it->second;
    std::string name = fs::path(path).stem().string();
    for (int k = 1; mesh_names_.count(name); ++k) {
      name = fs::path(path).stem().string() + "_" + std::to_string(k);
    }
    mesh_names_.insert(name);
    std::error_code ec;
    fs::path relative = fs::relative(fs::absolute(path), fs::absolute(folder_), ec);
    if (ec || relative.empty()) relative = fs::absolute(path);
    if (*readable) {
      assets_ += "    <mesh name=\"" + XmlText::Escape(name) + "\" file=\"" +
                 XmlText::Escape(relative.string()) + "\"" +
                 (mesh.scale.x == 1 && mesh.scale.y == 1 && mesh.scale.z == 1
                      ? std::string()
                      : " scale=\"" + Numbers({mesh.scale.x, mesh.scale.y, mesh.scale.z}) + "\"") +
                 "/>\n";
    }
    meshes_[key] = name;
    return name;
  }

  // One geom's element, or "" when MuJoCo cannot read its mesh.
  std::string Geom(const urdf::Geometry& g, const urdf::Pose& origin, const std::string& name,
                   bool visual, const std::string& link) {
    std::string attributes;
    switch (g.type) {
      case urdf::Geometry::SPHERE:
        attributes =
            "type=\"sphere\" size=\"" + Number(static_cast<const urdf::Sphere&>(g).radius) + "\"";
        break;
      case urdf::Geometry::BOX: {
        const urdf::Vector3& d = static_cast<const urdf::Box&>(g).dim;
        attributes = "type=\"box\" size=\"" + Numbers({d.x / 2, d.y / 2, d.z / 2}) + "\"";
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        attributes = "type=\"cylinder\" size=\"" + Numbers({c.radius, c.length / 2}) + "\"";
        break;
      }
      case urdf::Geometry::MESH: {
        bool readable = false;
        const std::string mesh = MeshAsset(static_cast<const urdf::Mesh&>(g), &readable);
        if (!readable) {
          notes_.push_back("link '" + link + "': " + (visual ? "visual" : "collision") + " mesh " +
                           static_cast<const urdf::Mesh&>(g).filename +
                           " left out: MuJoCo 2.2.2 reads STL, OBJ and MSH meshes only");
          return "";
        }
        attributes = "type=\"mesh\" mesh=\"" + XmlText::Escape(mesh) + "\"";
        break;
      }
    }
    return "<geom name=\"" + XmlText::Escape(name) + "\" " + attributes + PoseAttributes(origin) +
           (visual ? " contype=\"0\" conaffinity=\"0\" group=\"1\"" : "") + "/>";
  }

  // The inertial in the link's frame: its tensor rotated into it (MJCF's fullinertia has no
  // orientation of its own).
  std::string Inertial(const urdf::Link& link, bool moving) {
    if (!link.inertial) {
      if (!moving) return "";
      notes_.push_back("link '" + link.name +
                       "' has no <inertial>: given 1 g and 1e-9 kg m^2 (MuJoCo needs a mass on "
                       "a moving body; planning never uses it)");
      return "<inertial pos=\"0 0 0\" mass=\"0.001\" diaginertia=\"1e-09 1e-09 1e-09\"/>";
    }
    const urdf::Inertial& in = *link.inertial;
    const urdf::Rotation& r = in.origin.rotation;
    const Eigen::Matrix3d rot = Eigen::Quaterniond(r.w, r.x, r.y, r.z).toRotationMatrix();
    Eigen::Matrix3d inertia;
    inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Matrix3d i = rot * inertia * rot.transpose();
    double mass = in.mass;
    if (!(mass > 0)) {
      if (!moving) return "";
      notes_.push_back("link '" + link.name + "' has mass " + Number(in.mass) +
                       ": given 1 g (MuJoCo needs a mass on a moving body)");
      mass = 0.001;
    }
    const urdf::Vector3& p = in.origin.position;
    std::string full = Numbers({i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)});
    if (!(i(0, 0) > 0 && i(1, 1) > 0 && i(2, 2) > 0)) full = "1e-09 1e-09 1e-09 0 0 0";
    return "<inertial pos=\"" + Numbers({p.x, p.y, p.z}) + "\" mass=\"" + Number(mass) +
           "\" fullinertia=\"" + full + "\"/>";
  }

  void Link(const urdf::LinkConstSharedPtr& link, const urdf::JointConstSharedPtr& joint, int depth,
            std::string* out) {
    const std::string pad(2 * depth, ' ');
    std::string joint_xml;
    bool moving = false;
    std::string attributes;
    if (joint) {
      attributes = PoseAttributes(joint->parent_to_joint_origin_transform);
      const urdf::Vector3& a = joint->axis;
      const std::string axis = " axis=\"" + Numbers({a.x, a.y, a.z}) + "\"";
      const std::string name = " name=\"" + XmlText::Escape(joint->name) + "\"";
      switch (joint->type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::PRISMATIC: {
          const char* type = joint->type == urdf::Joint::REVOLUTE ? "hinge" : "slide";
          if (joint->mimic) {
            notes_.push_back("joint '" + joint->name + "' mimics '" + joint->mimic->joint_name +
                             "': fixed at 0 (a planned arm does not move its gripper)");
            break;
          }
          moving = true;
          joint_xml = "<joint" + name + " type=\"" + type + "\"" + axis;
          if (joint->limits) {
            joint_xml += " limited=\"true\" range=\"" +
                         Numbers({joint->limits->lower, joint->limits->upper}) + "\"";
          }
          joint_xml += "/>";
          break;
        }
        case urdf::Joint::CONTINUOUS:
          if (joint->mimic) {
            notes_.push_back("joint '" + joint->name + "' mimics '" + joint->mimic->joint_name +
                             "': fixed at 0");
            break;
          }
          moving = true;
          joint_xml = "<joint" + name + " type=\"hinge\"" + axis + " limited=\"false\"/>";
          break;
        case urdf::Joint::FIXED:
          break;
        default:
          throw InputError(urdf_path_ + ": joint '" + joint->name +
                           "' is floating or planar: urplan takes arms whose joints are "
                           "revolute, continuous, prismatic or fixed");
      }
    }
    // A root link named "world" (MoveIt configurations' virtual link) is MuJoCo's world itself:
    // no body of its own (MuJoCo refuses a second body of that name); its children hang from
    // what holds the robot.
    const bool world = !joint && link->name == "world";
    if (world) {
      notes_.push_back(
          "link 'world' (the URDF's root) is the scene's world: its children are "
          "placed on the robot's mount");
    } else {
      *out += pad + "<body name=\"" + XmlText::Escape(link->name) + "\"" + attributes + ">\n";
    }
    if (!joint_xml.empty()) *out += pad + "  " + joint_xml + "\n";
    if (const std::string inertial = world ? "" : Inertial(*link, moving); !inertial.empty()) {
      *out += pad + "  " + inertial + "\n";
    }
    if (moving) qpos_joints_.push_back(joint->name);
    if (!world && link->name == tcp_link_) {
      *out += pad + "  <site name=\"tcp\"/>  <!-- the SRDF's end effector " +
              XmlText::Escape(tcp_effector_) + " is on this link -->\n";
    }
    std::set<std::string> names;
    int k = 0;
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      if (!c || !c->geometry) continue;
      std::string name = c->name.empty() || names.count(c->name) || geom_names_.count(c->name)
                             ? link->name + "_collision" + (k ? "_" + std::to_string(k) : "")
                             : c->name;
      ++k;
      names.insert(name);
      geom_names_.insert(name);
      const std::string geom = Geom(*c->geometry, c->origin, name, false, link->name);
      if (!geom.empty()) *out += pad + "  " + geom + "\n";
    }
    if (o_.visual) {
      int v = 0;
      for (const urdf::VisualSharedPtr& vis : link->visual_array) {
        if (!vis || !vis->geometry) continue;
        const std::string name = link->name + "_visual" + (v ? "_" + std::to_string(v) : "");
        ++v;
        geom_names_.insert(name);
        const std::string geom = Geom(*vis->geometry, vis->origin, name, true, link->name);
        if (!geom.empty()) *out += pad + "  " + geom + "\n";
      }
    }
    for (const urdf::JointSharedPtr& child : link->child_joints) {
      const urdf::LinkConstSharedPtr next = model_->getLink(child->child_link_name);
      if (next) Link(next, child, world ? depth : depth + 1, out);
    }
    if (!world) *out += pad + "</body>\n";
  }

  // The SRDF, read before the bodies are written: its robot's name checked, its end effector's
  // parent link (the default TCP, a site "tcp") found.
  void ReadSrdf() {
    if (o_.srdf.empty()) return;
    const std::string text = ReadFileBytes(o_.srdf);
    srdf_.Parse(text.data(), text.size());
    const tinyxml2::XMLElement* root = srdf_.RootElement();
    if (srdf_.Error() || !root || std::string(root->Value()) != "robot") {
      throw InputError(o_.srdf + ": not an SRDF (no <robot> root)");
    }
    const char* robot = root->Attribute("name");
    if (robot && std::string(robot) != model_->getName()) {
      throw InputError(o_.srdf + ": an SRDF of the robot '" + robot + "', and " + urdf_path_ +
                       " is '" + model_->getName() + "'");
    }
    for (const tinyxml2::XMLElement* e = root->FirstChildElement("end_effector"); e;
         e = e->NextSiblingElement("end_effector")) {
      const char* parent = e->Attribute("parent_link");
      const char* name = e->Attribute("name");
      if (!parent) continue;
      if (!model_->getLink(parent)) {
        notes_.push_back(At(e) + ": end effector's parent_link " + parent + " is not a link of " +
                         model_->getName() + ": skipped");
        continue;
      }
      if (!tcp_link_.empty()) {
        notes_.push_back(At(e) + ": end effector " + (name ? name : "") + ": the first one, " +
                         tcp_effector_ + " on " + tcp_link_ + ", is the TCP");
        continue;
      }
      if (model_->getLink("tcp")) {
        notes_.push_back(At(e) + ": the URDF has a link 'tcp', which is the TCP; the end " +
                         "effector's parent_link " + parent + " is not made one");
        continue;
      }
      tcp_link_ = parent;
      tcp_effector_ = name ? name : "";
      notes_.push_back("the TCP (site 'tcp') is the origin of " + tcp_link_ +
                       ", the SRDF's end effector " + tcp_effector_ + "'s parent link");
    }
  }

  std::string At(const tinyxml2::XMLElement* e) const {
    return o_.srdf + ":" + std::to_string(e->GetLineNum());
  }

  const tinyxml2::XMLElement* SrdfRoot() const {
    return o_.srdf.empty() ? nullptr : srdf_.RootElement();
  }

  // The SRDF's disable_collisions as <exclude>s, each with its reason.
  std::string Srdf() {
    const tinyxml2::XMLElement* root = SrdfRoot();
    if (!root) return "";
    std::string out;
    for (const tinyxml2::XMLElement* e = root->FirstChildElement("disable_collisions"); e;
         e = e->NextSiblingElement("disable_collisions")) {
      const char* l1 = e->Attribute("link1");
      const char* l2 = e->Attribute("link2");
      const char* reason = e->Attribute("reason");
      if (!l1 || !l2) throw InputError(At(e) + ": <disable_collisions> needs link1 and link2");
      if (!model_->getLink(l1) || !model_->getLink(l2)) {
        notes_.push_back(At(e) + ": " + (!model_->getLink(l1) ? l1 : l2) + " is not a link of " +
                         model_->getName() + ": that disable_collisions is skipped");
        continue;
      }
      if (std::string(l1) == l2) continue;
      out += "    <exclude body1=\"" + XmlText::Escape(l1) + "\" body2=\"" + XmlText::Escape(l2) +
             "\"/>" + (reason ? "  <!-- " + XmlText::Escape(reason) + " -->" : std::string()) +
             "\n";
    }
    if (out.empty()) return "";
    return "  <contact>\n    <!-- the SRDF's disable_collisions -->\n" + out + "  </contact>\n";
  }

  // The moving joints of an SRDF <group> (its <joint>s, <link>s' parent joints, <chain>s and
  // subgroups), in the model's order; fixed and mimic joints left out, unknown names noted.
  std::vector<std::string> GroupJoints(const tinyxml2::XMLElement* group, int depth) {
    std::set<std::string> in;
    const tinyxml2::XMLElement* root = SrdfRoot();
    auto add_joint = [&](const std::string& name) {
      if (std::find(qpos_joints_.begin(), qpos_joints_.end(), name) != qpos_joints_.end()) {
        in.insert(name);
      }
    };
    for (const tinyxml2::XMLElement* e = group->FirstChildElement(); e;
         e = e->NextSiblingElement()) {
      const std::string tag = e->Value();
      const char* name = e->Attribute("name");
      if (tag == "joint" && name) {
        if (!model_->getJoint(name)) {
          notes_.push_back(At(e) + ": " + name + " is not a joint of " + model_->getName() +
                           ": left out of the group");
        }
        add_joint(name);
      } else if (tag == "link" && name) {
        const urdf::LinkConstSharedPtr link = model_->getLink(name);
        if (!link) {
          notes_.push_back(At(e) + ": " + name + " is not a link of " + model_->getName() +
                           ": left out of the group");
        } else if (link->parent_joint) {
          add_joint(link->parent_joint->name);
        }
      } else if (tag == "chain") {
        const char* base = e->Attribute("base_link");
        const char* tip = e->Attribute("tip_link");
        if (!base || !tip || !model_->getLink(base) || !model_->getLink(tip)) {
          notes_.push_back(At(e) + ": a chain whose base_link or tip_link " + "is not a link of " +
                           model_->getName() + ": left out of the group");
          continue;
        }
        bool reached = false;
        std::vector<std::string> joints;
        for (urdf::LinkConstSharedPtr l = model_->getLink(tip); l; l = l->getParent()) {
          if (l->name == base) {
            // A chain's joints are its links' parent joints except the base link's (the SRDF
            // specification; MoveIt's RobotModel builds chains so).
            reached = true;
            break;
          }
          if (l->parent_joint) joints.push_back(l->parent_joint->name);
        }
        if (!reached) {
          notes_.push_back(At(e) + ": " + base + " is not above " + tip +
                           ": that chain is left out of the group");
          continue;
        }
        for (const std::string& j : joints) add_joint(j);
      } else if (tag == "group" && name && root && depth < 16) {
        for (const tinyxml2::XMLElement* g = root->FirstChildElement("group"); g;
             g = g->NextSiblingElement("group")) {
          if (g->Attribute("name") && std::string(g->Attribute("name")) == name) {
            for (const std::string& j : GroupJoints(g, depth + 1)) in.insert(j);
          }
        }
      }
    }
    std::vector<std::string> out;
    for (const std::string& j : qpos_joints_) {
      if (in.count(j)) out.push_back(j);
    }
    return out;
  }

  // The SRDF's groups as custom texts "group:NAME" (src/model/scene.h reads them).
  std::string Groups() {
    const tinyxml2::XMLElement* root = SrdfRoot();
    if (!root) return "";
    std::string out;
    for (const tinyxml2::XMLElement* g = root->FirstChildElement("group"); g;
         g = g->NextSiblingElement("group")) {
      const char* name = g->Attribute("name");
      if (!name) continue;
      const std::vector<std::string> joints = GroupJoints(g, 0);
      if (joints.empty()) {
        notes_.push_back(At(g) + ": group " + name + " moves no joint of the model: left out");
        continue;
      }
      std::string data;
      for (const std::string& j : joints) data += (data.empty() ? "" : " ") + j;
      out += "    <text name=\"" + XmlText::Escape(std::string("group:") + name) + "\" data=\"" +
             XmlText::Escape(data) + "\"/>\n";
    }
    if (out.empty()) return "";
    return "  <!-- the SRDF's groups: their moving joints, base to tip -->\n  <custom>\n" + out +
           "  </custom>\n";
  }

  // The SRDF's group_states as <key>s: the state's joints at their values, every other joint at
  // 0. A name used by two groups' states is GROUP/NAME for the second.
  std::string GroupStates() {
    const tinyxml2::XMLElement* root = SrdfRoot();
    if (!root || qpos_joints_.empty()) return "";
    std::string out;
    std::set<std::string> names;
    for (const tinyxml2::XMLElement* s = root->FirstChildElement("group_state"); s;
         s = s->NextSiblingElement("group_state")) {
      const char* name = s->Attribute("name");
      const char* group = s->Attribute("group");
      if (!name) continue;
      std::vector<double> qpos(qpos_joints_.size(), 0.0);
      int set = 0;
      for (const tinyxml2::XMLElement* j = s->FirstChildElement("joint"); j;
           j = j->NextSiblingElement("joint")) {
        const char* joint = j->Attribute("name");
        const char* value = j->Attribute("value");
        const auto it =
            joint ? std::find(qpos_joints_.begin(), qpos_joints_.end(), joint) : qpos_joints_.end();
        if (it == qpos_joints_.end()) {
          if (joint && !model_->getJoint(joint)) {
            notes_.push_back(At(j) + ": " + joint + " is not a joint of " + model_->getName() +
                             ": left out of the state " + name);
          }
          continue;
        }
        char* end = nullptr;
        const double v = value ? std::strtod(value, &end) : 0.0;
        if (!value || end == value || *end != '\0' || !std::isfinite(v)) {
          throw InputError(At(j) + ": group_state " + name + ": joint " + joint +
                           ": value must be a finite number, got '" + (value ? value : "") + "'");
        }
        qpos[static_cast<std::size_t>(it - qpos_joints_.begin())] = v;
        ++set;
      }
      if (set == 0) {
        notes_.push_back(At(s) + ": group_state " + name + " (group " + (group ? group : "") +
                         ") sets no moving joint of the model: left out");
        continue;
      }
      std::string key = name;
      if (!names.insert(key).second) {
        key = std::string(group ? group : "") + "/" + name;
        if (!names.insert(key).second) {
          notes_.push_back(At(s) + ": group_state " + key + " twice: the first is kept");
          continue;
        }
      }
      std::string values;
      for (const double v : qpos) values += (values.empty() ? "" : " ") + Number(v);
      out += "    <key name=\"" + XmlText::Escape(key) + "\" qpos=\"" + values + "\"/>\n";
    }
    if (out.empty()) return "";
    return "  <!-- the SRDF's group_states (\"start\": \"NAME\" in a problem) -->\n  <keyframe>\n" +
           out + "  </keyframe>\n";
  }

  std::string urdf_path_, folder_;
  const UrdfImportOptions& o_;
  urdf::ModelInterfaceSharedPtr model_;
  std::string assets_;
  std::map<std::string, std::string> meshes_;
  std::set<std::string> mesh_names_, geom_names_;
  std::vector<std::string> notes_;
  tinyxml2::XMLDocument srdf_;
  std::string tcp_link_, tcp_effector_;
  std::vector<std::string> qpos_joints_;  // the moving joints, in the model's (qpos) order
};

}  // namespace

bool LooksLikeUrdf(const std::string& text) {
  tinyxml2::XMLDocument doc;
  doc.Parse(text.data(), text.size());
  return !doc.Error() && doc.RootElement() && std::string(doc.RootElement()->Value()) == "robot";
}

std::string ResolveUrdfPath(const std::string& uri, const std::string& urdf_path,
                            const std::vector<std::string>& package_paths) {
  std::error_code ec;
  const fs::path urdf_folder = fs::absolute(fs::path(urdf_path), ec).parent_path();
  static constexpr char kPackage[] = "package://";
  static constexpr char kFile[] = "file://";
  if (uri.rfind(kFile, 0) == 0) {
    const std::string path = uri.substr(sizeof kFile - 1);
    if (fs::is_regular_file(path, ec)) return path;
    throw InputError(urdf_path + ": " + uri + ": no such file");
  }
  if (uri.rfind(kPackage, 0) != 0) {
    const fs::path path = fs::path(uri).is_absolute() ? fs::path(uri) : urdf_folder / uri;
    if (fs::is_regular_file(path, ec)) return path.lexically_normal().string();
    throw InputError(urdf_path + ": mesh " + uri + ": no such file (" + path.string() + ")");
  }
  const std::string rest = uri.substr(sizeof kPackage - 1);
  const std::size_t slash = rest.find('/');
  const std::string package = rest.substr(0, slash);
  const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
  std::vector<fs::path> roots;
  for (const std::string& p : package_paths) roots.emplace_back(p);
  for (const std::string& p : SplitPath(std::getenv("ROS_PACKAGE_PATH"))) roots.emplace_back(p);
  for (fs::path p = urdf_folder; !p.empty(); p = p.parent_path()) {
    roots.push_back(p);
    if (p == p.root_path()) break;
  }
  std::vector<std::string> tried;
  for (const fs::path& root : roots) {
    for (const fs::path& candidate :
         {root / package / inside, root.filename() == package ? root / inside : fs::path()}) {
      if (candidate.empty()) continue;
      tried.push_back(candidate.string());
      if (fs::is_regular_file(candidate, ec)) return candidate.lexically_normal().string();
    }
  }
  std::string folders;
  for (std::size_t i = 0; i < tried.size() && i < 12; ++i) folders += (i ? ", " : "") + tried[i];
  if (tried.size() > 12) folders += ", ...";
  throw InputError(urdf_path + ": " + uri + ": the package '" + package +
                   "' has no such file in any folder tried (" + folders +
                   "); name the folder that holds the package with --package-path or "
                   "ROS_PACKAGE_PATH");
}

UrdfImport ImportUrdf(const std::string& urdf_path, const std::string& folder,
                      const UrdfImportOptions& options) {
  return Writer(urdf_path, folder, options).Run();
}

}  // namespace urplan
