// A task file (issue 26; mjcf/tasks/ holds examples): a scene, a start and a list of steps.
//   {"scene": "../scenes/pick_place.xml", "start_deg": [6] (or "start": radians),
//    "gripper": ["tool0"],              the links a carried part may touch (attach may name its
//    own) "planner": "rrt-connect", "seed": 1, "padding": 0.001,             (optional; as `plan`)
//    "joints", "tcp_site", "exclude":                                   (optional; as a problem)
//    "steps": [
//      {"move": [6 joints], "deg": true}       a planned joint move to joints (radians unless deg)
//      {"move": POSE_GOAL, "planner": "rrt"}   ... or to a TCP pose, as a problem's "goal_pose"
//      {"line": [6] or "p[...]", "frame": "tool", "v": 0.1, "a": 0.5, "mm": false}
//                                              a straight TCP line (movel): in the tool frame an
//                                              offset from where the TCP is; in "base" or "world"
//                                              the absolute target (or an offset: "relative":
//                                              true); v (m/s) and a (m/s^2) as movel runs it
//      {"io": {"tool": N, "value": true}}      set_tool_digital_out(N, True)
//      {"io": {"digital": N, "value": false}}  set_digital_out(N, False)
//      {"sleep": S}                            seconds
//      {"attach": "OBJECT", "gripper": [...]}  the scene body (its geoms) or geom OBJECT moves with
//                                              the TCP from here on
//        "payload": {"mass": KG, "cog": [x, y, z]}  (optional) its mass and centre of gravity in
//                                              the tool flange frame (m); default: the body's
//                                              MJCF inertial (a geom object must give it)
//      {"detach": "OBJECT"}                    ... and stays where it is let go
//    ]}
// Every error names the file, the step's index and the field.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "src/core/pose.h"
#include "src/core/task_motion.h"
#include "src/core/types.h"
#include "src/model/scene.h"

namespace urplan {

// movel's defaults for a line that leaves them out (URScript's own: a = 1.2 m/s^2, v = 0.25 m/s).
inline constexpr double kDefaultLineA = 1.2;
inline constexpr double kDefaultLineV = 0.25;

enum class LineFrame { kTool, kBase, kWorld };

struct TaskSpecStep {
  TaskMotionStep::Kind kind = TaskMotionStep::Kind::kMove;
  int index = 0;
  // move
  std::optional<JointVector> goal;
  std::optional<PoseTarget> goal_pose;
  std::string branch = "nearest";
  std::string planner;  // empty: the task's
  // line
  PendantPose line{};  // metres and a rotation vector
  LineFrame frame = LineFrame::kTool;
  bool relative = true;
  double a = kDefaultLineA, v = kDefaultLineV;
  // io, sleep, attach/detach
  bool tool = true;
  int pin = 0;
  bool value = false;
  double seconds = 0.0;
  std::string object;
  std::vector<std::string> gripper;
  // attach: the part's payload as the task gives it (empty: from the model's inertial).
  std::optional<double> payload_mass;
  Eigen::Vector3d payload_cog = Eigen::Vector3d::Zero();
};

struct TaskSpec {
  std::string path;
  std::string scene_path;  // resolved relative to the task file
  SceneOptions scene_options;
  JointVector start = JointVector::Zero();
  bool degrees = false;
  std::vector<std::string> gripper;
  std::string planner = "rrt-connect";
  std::uint64_t seed = 1;
  double padding = 0.001;
  std::vector<TaskSpecStep> steps;
};

// Throws InputError naming the file, the step and the field.
TaskSpec LoadTask(const std::string& path);
TaskSpec ParseTask(const std::string& text, const std::string& path);

}  // namespace urplan
