#include "src/model/problem.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "src/core/joint_input.h"
#include "src/model/moveit_request.h"
#include "src/platform/atomic_file.h"

namespace urplan {

using nlohmann::json;

// Reads "<name>_deg" (degrees) or "<name>" (radians); exactly one must be present.
JointVector ReadConfiguration(const json& doc, const std::string& name, const std::string& file,
                              bool* degrees) {
  const bool has_deg = doc.contains(name + "_deg"), has_rad = doc.contains(name);
  if (has_deg == has_rad) {
    throw InputError(file + ": give exactly one of '" + name + "_deg' (degrees) or '" + name +
                     "' (radians)");
  }
  const std::string field = has_deg ? name + "_deg" : name;
  const json& value = doc.at(field);
  const std::string what = file + ": field '" + field + "'";
  if (!value.is_array()) throw InputError(what + " must be an array of 6 numbers");
  std::vector<double> values;
  for (const json& v : value) {
    if (!v.is_number()) throw InputError(what + " must hold numbers only");
    values.push_back(v.get<double>());
  }
  *degrees = has_deg;
  return ToJointVector(values, has_deg, what);
}

PoseGoal ReadPoseGoal(const json& value, const std::string& what) {
  PoseGoal goal;
  const json* pose = &value;
  bool mm = false;
  PoseTarget target;
  if (value.is_object()) {
    for (const auto& [key, item] : value.items()) {
      if (key != "pose" && key != "frame" && key != "mm" && key != "site" && key != "branch") {
        throw InputError(what + ": unknown field '" + key +
                         "' (known: pose, frame, mm, site, branch)");
      }
      if (key != "pose" && key != "mm" && !item.is_string()) {
        throw InputError(what + ": '" + key + "' must be a string");
      }
    }
    if (!value.contains("pose")) throw InputError(what + ": 'pose' is missing");
    pose = &value.at("pose");
    if (value.contains("mm")) {
      if (!value["mm"].is_boolean()) throw InputError(what + ": 'mm' must be true or false");
      mm = value["mm"].get<bool>();
    }
    if (value.contains("frame")) {
      target.frame = ParsePoseFrame(value["frame"].get<std::string>(), what + ": 'frame'");
    }
    if (value.contains("site")) target.site = value["site"].get<std::string>();
    if (value.contains("branch")) {
      goal.branch = value["branch"].get<std::string>();
      if (goal.branch != "nearest" && goal.branch != "any") {
        throw InputError(what + ": 'branch' is '" + goal.branch + "'; give nearest or any");
      }
    }
  }
  if (pose->is_string()) {
    target.pose = ParsePendantPose(pose->get<std::string>(), mm, what);
  } else if (pose->is_array()) {
    std::vector<double> values;
    for (const json& v : *pose) {
      if (!v.is_number()) throw InputError(what + " must hold numbers only");
      values.push_back(v.get<double>());
    }
    target.pose = ToPendantPose(values, mm, what);
  } else {
    throw InputError(what + " must be \"p[x, y, z, rx, ry, rz]\", six numbers or an object");
  }
  goal.target = target;
  return goal;
}

SceneOptions ReadSceneOptions(const json& doc, const std::string& path) {
  SceneOptions options;
  if (doc.contains("joints")) {
    const json& joints = doc["joints"];
    if (!joints.is_array()) throw InputError(path + ": field 'joints' must be an array of names");
    for (const json& j : joints) {
      if (!j.is_string()) throw InputError(path + ": field 'joints' must hold joint names");
      options.joint_names.push_back(j.get<std::string>());
    }
  }
  if (doc.contains("group")) {
    if (!doc["group"].is_string()) {
      throw InputError(path + ": field 'group' must be the name of a joint group (an SRDF's)");
    }
    options.group = doc["group"].get<std::string>();
  }
  // "tcp_site" keeps its name from when the TCP could only be a site; it takes what --tcp takes.
  if (doc.contains("tcp_site")) {
    if (!doc["tcp_site"].is_string()) {
      throw InputError(path +
                       ": field 'tcp_site' must be a site name or BODY[:X,Y,Z] (a body and an "
                       "offset in its frame, metres)");
    }
    options.tcp = doc["tcp_site"].get<std::string>();
  }
  if (doc.contains("exclude")) {
    const json& exclude = doc["exclude"];
    const std::string what = path + ": field 'exclude'";
    if (!exclude.is_array()) {
      throw InputError(what + " must be an array of body pairs, [[\"BODY\", \"BODY\"], ...]");
    }
    for (std::size_t i = 0; i < exclude.size(); ++i) {
      const json& item = exclude[i];
      const std::string at = what + "[" + std::to_string(i) + "]";
      if (item.is_string()) {
        options.exclude.push_back(ParseBodyPair(item.get<std::string>(), at));
      } else if (item.is_array() && item.size() == 2 && item[0].is_string() &&
                 item[1].is_string()) {
        options.exclude.emplace_back(item[0].get<std::string>(), item[1].get<std::string>());
      } else {
        throw InputError(at + " must be two body names, [\"BODY\", \"BODY\"] or \"BODY:BODY\"");
      }
    }
  }
  return options;
}

Problem LoadProblem(const std::string& path) { return ParseProblem(ReadFileBytes(path), path); }

Problem ParseProblem(const std::string& text, const std::string& path) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(path + ": the file is empty");
  }
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object()) throw InputError(path + ": expected a JSON object");
  if (!doc.contains("scene") || !doc["scene"].is_string()) {
    throw InputError(path + ": field 'scene' (path of the MJCF scene) is missing or not a string");
  }
  Problem problem;
  problem.path = path;
  std::filesystem::path scene = doc["scene"].get<std::string>();
  if (scene.is_relative()) scene = std::filesystem::path(path).parent_path() / scene;
  problem.scene_path = scene.lexically_normal().string();
  bool start_deg = false, goal_deg = false;
  problem.scene_options = ReadSceneOptions(doc, path);
  // A configuration by name ("start": "home"): the scene's <key> of that name, so the scene is
  // loaded here (through the model cache) for a problem that names one.
  std::shared_ptr<const Scene> loaded;
  auto named = [&](const std::string& field) {
    const std::string name = doc[field].get<std::string>();
    if (!loaded) loaded = Scene::Load(problem.scene_path, problem.scene_options);
    if (const auto q = loaded->NamedConfiguration(name)) return *q;
    const std::vector<std::string> names = loaded->ConfigurationNames();
    throw InputError(path + ": field '" + field + "': " + problem.scene_path +
                     " has no configuration named '" + name + "' (" +
                     (names.empty() ? std::string("it has none; an SRDF's group_states come in "
                                                  "with scene new --srdf, or write a <key>")
                                    : "it has: " + JoinNames(names)) +
                     ")");
  };
  if (doc.contains("request")) {
    // A MoveIt motion plan request gives the start and goals (src/model/moveit_request.h).
    if (!doc["request"].is_string()) {
      throw InputError(path + ": field 'request' must be the path of a MoveIt request (YAML)");
    }
    for (const char* key : {"start", "start_deg", "goal", "goal_deg", "goal_pose"}) {
      if (doc.contains(key)) {
        throw InputError(path + ": field '" + key +
                         "' beside 'request': the request gives the start and goals");
      }
    }
    std::filesystem::path request = doc["request"].get<std::string>();
    if (request.is_relative()) request = std::filesystem::path(path).parent_path() / request;
    const MoveItRequest r = ReadMoveItRequest(request.lexically_normal().string());
    const SceneOptions options = RequestSceneOptions(r, problem.scene_options);
    const std::shared_ptr<const Scene> scene = Scene::Load(problem.scene_path, options);
    Problem from = ProblemFromMoveItRequest(r, *scene, problem.scene_path, nullptr);
    from.path = path;
    from.scene_options = options;
    return from;
  }
  const bool start_named = doc.contains("start") && doc["start"].is_string();
  problem.start = start_named ? named("start") : ReadConfiguration(doc, "start", path, &start_deg);
  if (start_named && doc.contains("start_deg")) {
    throw InputError(path + ": give exactly one of 'start_deg' (degrees) or 'start' (radians)");
  }
  if (doc.contains("goal") && doc["goal"].is_string() && !doc.contains("goal_pose")) {
    if (doc.contains("goal_deg")) {
      throw InputError(path + ": give exactly one of 'goal_deg' (degrees) or 'goal' (radians)");
    }
    problem.goal = named("goal");
  } else if (doc.contains("goal_pose")) {
    if (doc.contains("goal") || doc.contains("goal_deg")) {
      throw InputError(path + ": give one goal: 'goal_pose' or 'goal_deg' or 'goal', not two");
    }
    const PoseGoal goal = ReadPoseGoal(doc.at("goal_pose"), path + ": field 'goal_pose'");
    problem.goal_pose = goal.target;
    problem.goal_branch = goal.branch;
  } else {
    problem.goal = ReadConfiguration(doc, "goal", path, &goal_deg);
  }
  problem.degrees = start_deg || goal_deg;
  return problem;
}

SceneOptions SceneOverrides::Apply(SceneOptions options) const {
  if (!joints.empty()) options.joint_names = joints;
  if (tcp) options.tcp = *tcp;
  options.exclude.insert(options.exclude.end(), exclude.begin(), exclude.end());
  return options;
}

ProblemScene LoadProblemScene(const std::string& path, const SceneOverrides& overrides) {
  ProblemScene out;
  out.problem = LoadProblem(path);
  out.scene = Scene::Load(out.problem.scene_path, overrides.Apply(out.problem.scene_options));
  return out;
}

}  // namespace urplan
