#include "src/model/moveit_request.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "src/model/moveit_yaml.h"
#include "src/model/mujoco_ptr.h"

namespace urplan {

using namespace moveit_yaml;

namespace {

double Tolerance(const YAML::Node& n, const Where& w) {
  if (!n) return 0;
  const double t = Number(n, w);
  if (t < 0) w.Fail("a tolerance is not negative");
  return t;
}

std::string Text(const YAML::Node& n) { return n && n.IsScalar() ? n.as<std::string>() : ""; }

std::string FrameOf(const YAML::Node& c) {
  return c["header"] ? Text(c["header"]["frame_id"]) : "";
}

MoveItPoseGoal PoseGoalOf(const YAML::Node& position, const YAML::Node& orientation, const Where& w,
                          std::vector<std::string>* notes) {
  MoveItPoseGoal g;
  const Where pw = (w / "position_constraints")[0], ow = (w / "orientation_constraints")[0];
  g.link = Text(position["link_name"]);
  if (g.link.empty()) (pw / "link_name").Fail("expected a link name");
  if (Text(orientation["link_name"]) != g.link) {
    (ow / "link_name")
        .Fail("'" + Text(orientation["link_name"]) + "', not the position constraint's link '" +
              g.link + "': a pose goal is one link's position and orientation");
  }
  g.frame = FrameOf(position);
  g.orientation_frame = FrameOf(orientation);
  if (position["target_point_offset"]) {
    g.offset = Point(position["target_point_offset"], pw / "target_point_offset");
  }
  const YAML::Node region = position["constraint_region"];
  const Where rw = pw / "constraint_region";
  if (!region || !region.IsMap()) rw.Fail("expected a region {primitives, primitive_poses}");
  const YAML::Node prims = region["primitives"], poses = region["primitive_poses"];
  if (!prims || !prims.IsSequence() || prims.size() == 0) {
    (rw / "primitives").Fail("expected a box or sphere the link's point is to be in");
  }
  if (!poses || !poses.IsSequence() || poses.size() != prims.size()) {
    (rw / "primitive_poses").Fail("expected one pose per primitive");
  }
  if (prims.size() > 1) {
    notes->push_back(rw.key + ": " + std::to_string(prims.size()) +
                     " primitives: the first one's centre is the goal");
  }
  const std::string type = Text(prims[0]["type"]);
  const std::vector<double> d =
      Numbers(prims[0]["dimensions"], (rw / "primitives")[0] / "dimensions");
  if ((type == "1" || type == "box" || type == "BOX") && d.size() == 3) {
    g.position_tolerance = std::min({d[0], d[1], d[2]}) / 2;
  } else if ((type == "2" || type == "sphere" || type == "SPHERE") && d.size() == 1) {
    g.position_tolerance = d[0];
  } else {
    ((rw / "primitives")[0])
        .Fail("expected a box (type 1, 3 dimensions) or a sphere (type 2, 1 dimension)");
  }
  const Eigen::Isometry3d region_pose = PoseOf(poses[0], (rw / "primitive_poses")[0]);
  g.position = region_pose.translation();
  g.orientation = Orientation(orientation["orientation"], ow / "orientation");
  g.rotation_tolerance = {
      Tolerance(orientation["absolute_x_axis_tolerance"], ow / "absolute_x_axis_tolerance"),
      Tolerance(orientation["absolute_y_axis_tolerance"], ow / "absolute_y_axis_tolerance"),
      Tolerance(orientation["absolute_z_axis_tolerance"], ow / "absolute_z_axis_tolerance")};
  return g;
}

}  // namespace

MoveItRequest ReadMoveItRequest(const std::string& path) {
  const YAML::Node doc = Load(path);
  if (!doc["start_state"] && !doc["goal_constraints"]) {
    throw InputError(path +
                     ": not a motion plan request (moveit_msgs/MotionPlanRequest has "
                     "start_state and goal_constraints)");
  }
  MoveItRequest out;
  out.path = path;
  out.group = Text(doc["group_name"]);
  if (doc["start_state"] && doc["start_state"]["joint_state"]) {
    out.start = JointState(doc["start_state"]["joint_state"], {path, "start_state.joint_state"});
  }
  if (doc["allowed_planning_time"]) {
    out.allowed_planning_time =
        Number(doc["allowed_planning_time"], {path, "allowed_planning_time"});
  }
  for (const char* key : {"path_constraints", "trajectory_constraints"}) {
    const YAML::Node n = doc[key];
    if (n && n.IsMap() && n.size() > 0) {
      bool any = false;
      for (const auto& item : n) any = any || (item.second.IsSequence() && item.second.size() > 0);
      if (any) {
        out.notes.push_back(path + ": " + key +
                            " are not followed (urplan plans free paths; the goal constraints "
                            "are read)");
      }
    }
  }
  const YAML::Node goals = doc["goal_constraints"];
  if (!goals || !goals.IsSequence() || goals.size() == 0) {
    Where{path, "goal_constraints"}.Fail("expected a list of goal constraint sets");
  }
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const Where w = Where{path, "goal_constraints"}[i];
    const YAML::Node set = goals[i];
    if (!set.IsMap()) w.Fail("expected a moveit_msgs/Constraints");
    MoveItGoalSet goal;
    goal.name = Text(set["name"]);
    auto count = [&](const char* key) {
      const YAML::Node n = set[key];
      if (n && !n.IsSequence()) (w / key).Fail("expected a list");
      return n ? n.size() : std::size_t{0};
    };
    const std::size_t joints = count("joint_constraints"),
                      positions = count("position_constraints"),
                      orientations = count("orientation_constraints");
    if (count("visibility_constraints") > 0) {
      (w / "visibility_constraints").Fail("visibility constraints are not supported");
    }
    if (joints > 0 && positions + orientations > 0) {
      w.Fail("joint constraints together with position or orientation constraints: give one kind");
    }
    if (joints > 0) {
      const YAML::Node list = set["joint_constraints"];
      for (std::size_t k = 0; k < joints; ++k) {
        const Where jw = (w / "joint_constraints")[k];
        MoveItJointGoal j;
        j.joint = Text(list[k]["joint_name"]);
        if (j.joint.empty()) (jw / "joint_name").Fail("expected a joint name");
        j.position = Number(list[k]["position"], jw / "position");
        j.above = Tolerance(list[k]["tolerance_above"], jw / "tolerance_above");
        j.below = Tolerance(list[k]["tolerance_below"], jw / "tolerance_below");
        goal.joints.push_back(j);
      }
    } else if (positions == 1 && orientations == 1) {
      goal.pose = PoseGoalOf(set["position_constraints"][0], set["orientation_constraints"][0], w,
                             &out.notes);
    } else if (positions + orientations > 0) {
      w.Fail(std::to_string(positions) + " position and " + std::to_string(orientations) +
             " orientation constraints: a pose goal is one of each, on one link (urplan's pose "
             "goals are whole poses)");
    } else {
      w.Fail("no joint, position or orientation constraints");
    }
    out.goals.push_back(goal);
  }
  return out;
}

namespace {

// The world pose of a body fixed to the world (its pose at qpos0), or the world's for "" and
// "world"; InputError naming `what` otherwise.
Pose FixedFrame(const Scene& scene, const std::string& frame, const std::string& what) {
  const std::string name = !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
  if (name.empty() || name == "world") return {};
  const mjModel* m = scene.model();
  const int body = mj_name2id(m, mjOBJ_BODY, name.c_str());
  if (body < 0) throw InputError(what + ": frame '" + frame + "' is neither the world nor a link");
  if (m->body_weldid[body] != 0) {
    throw InputError(what + ": frame '" + frame + "' moves with the robot; give the goal in the " +
                     "world or a fixed link");
  }
  DataPtr d = MakeData(m);
  mj_kinematics(m, d.get());
  Pose p;
  p.pos = Eigen::Vector3d(d->xpos + 3 * body);
  p.rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
  return p;
}

// The shortest text that reads back as v.
std::string Fixed(double v) {
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace

SceneOptions RequestSceneOptions(const MoveItRequest& request, SceneOptions options) {
  if (options.joint_names.empty() && options.group.empty() && !request.group.empty()) {
    options.group = request.group;
    options.group_required = false;
  }
  return options;
}

Problem ProblemFromMoveItRequest(const MoveItRequest& request, const Scene& scene,
                                 const std::string& scene_path, std::vector<std::string>* notes) {
  const std::string& file = request.path;
  Problem p;
  p.path = file;
  p.scene_path = scene_path;
  p.scene_options = scene.options();
  p.start = ArmValues(scene, request.start, file + ": start_state.joint_state");
  const mjModel* m = scene.model();
  std::vector<JointVector> goals;
  for (std::size_t i = 0; i < request.goals.size(); ++i) {
    const MoveItGoalSet& set = request.goals[i];
    const std::string key = file + ": goal_constraints[" + std::to_string(i) + "]";
    if (set.pose) {
      if (request.goals.size() > 1) {
        throw InputError(key + ": a pose goal among " + std::to_string(request.goals.size()) +
                         " goal sets: urplan plans to one pose goal, or to any of several " +
                         "joint goals");
      }
      const MoveItPoseGoal& g = *set.pose;
      const Pose frame = FixedFrame(scene, g.frame, key + ".position_constraints[0]");
      const Pose oframe =
          FixedFrame(scene, g.orientation_frame, key + ".orientation_constraints[0]");
      if (mj_name2id(m, mjOBJ_BODY, g.link.c_str()) < 0) {
        throw InputError(key + ".position_constraints[0].link_name: '" + g.link +
                         "' is not a link of the model");
      }
      Pose target;
      target.pos = frame.pos + frame.rot * g.position;
      target.rot = oframe.rot * g.orientation.toRotationMatrix();
      PoseTarget t;
      t.frame = PoseFrame::kWorld;
      t.pose = ToPendant(target);
      t.site = g.link + ":" + Fixed(g.offset.x()) + "," + Fixed(g.offset.y()) + "," +
               Fixed(g.offset.z());
      p.goal_pose = t;
      if (notes) {
        notes->push_back(key + ": the pose of " + g.link +
                         " is planned to exactly (within any tolerance given)");
      }
      continue;
    }
    JointValues values;
    for (std::size_t k = 0; k < set.joints.size(); ++k) {
      const MoveItJointGoal& j = set.joints[k];
      const std::string at = key + ".joint_constraints[" + std::to_string(k) + "]";
      if (mj_name2id(m, mjOBJ_JOINT, j.joint.c_str()) < 0) {
        throw InputError(at + ".joint_name: '" + j.joint + "' is not a joint of the model");
      }
      values[j.joint] = j.position;
    }
    JointVector q = ArmValues(scene, values, key + ".joint_constraints");
    for (const MoveItJointGoal& j : set.joints) {
      const auto& names = scene.joint_names();
      const auto it = std::find(names.begin(), names.end(), j.joint);
      if (it == names.end()) {
        if (notes) notes->push_back(key + ": " + j.joint + " is not an arm joint: not planned");
        continue;
      }
      const int a = static_cast<int>(it - names.begin());
      // Onto the limit when the tolerance reaches inside it.
      if (q[a] > scene.upper()[a] && q[a] - j.below <= scene.upper()[a]) {
        q[a] = scene.upper()[a];
      } else if (q[a] < scene.lower()[a] && q[a] + j.above >= scene.lower()[a]) {
        q[a] = scene.lower()[a];
      } else {
        continue;
      }
      if (notes) {
        notes->push_back(
            key + ": " + j.joint + " = " + Fixed(j.position) +
            " is outside its limit by less than its tolerance: the limit is planned to");
      }
    }
    goals.push_back(q);
  }
  if (!goals.empty()) {
    p.goal = goals[0];
    p.more_goals.assign(goals.begin() + 1, goals.end());
  }
  return p;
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

}  // namespace urplan
