#include "src/model/task_file.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "src/core/joint_input.h"
#include "src/model/problem.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

using nlohmann::json;
using Kind = TaskMotionStep::Kind;

void OnlyKeys(const json& item, const std::set<std::string>& known, const std::string& what) {
  for (const auto& [key, value] : item.items()) {
    if (!known.count(key)) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(what + ": unknown field '" + key + "' (known: " + list + ")");
    }
  }
}

double Number(const json& item, const std::string& key, const std::string& what) {
  const json& v = item.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw InputError(what + ": '" + key + "' must be a finite number");
  }
  return v.get<double>();
}

bool Bool(const json& item, const std::string& key, const std::string& what) {
  if (!item.at(key).is_boolean()) throw InputError(what + ": '" + key + "' must be true or false");
  return item.at(key).get<bool>();
}

std::vector<std::string> Names(const json& item, const std::string& key, const std::string& what) {
  const json& v = item.at(key);
  std::vector<std::string> out;
  if (!v.is_array()) throw InputError(what + ": '" + key + "' must be an array of body names");
  for (const json& name : v) {
    if (!name.is_string()) throw InputError(what + ": '" + key + "' must hold body names");
    out.push_back(name.get<std::string>());
  }
  return out;
}

std::vector<double> Numbers(const json& v, const std::string& what) {
  std::vector<double> out;
  if (!v.is_array()) throw InputError(what + " must be an array of numbers");
  for (const json& x : v) {
    if (!x.is_number()) throw InputError(what + " must hold numbers only");
    out.push_back(x.get<double>());
  }
  return out;
}

TaskSpecStep ReadStep(const json& item, int index, const std::string& file, const TaskSpec& task) {
  const std::string what = file + ": steps[" + std::to_string(index) + "]";
  if (!item.is_object()) throw InputError(what + " must be an object, e.g. {\"sleep\": 0.5}");
  TaskSpecStep step;
  step.index = index;
  static const std::vector<std::pair<std::string, Kind>> kinds = {
      {"move", Kind::kMove},   {"line", Kind::kLine},     {"io", Kind::kIo},
      {"sleep", Kind::kSleep}, {"attach", Kind::kAttach}, {"detach", Kind::kDetach}};
  int found = 0;
  std::string name;
  for (const auto& [key, kind] : kinds) {
    if (item.contains(key)) {
      ++found;
      step.kind = kind;
      name = key;
    }
  }
  if (found != 1) {
    throw InputError(what + ": give exactly one of move, line, io, sleep, attach, detach (" +
                     std::to_string(found) + " given)");
  }
  const std::string at = what + " (" + name + ")";
  const json& value = item.at(name);
  switch (step.kind) {
    case Kind::kMove: {
      OnlyKeys(item, {"move", "deg", "planner"}, at);
      if (item.contains("planner")) {
        if (!item["planner"].is_string()) throw InputError(at + ": 'planner' must be a name");
        step.planner = item["planner"].get<std::string>();
      }
      if (value.is_array() && !value.empty() && value[0].is_number() && value.size() == 6 &&
          !item.contains("frame")) {
        const bool deg = item.contains("deg") && Bool(item, "deg", at);
        step.goal = ToJointVector(Numbers(value, at + ": 'move'"), deg, at + ": 'move'");
      } else {
        if (item.contains("deg")) {
          throw InputError(at +
                           ": 'deg' is for a joint goal; a pose goal is in metres and radians");
        }
        const PoseGoal goal = ReadPoseGoal(value, at + ": 'move'");
        step.goal_pose = goal.target;
        step.branch = goal.branch;
      }
      break;
    }
    case Kind::kLine: {
      OnlyKeys(item, {"line", "frame", "relative", "mm", "a", "v"}, at);
      const bool mm = item.contains("mm") && Bool(item, "mm", at);
      if (value.is_string()) {
        step.line = ParsePendantPose(value.get<std::string>(), mm, at + ": 'line'");
      } else {
        step.line = ToPendantPose(Numbers(value, at + ": 'line'"), mm, at + ": 'line'");
      }
      std::string frame = "tool";
      if (item.contains("frame")) {
        if (!item["frame"].is_string()) throw InputError(at + ": 'frame' must be a string");
        frame = item["frame"].get<std::string>();
      }
      if (frame == "tool") {
        step.frame = LineFrame::kTool;
      } else if (frame == "base") {
        step.frame = LineFrame::kBase;
      } else if (frame == "world") {
        step.frame = LineFrame::kWorld;
      } else {
        throw InputError(at + ": 'frame' is '" + frame + "'; give tool, base or world");
      }
      step.relative = step.frame == LineFrame::kTool;
      if (item.contains("relative")) {
        step.relative = Bool(item, "relative", at);
        if (!step.relative && step.frame == LineFrame::kTool) {
          throw InputError(at +
                           ": a line in the tool frame is an offset ('relative' must be true)");
        }
      }
      if (item.contains("a")) step.a = Number(item, "a", at);
      if (item.contains("v")) step.v = Number(item, "v", at);
      if (!(step.a > 0)) throw InputError(at + ": 'a' (m/s^2) must be positive");
      if (!(step.v > 0)) throw InputError(at + ": 'v' (m/s) must be positive");
      if (step.v > 3.0)
        throw InputError(at + ": 'v' is above 3 m/s, faster than a UR moves its tool");
      break;
    }
    case Kind::kIo: {
      OnlyKeys(item, {"io"}, at);
      if (!value.is_object())
        throw InputError(at + ": 'io' must be {\"tool\": N, \"value\": true}");
      OnlyKeys(value, {"tool", "digital", "value"}, at + ": 'io'");
      if (value.contains("tool") == value.contains("digital")) {
        throw InputError(at + ": 'io' names exactly one of 'tool' (tool output) or 'digital'");
      }
      step.tool = value.contains("tool");
      const json& pin = value.at(step.tool ? "tool" : "digital");
      if (!pin.is_number_integer()) throw InputError(at + ": the output number must be an integer");
      step.pin = pin.get<int>();
      const int most = step.tool ? 1 : 7;
      if (step.pin < 0 || step.pin > most) {
        throw InputError(at + ": " + (step.tool ? "tool" : "digital") + " output " +
                         std::to_string(step.pin) + " does not exist (0 to " +
                         std::to_string(most) + ")");
      }
      if (!value.contains("value")) throw InputError(at + ": 'io' needs 'value' (true or false)");
      step.value = Bool(value, "value", at + ": 'io'");
      break;
    }
    case Kind::kSleep:
      OnlyKeys(item, {"sleep"}, at);
      step.seconds = Number(item, "sleep", at);
      if (!(step.seconds >= 0) || step.seconds > 3600) {
        throw InputError(at + ": 'sleep' must be in [0, 3600] seconds");
      }
      break;
    case Kind::kAttach:
    case Kind::kDetach:
      OnlyKeys(item,
               step.kind == Kind::kAttach ? std::set<std::string>{"attach", "gripper", "payload"}
                                          : std::set<std::string>{"detach"},
               at);
      if (!value.is_string() || value.get<std::string>().empty()) {
        throw InputError(at + ": '" + name + "' must name a scene body or geom");
      }
      step.object = value.get<std::string>();
      if (step.kind == Kind::kAttach) {
        step.gripper = item.contains("gripper") ? Names(item, "gripper", at) : task.gripper;
        if (step.gripper.empty()) {
          throw InputError(at +
                           ": no gripper links: give the attach a 'gripper' or the task one "
                           "(the arm bodies the part touches where it is held)");
        }
        if (item.contains("payload")) {
          const json& payload = item["payload"];
          const std::string where = at + ": 'payload'";
          if (!payload.is_object()) {
            throw InputError(where + " must be {\"mass\": KG, \"cog\": [x, y, z]}");
          }
          OnlyKeys(payload, {"mass", "cog"}, where);
          const double mass = Number(payload, "mass", where);
          if (!(mass > 0) || mass > 100)
            throw InputError(where + ": 'mass' must be in (0, 100] kg");
          step.payload_mass = mass;
          if (!payload.contains("cog")) {
            throw InputError(where +
                             ": 'cog' is missing (the centre of gravity, metres in the "
                             "tool flange frame)");
          }
          {
            const json& cog = payload["cog"];
            if (!cog.is_array() || cog.size() != 3) {
              throw InputError(where + ": 'cog' must be 3 numbers (metres, the flange frame)");
            }
            for (int i = 0; i < 3; ++i) {
              if (!cog[i].is_number() || !std::isfinite(cog[i].get<double>()) ||
                  std::abs(cog[i].get<double>()) > 10) {
                throw InputError(where + ": 'cog' must hold finite numbers within 10 m");
              }
              step.payload_cog[i] = cog[i].get<double>();
            }
          }
        }
      }
      break;
  }
  return step;
}

}  // namespace

TaskSpec LoadTask(const std::string& path) { return ParseTask(ReadFileBytes(path), path); }

TaskSpec ParseTask(const std::string& text, const std::string& path) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object()) throw InputError(path + ": expected a JSON object");
  OnlyKeys(doc,
           {"scene", "start", "start_deg", "gripper", "planner", "seed", "padding", "joints",
            "tcp_site", "exclude", "steps", "comment"},
           path);
  TaskSpec task;
  task.path = path;
  if (!doc.contains("scene") || !doc["scene"].is_string()) {
    throw InputError(path + ": field 'scene' (path of the MJCF scene) is missing or not a string");
  }
  std::filesystem::path scene = doc["scene"].get<std::string>();
  if (scene.is_relative()) scene = std::filesystem::path(path).parent_path() / scene;
  task.scene_path = scene.lexically_normal().string();
  task.start = ReadConfiguration(doc, "start", path, &task.degrees);
  task.scene_options = ReadSceneOptions(doc, path);
  if (doc.contains("gripper")) task.gripper = Names(doc, "gripper", path);
  if (doc.contains("planner")) {
    if (!doc["planner"].is_string()) throw InputError(path + ": 'planner' must be a name");
    task.planner = doc["planner"].get<std::string>();
  }
  if (doc.contains("seed")) {
    if (!doc["seed"].is_number_unsigned()) {
      throw InputError(path + ": 'seed' must be a non-negative integer");
    }
    task.seed = doc["seed"].get<std::uint64_t>();
  }
  if (doc.contains("padding")) {
    task.padding = Number(doc, "padding", path);
    if (!(task.padding >= 0) || task.padding > 0.1) {
      throw InputError(path + ": 'padding' must be in [0, 0.1] metres");
    }
  }
  if (!doc.contains("steps") || !doc["steps"].is_array() || doc["steps"].empty()) {
    throw InputError(path + ": field 'steps' must be a non-empty array of steps");
  }
  for (std::size_t i = 0; i < doc["steps"].size(); ++i) {
    task.steps.push_back(ReadStep(doc["steps"][i], static_cast<int>(i), path, task));
  }
  return task;
}

}  // namespace urplan
