#include "src/app/moveit.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>

#include "src/edit/mjcf_file.h"
#include "src/edit/new_scene.h"
#include "src/model/mujoco_handlers.h"
#include "src/model/mujoco_ptr.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

// A key's place in messages: "world.collision_objects[2].primitives[0].dimensions".
struct Where {
  std::string file;
  std::string key;
  Where operator/(const std::string& child) const { return {file, key + "." + child}; }
  Where operator[](std::size_t i) const { return {file, key + "[" + std::to_string(i) + "]"}; }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(file + ": " + key + ": " + what);
  }
};

YAML::Node Load(const std::string& path) {
  const std::string text = ReadFileBytes(path);
  try {
    YAML::Node doc = YAML::Load(text);
    if (!doc.IsMap()) throw InputError(path + ": not a YAML mapping (a MoveIt message)");
    return doc;
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": not YAML: line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

double Number(const YAML::Node& n, const Where& w) {
  if (!n || !n.IsScalar()) w.Fail("expected a number");
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) w.Fail("expected a finite number, got " + n.as<std::string>());
    return v;
  } catch (const YAML::Exception&) {
    w.Fail("expected a number, got '" + n.as<std::string>() + "'");
  }
}

std::vector<double> Numbers(const YAML::Node& n, const Where& w) {
  if (!n || !n.IsSequence()) w.Fail("expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(Number(n[i], w[i]));
  return out;
}

// geometry_msgs/Point: {x, y, z} or [x, y, z].
Eigen::Vector3d Point(const YAML::Node& n, const Where& w) {
  if (n && n.IsSequence()) {
    const std::vector<double> v = Numbers(n, w);
    if (v.size() != 3) w.Fail("expected 3 numbers [x, y, z], got " + std::to_string(v.size()));
    return {v[0], v[1], v[2]};
  }
  if (!n || !n.IsMap()) w.Fail("expected a point {x, y, z}");
  return {Number(n["x"], w / "x"), Number(n["y"], w / "y"), Number(n["z"], w / "z")};
}

// geometry_msgs/Quaternion: {x, y, z, w} or [x, y, z, w]; unit within 1e-6 (then normalised).
Eigen::Quaterniond Orientation(const YAML::Node& n, const Where& w) {
  double x, y, z, qw;
  if (n && n.IsSequence()) {
    const std::vector<double> v = Numbers(n, w);
    if (v.size() != 4) w.Fail("expected 4 numbers [x, y, z, w], got " + std::to_string(v.size()));
    x = v[0], y = v[1], z = v[2], qw = v[3];
  } else {
    if (!n || !n.IsMap()) w.Fail("expected a quaternion {x, y, z, w}");
    x = Number(n["x"], w / "x"), y = Number(n["y"], w / "y"), z = Number(n["z"], w / "z");
    qw = Number(n["w"], w / "w");
  }
  Eigen::Quaterniond q(qw, x, y, z);
  if (std::abs(q.norm() - 1) > 1e-6) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", q.norm());
    w.Fail(std::string("a quaternion of norm ") + buf + ", not a unit one (1 within 1e-6)");
  }
  return q.normalized();
}

// geometry_msgs/Pose; an absent pose is the identity.
Eigen::Isometry3d PoseOf(const YAML::Node& n, const Where& w) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (!n) return t;
  if (!n.IsMap()) w.Fail("expected a pose {position, orientation}");
  if (n["position"]) t.translation() = Point(n["position"], w / "position");
  if (n["orientation"])
    t.linear() = Orientation(n["orientation"], w / "orientation").toRotationMatrix();
  return t;
}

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

JointValues JointState(const YAML::Node& n, const Where& w) {
  JointValues out;
  if (!n) return out;
  const YAML::Node names = n["name"], positions = n["position"];
  if (!names || !names.IsSequence()) (w / "name").Fail("expected a list of joint names");
  const std::vector<double> values = Numbers(positions, w / "position");
  if (values.size() != names.size()) {
    (w / "position")
        .Fail(std::to_string(values.size()) + " positions for " + std::to_string(names.size()) +
              " names");
  }
  for (std::size_t i = 0; i < names.size(); ++i) out[names[i].as<std::string>()] = values[i];
  return out;
}

}  // namespace

MoveItScene ReadMoveItScene(const std::string& path) {
  const YAML::Node doc = Load(path);
  MoveItScene out;
  const Where root{path, "scene"};
  if (!doc["world"] && !doc["robot_state"]) {
    throw InputError(path +
                     ": not a planning scene (moveit_msgs/PlanningScene has world and "
                     "robot_state)");
  }
  if (doc["robot_state"] && doc["robot_state"]["joint_state"]) {
    out.robot_state =
        JointState(doc["robot_state"]["joint_state"], Where{path, "robot_state.joint_state"});
  }
  if (doc["robot_state"] && doc["robot_state"]["attached_collision_objects"] &&
      doc["robot_state"]["attached_collision_objects"].size() > 0) {
    out.notes.push_back(path + ": robot_state.attached_collision_objects are not read yet (" +
                        std::to_string(doc["robot_state"]["attached_collision_objects"].size()) +
                        " skipped)");
  }
  if (doc["allowed_collision_matrix"]) {
    out.notes.push_back(path +
                        ": allowed_collision_matrix is not read yet (the SRDF's "
                        "disable_collisions are, with scene new --srdf)");
  }
  const YAML::Node objects = doc["world"] ? doc["world"]["collision_objects"] : YAML::Node();
  if (!objects) return out;
  if (!objects.IsSequence()) Where{path, "world.collision_objects"}.Fail("expected a list");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node o = objects[i];
    const Where w = Where{path, "world.collision_objects"}[i];
    const std::string id = o["id"] ? o["id"].as<std::string>() : "object" + std::to_string(i);
    const std::string frame =
        o["header"] && o["header"]["frame_id"] ? o["header"]["frame_id"].as<std::string>() : "";
    if (o["operation"] && o["operation"].IsScalar()) {
      const std::string op = o["operation"].as<std::string>();
      if (op == "1" || op == "remove" || op == "REMOVE") {
        out.notes.push_back(w.key + " '" + id + "': a REMOVE, skipped");
        continue;
      }
    }
    for (const char* key : {"meshes", "planes"}) {
      if (o[key] && o[key].size() > 0) {
        (w / key).Fail(std::string(key) +
                       " are not read yet: model them as primitives or put "
                       "them in the MJCF scene");
      }
    }
    const Eigen::Isometry3d object_pose = PoseOf(o["pose"], w / "pose");
    const YAML::Node prims = o["primitives"], poses = o["primitive_poses"];
    if (!prims || !prims.IsSequence()) continue;
    if (!poses || !poses.IsSequence() || poses.size() != prims.size()) {
      (w / "primitive_poses").Fail("expected one pose per primitive");
    }
    for (std::size_t k = 0; k < prims.size(); ++k) {
      const Where pw = (w / "primitives")[k];
      const std::string type = PrimitiveType(prims[k]["type"], pw / "type");
      const std::vector<double> d = Numbers(prims[k]["dimensions"], pw / "dimensions");
      const Eigen::Isometry3d pose = object_pose * PoseOf(poses[k], (w / "primitive_poses")[k]);
      const std::string name = prims.size() == 1 ? id : id + "_" + std::to_string(k);
      out.objects.push_back({frame, Primitive(type, d, pose, name, pw)});
    }
  }
  return out;
}

MoveItRequest ReadMoveItRequest(const std::string& path) {
  const YAML::Node doc = Load(path);
  if (!doc["start_state"] && !doc["goal_constraints"]) {
    throw InputError(path +
                     ": not a motion plan request (moveit_msgs/MotionPlanRequest has "
                     "start_state and goal_constraints)");
  }
  MoveItRequest out;
  if (doc["group_name"]) out.group = doc["group_name"].as<std::string>();
  if (doc["start_state"] && doc["start_state"]["joint_state"]) {
    out.start = JointState(doc["start_state"]["joint_state"], {path, "start_state.joint_state"});
  }
  const YAML::Node goals = doc["goal_constraints"];
  if (!goals || !goals.IsSequence() || goals.size() == 0) {
    Where{path, "goal_constraints"}.Fail("expected a list of goal constraint sets");
  }
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const Where w = Where{path, "goal_constraints"}[i];
    const YAML::Node joints = goals[i]["joint_constraints"];
    if (!joints || !joints.IsSequence() || joints.size() == 0) {
      (w / "joint_constraints")
          .Fail("no joint constraints (position and orientation goals are not read yet)");
    }
    JointValues goal;
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const Where jw = (w / "joint_constraints")[k];
      if (!joints[k]["joint_name"]) (jw / "joint_name").Fail("expected a joint name");
      goal[joints[k]["joint_name"].as<std::string>()] =
          Number(joints[k]["position"], jw / "position");
    }
    out.goals.push_back(goal);
  }
  if (out.goals.size() > 1) {
    out.notes.push_back(path + ": " + std::to_string(out.goals.size()) +
                        " goal constraint sets: the first is planned to");
  }
  return out;
}

JointVector ArmValues(const Scene& scene, const JointValues& values, const std::string& what) {
  JointVector q;
  std::string missing;
  for (int i = 0; i < kArmJoints; ++i) {
    const auto it = values.find(scene.joint_names()[i]);
    if (it == values.end()) {
      missing += (missing.empty() ? "" : ", ") + scene.joint_names()[i];
      continue;
    }
    q[i] = it->second;
  }
  if (!missing.empty()) throw InputError(what + ": no value for the arm's joints " + missing);
  return q;
}

std::string ImportMoveItScene(const std::string& scene_yaml, const std::string& robot,
                              const std::string& out, const UrdfImportOptions& urdf,
                              std::vector<std::string>* notes) {
  const MoveItScene moveit = ReadMoveItScene(scene_yaml);
  std::vector<std::string> robot_notes;
  // Where the frames the objects name are: the robot's scene compiled alone, only when an
  // object is in a frame other than the world.
  ModelPtr model;
  DataPtr data;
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
    mj_kinematics(model.get(), data.get());
  };
  std::vector<Obstacle> obstacles;
  for (const MoveItScene::Object& object : moveit.objects) {
    Obstacle o = object.obstacle;
    const std::string& frame = object.frame;
    if (!frame.empty() && frame != "world" && frame != "/world") {
      frames();
      const std::string body_name = frame[0] == '/' ? frame.substr(1) : frame;
      const int body = mj_name2id(model.get(), mjOBJ_BODY, body_name.c_str());
      if (body < 0) {
        throw InputError(scene_yaml + ": object '" + o.name + "': its frame '" + frame +
                         "' is neither the world nor a link of the robot");
      }
      if (model->body_weldid[body] != 0) {
        throw InputError(scene_yaml + ": object '" + o.name + "': its frame '" + frame +
                         "' moves with the robot (an attached object: not read yet)");
      }
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.translation() = Eigen::Vector3d(data->xpos + 3 * body);
      t.linear() =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->xmat + 9 * body);
      o.pos = t * o.pos;
      o.from = t * o.from;
      o.to = t * o.to;
      const Eigen::Quaterniond q(
          t.linear() *
          Eigen::Quaterniond(o.quat[0], o.quat[1], o.quat[2], o.quat[3]).toRotationMatrix());
      o.quat = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    }
    obstacles.push_back(o);
  }
  const std::string text =
      NewScene(robot, out, obstacles, 0.0, Eigen::Vector3d::Zero(), urdf, &robot_notes);
  if (notes) {
    *notes = robot_notes;
    notes->insert(notes->end(), moveit.notes.begin(), moveit.notes.end());
  }
  return text;
}

}  // namespace urplan
