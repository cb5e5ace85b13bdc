#include "src/app/moveit.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>

#include "src/app/moveit_yaml.h"
#include "src/edit/mjcf_file.h"
#include "src/edit/new_scene.h"
#include "src/model/mujoco_handlers.h"
#include "src/model/mujoco_ptr.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

using namespace moveit_yaml;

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
