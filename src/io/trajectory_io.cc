#include "src/io/trajectory_io.h"

#include <cmath>
#include <cstdio>

#include "src/io/atomic_file.h"

namespace urplan {

nlohmann::ordered_json TrajectoryJson(const Scene& scene, const Path& path,
                                      const nlohmann::ordered_json& planner,
                                      const nlohmann::ordered_json& stats,
                                      const std::vector<double>* time_from_start) {
  nlohmann::ordered_json doc;
  doc["format"] = "urplan-trajectory";
  doc["version"] = 1;
  doc["joint_names"] = scene.joint_names();
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < path.size(); ++i) {
    nlohmann::ordered_json point = {
        {"positions", std::vector<double>(path[i].data(), path[i].data() + kArmJoints)}};
    if (time_from_start) point["time_from_start"] = time_from_start->at(i);
    points.push_back(point);
  }
  doc["points"] = points;
  doc["planner"] = planner;
  doc["stats"] = stats;
  return doc;
}

std::string PathCsv(const Scene& scene, const Path& path) {
  (void)scene;  // the columns are the scene's arm joints, in order
  std::string out;
  char buf[32];
  for (const JointVector& q : path) {
    for (int i = 0; i < kArmJoints; ++i) {
      std::snprintf(buf, sizeof buf, "%.17g", q[i]);
      out += (i ? "," : "") + std::string(buf);
    }
    out += "\n";
  }
  return out;
}

Path LoadTrajectory(const std::string& file, const Scene& scene) {
  return ParseTrajectory(ReadFileBytes(file), file, scene);
}

Path ParseTrajectory(const std::string& text, const std::string& file, const Scene& scene) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(file + ": the file is empty");
  }
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string() ||
      doc["format"].get<std::string>() != "urplan-trajectory") {
    throw InputError(file +
                     ": not a urplan trajectory (field 'format' must be \"urplan-trajectory\")");
  }
  if (!doc.contains("version") || !doc["version"].is_number_integer() ||
      doc["version"].get<int>() != 1) {
    throw InputError(file + ": field 'version' must be 1");
  }
  if (doc.contains("joint_names")) {
    if (!doc["joint_names"].is_array())
      throw InputError(file + ": field 'joint_names' must be an array");
    std::vector<std::string> names;
    for (const auto& n : doc["joint_names"])
      names.push_back(n.is_string() ? n.get<std::string>() : "?");
    const auto& arm = scene.joint_names();
    if (names != std::vector<std::string>(arm.begin(), arm.end())) {
      throw InputError(file + ": joint_names (" + JoinNames(names) +
                       ") are not the scene's arm joints (" +
                       JoinNames(std::vector<std::string>(arm.begin(), arm.end())) + ")");
    }
  }
  if (!doc.contains("points") || !doc["points"].is_array()) {
    throw InputError(file + ": field 'points' is missing or not an array");
  }
  if (doc["points"].size() > kMaxTrajectoryPoints) {
    throw InputError(file + ": " + std::to_string(doc["points"].size()) +
                     " points, more than the " + std::to_string(kMaxTrajectoryPoints) +
                     " urplan takes in one trajectory");
  }
  Path out;
  out.reserve(doc["points"].size());
  for (std::size_t i = 0; i < doc["points"].size(); ++i) {
    const auto& p = doc["points"][i];
    const std::string where = file + ": points[" + std::to_string(i) + "].positions";
    if (!p.is_object() || !p.contains("positions") || !p["positions"].is_array() ||
        p["positions"].size() != kArmJoints) {
      throw InputError(where + " must be an array of 6 numbers");
    }
    JointVector q;
    for (int j = 0; j < kArmJoints; ++j) {
      const auto& v = p["positions"][j];
      if (!v.is_number() || !std::isfinite(v.get<double>())) {
        throw InputError(where + "[" + std::to_string(j) + "] is not a finite number");
      }
      q[j] = v.get<double>();
    }
    out.push_back(q);
  }
  if (out.empty()) throw InputError(file + ": the trajectory has no points");
  return out;
}

}  // namespace urplan
