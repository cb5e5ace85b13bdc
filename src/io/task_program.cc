#include "src/io/task_program.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "src/core/types.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

using json = nlohmann::ordered_json;
using Kind = TaskMotionStep::Kind;

nlohmann::ordered_json Joints(const JointVector& q) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (int i = 0; i < kArmJoints; ++i) out.push_back(q[i]);
  return out;
}

JointVector ReadJoints(const json& v, const std::string& what) {
  if (!v.is_array() || v.size() != kArmJoints) throw InputError(what + " must be 6 numbers");
  JointVector q;
  for (int i = 0; i < kArmJoints; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
      throw InputError(what + " must hold finite numbers");
    }
    q[i] = v[i].get<double>();
  }
  return q;
}

const json& Field(const json& item, const char* key, const std::string& what) {
  if (!item.contains(key)) throw InputError(what + ": '" + key + "' is missing");
  return item.at(key);
}

double Real(const json& item, const char* key, const std::string& what) {
  const json& v = Field(item, key, what);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw InputError(what + ": '" + key + "' must be a finite number");
  }
  return v.get<double>();
}

Kind KindOf(const std::string& name, const std::string& what) {
  for (const Kind k :
       {Kind::kMove, Kind::kLine, Kind::kIo, Kind::kSleep, Kind::kAttach, Kind::kDetach}) {
    if (name == TaskStepKindName(k)) return k;
  }
  throw InputError(what + ": unknown step kind '" + name + "'");
}

std::string Marker(const TaskMotionStep& s) {
  std::string out = std::to_string(s.index) + " " + TaskStepKindName(s.kind);
  if (s.kind == Kind::kAttach || s.kind == Kind::kDetach) {
    out += " " + s.object;
    if (s.kind == Kind::kAttach) {
      out += " gripper";
      for (const std::string& g : s.gripper) out += " " + g;
    }
  }
  return out;
}

}  // namespace

nlohmann::ordered_json TaskResultJson(const TaskResultFile& f) {
  nlohmann::ordered_json out;
  out["format"] = kTaskFormat;
  out["version"] = 1;
  out["task"] = f.task;
  out["scene"] = f.scene;
  out["tcp"] = f.scene_options.tcp;
  if (!f.scene_options.joint_names.empty()) out["joints"] = f.scene_options.joint_names;
  nlohmann::ordered_json exclude = nlohmann::ordered_json::array();
  for (const auto& [a, b] : f.scene_options.exclude) exclude.push_back({a, b});
  out["exclude"] = exclude;
  out["padding"] = f.padding;
  out["start"] = Joints(f.motion.start);
  out["summary"] = f.summary;
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < f.motion.steps.size(); ++i) {
    const TaskMotionStep& s = f.motion.steps[i];
    nlohmann::ordered_json j = {{"index", s.index}, {"kind", TaskStepKindName(s.kind)}};
    switch (s.kind) {
      case Kind::kMove: {
        nlohmann::ordered_json path = nlohmann::ordered_json::array();
        for (const JointVector& q : s.path) path.push_back(Joints(q));
        j["path"] = path;
        j["movej"] = {{"a", s.move.a}, {"v", s.move.v}, {"t", s.move.t}, {"r", s.move.r}};
        break;
      }
      case Kind::kLine:
        j["target"] = s.target;
        j["a"] = s.a;
        j["v"] = s.v;
        break;
      case Kind::kIo:
        j[s.tool ? "tool" : "digital"] = s.pin;
        j["value"] = s.value;
        break;
      case Kind::kSleep:
        j["seconds"] = s.seconds;
        break;
      case Kind::kAttach:
        j["object"] = s.object;
        j["gripper"] = s.gripper;
        j["payload"] = {{"mass", s.payload_mass},
                        {"cog", {s.payload_cog[0], s.payload_cog[1], s.payload_cog[2]}}};
        break;
      case Kind::kDetach:
        j["object"] = s.object;
        break;
    }
    if (i < f.steps_extra.size() && !f.steps_extra[i].is_null())
      j["certificate"] = f.steps_extra[i];
    steps.push_back(j);
  }
  out["steps"] = steps;
  return out;
}

bool LooksLikeTaskResult(const std::string& text) {
  try {
    const json doc = json::parse(text);
    return doc.is_object() && doc.contains("format") && doc["format"] == kTaskFormat;
  } catch (const json::exception&) {
    return false;
  }
}

TaskResultFile ReadTaskResult(const std::string& path) {
  return ParseTaskResult(ReadFileBytes(path), path);
}

TaskResultFile ParseTaskResult(const std::string& text, const std::string& path) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("format") || doc["format"] != kTaskFormat) {
    throw InputError(path + ": not a task result (its \"format\" is not \"" +
                     std::string(kTaskFormat) + "\"; `urplan task plan` writes one)");
  }
  TaskResultFile f;
  if (!doc.contains("scene") || !doc["scene"].is_string()) {
    throw InputError(path + ": 'scene' is missing or not a string");
  }
  f.scene = doc["scene"].get<std::string>();
  if (doc.contains("task") && doc["task"].is_string()) f.task = doc["task"].get<std::string>();
  if (doc.contains("tcp")) {
    if (!doc["tcp"].is_string()) throw InputError(path + ": 'tcp' must be a string");
    f.scene_options.tcp = doc["tcp"].get<std::string>();
  }
  if (doc.contains("joints")) {
    for (const json& n : doc["joints"]) {
      if (!n.is_string()) throw InputError(path + ": 'joints' must hold joint names");
      f.scene_options.joint_names.push_back(n.get<std::string>());
    }
  }
  if (doc.contains("exclude")) {
    for (const json& pair : doc["exclude"]) {
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string() || !pair[1].is_string()) {
        throw InputError(path + ": 'exclude' must hold pairs of body names");
      }
      f.scene_options.exclude.emplace_back(pair[0].get<std::string>(), pair[1].get<std::string>());
    }
  }
  f.padding = Real(doc, "padding", path);
  if (!(f.padding >= 0)) throw InputError(path + ": 'padding' must be >= 0");
  f.motion.start = ReadJoints(Field(doc, "start", path), path + ": 'start'");
  const json& steps = Field(doc, "steps", path);
  if (!steps.is_array()) throw InputError(path + ": 'steps' must be an array");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const json& j = steps[i];
    const std::string what = path + ": steps[" + std::to_string(i) + "]";
    if (!j.is_object()) throw InputError(what + " must be an object");
    TaskMotionStep s;
    const json& kind = Field(j, "kind", what);
    if (!kind.is_string()) throw InputError(what + ": 'kind' must be a string");
    s.kind = KindOf(kind.get<std::string>(), what);
    const json& index = Field(j, "index", what);
    if (!index.is_number_integer()) throw InputError(what + ": 'index' must be an integer");
    s.index = index.get<int>();
    switch (s.kind) {
      case Kind::kMove: {
        const json& p = Field(j, "path", what);
        if (!p.is_array() || p.empty()) throw InputError(what + ": 'path' must list waypoints");
        for (std::size_t k = 0; k < p.size(); ++k) {
          s.path.push_back(ReadJoints(p[k], what + ": path[" + std::to_string(k) + "]"));
        }
        const json& m = Field(j, "movej", what);
        s.move = {Real(m, "a", what + ": movej"), Real(m, "v", what + ": movej"),
                  Real(m, "t", what + ": movej"), Real(m, "r", what + ": movej")};
        if (!(s.move.a > 0) || !(s.move.v > 0) || s.move.t != 0 || s.move.r != 0) {
          throw InputError(what + ": movej needs a > 0, v > 0, t = 0 and r = 0");
        }
        break;
      }
      case Kind::kLine: {
        const json& t = Field(j, "target", what);
        PendantPose p{};
        if (!t.is_array() || t.size() != 6) throw InputError(what + ": 'target' must be 6 numbers");
        for (int k = 0; k < 6; ++k) {
          if (!t[k].is_number()) throw InputError(what + ": 'target' must hold numbers");
          p[k] = t[k].get<double>();
        }
        s.target = p;
        s.a = Real(j, "a", what);
        s.v = Real(j, "v", what);
        if (!(s.a > 0) || !(s.v > 0)) throw InputError(what + ": a line needs a > 0 and v > 0");
        break;
      }
      case Kind::kIo: {
        s.tool = j.contains("tool");
        const json& pin = Field(j, s.tool ? "tool" : "digital", what);
        if (!pin.is_number_integer()) throw InputError(what + ": the output must be an integer");
        s.pin = pin.get<int>();
        const json& value = Field(j, "value", what);
        if (!value.is_boolean()) throw InputError(what + ": 'value' must be true or false");
        s.value = value.get<bool>();
        break;
      }
      case Kind::kSleep:
        s.seconds = Real(j, "seconds", what);
        if (!(s.seconds >= 0)) throw InputError(what + ": 'seconds' must be >= 0");
        break;
      case Kind::kAttach:
      case Kind::kDetach: {
        const json& o = Field(j, "object", what);
        if (!o.is_string()) throw InputError(what + ": 'object' must be a name");
        s.object = o.get<std::string>();
        if (s.kind == Kind::kAttach) {
          for (const json& g : Field(j, "gripper", what)) {
            if (!g.is_string()) throw InputError(what + ": 'gripper' must hold body names");
            s.gripper.push_back(g.get<std::string>());
          }
          if (!j.contains("payload")) {
            throw InputError(what +
                             ": 'payload' is missing (a result planned before attaches "
                             "recorded the part's payload: plan the task again)");
          }
          const json& payload = j.at("payload");
          const std::string where = what + ": 'payload'";
          s.payload_mass = Real(payload, "mass", where);
          if (!(s.payload_mass > 0)) throw InputError(where + ": 'mass' must be > 0 kg");
          const json& cog = Field(payload, "cog", where);
          if (!cog.is_array() || cog.size() != 3)
            throw InputError(where + ": 'cog' must be 3 numbers");
          for (int k = 0; k < 3; ++k) {
            if (!cog[k].is_number() || !std::isfinite(cog[k].get<double>())) {
              throw InputError(where + ": 'cog' must hold finite numbers");
            }
            s.payload_cog[k] = cog[k].get<double>();
          }
        }
        break;
      }
    }
    f.motion.steps.push_back(s);
    f.steps_extra.push_back(j.contains("certificate") ? j["certificate"] : json());
  }
  // The first motion starts at the task's start (a move's first waypoint is where it starts).
  for (std::size_t i = 0; i < f.motion.steps.size(); ++i) {
    const TaskMotionStep& s = f.motion.steps[i];
    if (s.kind == Kind::kLine) break;
    if (s.kind == Kind::kMove) {
      if ((s.path.front() - f.motion.start).cwiseAbs().maxCoeff() > 1e-9) {
        throw InputError(path + ": steps[" + std::to_string(i) +
                         "] (move): its path starts elsewhere than the task's 'start' (the first "
                         "motion must start there)");
      }
      break;
    }
  }
  if (doc.contains("summary")) f.summary = doc["summary"];
  return f;
}

UrProgram TaskProgram(const TaskMotion& motion, const std::string& name, double tolerance,
                      const std::vector<std::string>& header) {
  UrProgram p;
  p.name = name;
  p.comments = header;
  ScriptStep guard;
  guard.kind = ScriptStep::Kind::kStartGuard;
  guard.q = motion.start;
  guard.tolerance = tolerance;
  p.steps.push_back(guard);
  ScriptStep first;
  first.kind = ScriptStep::Kind::kMovej;
  first.q = motion.start;
  first.move = {1.0, 1.0, 0.0, 0.0};
  p.steps.push_back(first);
  // The tool's payload, read before the first step when a part is attached (the part's is added
  // to it, and it is set back at the detach).
  const bool carries = std::any_of(motion.steps.begin(), motion.steps.end(),
                                   [](const TaskMotionStep& s) { return s.kind == Kind::kAttach; });
  if (carries) {
    for (const char* which : {"mass", "cog"}) {
      ScriptStep save;
      save.kind = ScriptStep::Kind::kPayloadSave;
      save.text = which;
      p.steps.push_back(save);
    }
  }
  for (const TaskMotionStep& s : motion.steps) {
    ScriptStep marker;
    marker.kind = ScriptStep::Kind::kMarker;
    marker.text = Marker(s);
    p.steps.push_back(marker);
    switch (s.kind) {
      case Kind::kMove:
        for (std::size_t k = 1; k < s.path.size(); ++k) {
          ScriptStep m;
          m.kind = ScriptStep::Kind::kMovej;
          m.q = s.path[k];
          m.move = s.move;
          p.steps.push_back(m);
        }
        break;
      case Kind::kLine: {
        ScriptStep m;
        m.kind = ScriptStep::Kind::kMovel;
        m.pose = s.target;
        m.move = {s.a, s.v, 0.0, 0.0};
        p.steps.push_back(m);
        break;
      }
      case Kind::kIo: {
        ScriptStep m;
        m.kind = ScriptStep::Kind::kOutput;
        m.tool_output = s.tool;
        m.pin = s.pin;
        m.value = s.value;
        p.steps.push_back(m);
        break;
      }
      case Kind::kSleep: {
        ScriptStep m;
        m.kind = ScriptStep::Kind::kSleep;
        m.seconds = s.seconds;
        p.steps.push_back(m);
        break;
      }
      case Kind::kAttach: {
        ScriptStep m;
        m.kind = ScriptStep::Kind::kPayload;
        m.payload_mass = s.payload_mass;
        m.payload_cog = s.payload_cog;
        p.steps.push_back(m);
        break;
      }
      case Kind::kDetach: {
        ScriptStep m;
        m.kind = ScriptStep::Kind::kPayloadRestore;
        p.steps.push_back(m);
        break;
      }
    }
  }
  return p;
}

TaskMotion TaskMotionOf(const UrProgram& program, const std::string& source, double* tolerance) {
  TaskMotion motion;
  auto at = [&](const ScriptStep& s) { return source + ":" + std::to_string(s.line) + ": "; };
  std::size_t k = 0;
  const auto& steps = program.steps;
  if (steps.empty() || steps[0].kind != ScriptStep::Kind::kStartGuard) {
    throw InputError(source + ": a task program starts with urplan's start guard");
  }
  *tolerance = steps[0].tolerance;
  if (steps.size() < 2 || steps[1].kind != ScriptStep::Kind::kMovej || steps[1].q != steps[0].q) {
    throw InputError(at(steps[0]) + "the start guard must be followed by the movej to its start");
  }
  motion.start = steps[1].q;
  JointVector q = motion.start;
  k = 2;
  // The tool's payload read, before the first step (when the program attaches a part).
  bool saved = false;
  if (k + 1 < steps.size() && steps[k].kind == ScriptStep::Kind::kPayloadSave &&
      steps[k].text == "mass" && steps[k + 1].kind == ScriptStep::Kind::kPayloadSave &&
      steps[k + 1].text == "cog") {
    saved = true;
    k += 2;
  }
  while (k < steps.size()) {
    const ScriptStep& m = steps[k];
    if (m.kind != ScriptStep::Kind::kMarker) {
      throw InputError(at(m) + "a statement outside a step (each step opens with '# " +
                       std::string(kStepMarker) + "N KIND')");
    }
    std::istringstream words(m.text);
    TaskMotionStep s;
    std::string kind;
    if (!(words >> s.index >> kind)) throw InputError(at(m) + "a step marker without 'N KIND'");
    s.kind = KindOf(kind, at(m) + "the marker");
    if (s.kind == Kind::kAttach || s.kind == Kind::kDetach) {
      if (!(words >> s.object)) throw InputError(at(m) + "the marker names no object");
      if (s.kind == Kind::kAttach) {
        std::string word;
        if (!(words >> word) || word != "gripper") {
          throw InputError(at(m) + "an attach marker ends 'gripper LINK ...'");
        }
        while (words >> word) s.gripper.push_back(word);
        if (s.gripper.empty()) throw InputError(at(m) + "an attach marker names no gripper link");
      }
    }
    std::string rest;
    if (s.kind != Kind::kAttach && (words >> rest)) {
      throw InputError(at(m) + "unexpected text in the step marker: '" + rest + "'");
    }
    ++k;
    // The step's statements: up to the next marker.
    std::size_t end = k;
    while (end < steps.size() && steps[end].kind != ScriptStep::Kind::kMarker) ++end;
    const std::size_t count = end - k;
    auto expect = [&](ScriptStep::Kind want, std::size_t n, const char* what) {
      if (count != n) {
        throw InputError(at(m) + "step " + std::to_string(s.index) + " (" + kind + ") must hold " +
                         what);
      }
      for (std::size_t i = k; i < end; ++i) {
        if (steps[i].kind != want) {
          throw InputError(at(steps[i]) + "step " + std::to_string(s.index) + " (" + kind +
                           ") must hold " + what);
        }
      }
    };
    switch (s.kind) {
      case Kind::kMove:
        if (count == 0) expect(ScriptStep::Kind::kMovej, 1, "movej lines only");
        expect(ScriptStep::Kind::kMovej, count, "movej lines only");
        s.path.push_back(q);
        s.move = steps[k].move;
        for (std::size_t i = k; i < end; ++i) {
          if (steps[i].move.a != s.move.a || steps[i].move.v != s.move.v || steps[i].move.t != 0 ||
              steps[i].move.r != 0) {
            throw InputError(at(steps[i]) + "a move's movej lines share a and v, with t=0, r=0");
          }
          s.path.push_back(steps[i].q);
        }
        q = s.path.back();
        break;
      case Kind::kLine:
        expect(ScriptStep::Kind::kMovel, 1, "one movel");
        s.target = steps[k].pose;
        s.a = steps[k].move.a;
        s.v = steps[k].move.v;
        break;
      case Kind::kIo:
        expect(ScriptStep::Kind::kOutput, 1, "one set_tool_digital_out or set_digital_out");
        s.tool = steps[k].tool_output;
        s.pin = steps[k].pin;
        s.value = steps[k].value;
        break;
      case Kind::kSleep:
        expect(ScriptStep::Kind::kSleep, 1, "one sleep");
        s.seconds = steps[k].seconds;
        break;
      case Kind::kAttach:
        expect(ScriptStep::Kind::kPayload, 1,
               "one set_target_payload adding the part's (a program exported before payloads "
               "were set: export it again)");
        if (!saved) {
          throw InputError(at(m) +
                           "an attach's payload is added to the tool's, which the "
                           "program reads before its first step ('" +
                           PayloadSaveLines()[0] + "', '" + PayloadSaveLines()[1] + "')");
        }
        s.payload_mass = steps[k].payload_mass;
        s.payload_cog = steps[k].payload_cog;
        break;
      case Kind::kDetach:
        expect(ScriptStep::Kind::kPayloadRestore, 1,
               "one set_target_payload setting the tool's back (a program exported before "
               "payloads were set: export it again)");
        if (!saved) throw InputError(at(m) + "a detach sets back the tool's payload, never read");
        break;
    }
    motion.steps.push_back(s);
    k = end;
  }
  return motion;
}

}  // namespace urplan
