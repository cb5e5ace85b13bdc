// Trajectories on disk. JSON with the field names of ROS trajectory_msgs/JointTrajectory:
//   {"format": "urplan-trajectory", "version": 1, "joint_names": [6],
//    "points": [{"positions": [6 rad]}, ...], "planner": {...}, "stats": {...}}
// and CSV: the report's i x 6 matrix, one row of radians per waypoint (columns: the arm's
// joints in order), no header.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "src/motion/path.h"
#include "src/scene/scene.h"

namespace urplan {

// The document for a path; `planner` and `stats` are stored as given. `time_from_start` (one
// per waypoint, seconds) is written when given.
nlohmann::ordered_json TrajectoryJson(const Scene& scene, const Path& path,
                                      const nlohmann::ordered_json& planner,
                                      const nlohmann::ordered_json& stats,
                                      const std::vector<double>* time_from_start = nullptr);

std::string PathCsv(const Scene& scene, const Path& path);

// Reads a trajectory file's waypoints for this scene. Throws InputError naming the file and
// field: not JSON, another format or version, joint names that are not the scene's arm joints
// (a trajectory for another robot), a point without six finite positions.
Path LoadTrajectory(const std::string& path, const Scene& scene);
// The same from the file's text (`path` names it in messages).
Path ParseTrajectory(const std::string& text, const std::string& path, const Scene& scene);

// The most waypoints a trajectory may have.
constexpr std::size_t kMaxTrajectoryPoints = 1000000;

}  // namespace urplan
