// A task's motion as one value (issue 26): what `urplan task plan` makes, what its output file and
// the exported URScript program hold, and what the task certifier proves. Steps in order: joint
// moves (movej waypoints), straight TCP lines (movel), tool or controller digital outputs, sleeps,
// and the attaching and releasing of scene objects, which from then on move with the TCP.
#pragma once

#include <string>
#include <vector>

#include "src/core/path.h"
#include "src/core/pose.h"
#include "src/core/timing.h"

namespace urplan {

struct TaskMotionStep {
  enum class Kind { kMove, kLine, kIo, kSleep, kAttach, kDetach } kind = Kind::kMove;
  int index = 0;  // the task file's step it comes from (0-based)
  // kMove: the movej waypoints, the step's start first (certified from where the previous step
  // really ends; a program does not state it); each movej with `move` (r = 0).
  Path path;
  MoveParameters move{1.0, 1.0, 0.0, 0.0};
  // kLine: the TCP's target in the arm's base frame as movel states it, p[x, y, z, rx, ry, rz]
  // (what is certified is FromPendant of exactly these numbers); movel's tool acceleration
  // (m/s^2) and speed (m/s).
  PendantPose target{};
  double a = 0.0, v = 0.0;
  // kIo: set_tool_digital_out(pin, value) when `tool`, else set_digital_out(pin, value).
  bool tool = true;
  int pin = 0;
  bool value = false;
  double seconds = 0.0;  // kSleep
  // kAttach / kDetach: the object (a body or geom of the scene, by name) and, for kAttach, the
  // bodies it may touch while carried (the gripper's links).
  std::string object;
  std::vector<std::string> gripper;
  // kAttach: the part's payload, which the program adds to the tool's at the attach and takes
  // off at the detach (set_target_payload): its mass (kg, > 0) and centre of gravity in the tool
  // flange frame (metres). From the part's MJCF inertial, or the task's "payload".
  double payload_mass = 0.0;
  Eigen::Vector3d payload_cog = Eigen::Vector3d::Zero();
};

struct TaskMotion {
  JointVector start = JointVector::Zero();
  std::vector<TaskMotionStep> steps;
};

// The step kind's name: "move", "line", "io", "sleep", "attach", "detach".
const char* TaskStepKindName(TaskMotionStep::Kind kind);

// Exactly the same motion (targets, parameters, outputs, objects; a move's first waypoint, its
// start, is not compared), for read-back checks.
bool SameTaskMotion(const TaskMotion& a, const TaskMotion& b);

}  // namespace urplan
