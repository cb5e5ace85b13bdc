#include "src/trajectory_io.h"

#include <cstdio>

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

}  // namespace urplan
