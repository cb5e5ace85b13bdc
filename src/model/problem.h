// A planning problem as a JSON file: the scene, and start and goal configurations.
//   {"scene": "../scenes/seed_workspace.xml", "start_deg": [6], "goal_deg": [6]}
// ("start"/"goal" in radians instead, or the name of one of the scene's configurations, its
// <key>s: "start": "home"; optional "joints": [6 names] or "group": "manipulator", "tcp_site": the
// TCP as --tcp takes it, a site name or "BODY:X,Y,Z"; "exclude": [["BODY", "BODY"], ...] or
// ["BODY:BODY"], body pairs urplan does not check, SceneOptions::exclude). The goal may be a TCP
// pose instead:
//   "goal_pose": "p[x, y, z, rx, ry, rz]" (or six numbers), in the arm's base frame, or
//   "goal_pose": {"pose": "p[...]" or [6], "frame": "base"|"world", "mm": false,
//                 "site": "flange" (default: the TCP), "branch": "nearest"|"any"}.
// Or the start and goals from a MoveIt motion plan request, "request": "request0001.yaml"
// (src/model/moveit_request.h; relative to the problem file; no start or goal beside it).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/core/types.h"
#include "src/model/scene.h"

namespace urplan {

struct Problem {
  std::string path;        // the problem file
  std::string scene_path;  // resolved relative to the problem file
  SceneOptions scene_options;
  JointVector start = JointVector::Zero();
  JointVector goal = JointVector::Zero();  // zero when the goal is a pose
  // Further goals (a MoveIt request's other goal constraint sets): the path may end on any of
  // `goal` and these, for the planners that grow toward several goals at once
  // (SearchAlgorithm::MultipleGoals); the others plan to the first valid one.
  std::vector<JointVector> more_goals;
  std::optional<PoseTarget> goal_pose;
  std::string goal_branch = "nearest";  // with goal_pose: "nearest" or "any"
  bool degrees = false;                 // whether the file gave degrees (for messages)
};

// Reads and checks a problem file. Throws InputError naming the file and field.
Problem LoadProblem(const std::string& path);
// The same from the file's text; `path` names it in messages and anchors a relative scene path.
Problem ParseProblem(const std::string& text, const std::string& path);

// The pieces of a problem file that other files (tasks) share. ReadConfiguration reads
// "<name>_deg" (degrees) or "<name>" (radians) of `doc`, exactly one of them, naming `file`.
JointVector ReadConfiguration(const nlohmann::json& doc, const std::string& name,
                              const std::string& file, bool* degrees);
// A pose goal: "p[x, y, z, rx, ry, rz]", six numbers, or {"pose", "frame", "mm", "site",
// "branch"}; `what` names the field in errors.
struct PoseGoal {
  PoseTarget target;
  std::string branch = "nearest";
};
PoseGoal ReadPoseGoal(const nlohmann::json& value, const std::string& what);
// "joints", "tcp_site" and "exclude" of `doc` (each optional).
SceneOptions ReadSceneOptions(const nlohmann::json& doc, const std::string& path);

// What a caller sets over a problem's (or the defaults') scene options: the arm's joints when
// not empty, the TCP when given.
struct SceneOverrides {
  std::vector<std::string> joints;
  std::optional<std::string> tcp;
  std::vector<std::pair<std::string, std::string>> exclude;  // added to the problem's
  SceneOptions Apply(SceneOptions options) const;
};

// A problem and its scene, loaded with the overrides.
struct ProblemScene {
  Problem problem;
  std::shared_ptr<const Scene> scene;
};
ProblemScene LoadProblemScene(const std::string& path, const SceneOverrides& overrides = {});

}  // namespace urplan
