// Trajectory files: the one reader and writer of every field. JSON with the field names of ROS
// trajectory_msgs/JointTrajectory:
//   {"format": "urplan-trajectory", "version": 1, "joint_names": [6],
//    "points": [{"positions": [6 rad], "time_from_start": s}, ...],
//    "planner": {...}, "stats": {...},                      (as the planner recorded them)
//    "timing": {"model": "movej", "a", "v", "r", "duration_s", "peak_speed": [6],
//               "peak_accel": [6]},                       (how the times were computed)
//    "problem": {"problem"?: file, "scene", "start": [6], "goal": [6]},
//    "raw_path": [[6], ...],                               (the search's path, unprocessed)
//    "trees": [{"nodes": [[6], ...], "parents": [int]}]}   (plan --save-tree)
// Only format, version and points are required. CSV: the report's i x 6 matrix, one row of
// radians per waypoint (columns: the arm's joints in order), no header.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/core/path.h"
#include "src/core/timing.h"
#include "src/model/scene.h"

namespace urplan {

// How a trajectory's times were computed: movej with these parameters.
struct TrajectoryTiming {
  MoveParameters move;
  double duration_s = 0.0;
  JointVector peak_speed = JointVector::Zero();
  JointVector peak_accel = JointVector::Zero();
};

struct TrajectoryFile {
  std::vector<std::string> joint_names;  // the scene's arm joints, base to tip
  Path path;
  std::vector<double> time_from_start;  // empty, or one per point [s]
  nlohmann::ordered_json planner;       // name, seed and options; null when absent
  nlohmann::ordered_json stats;         // the planner's figures; null when absent
  std::optional<TrajectoryTiming> timing;
  nlohmann::ordered_json problem;  // null when absent
  Path raw_path;
  std::vector<SearchTree> trees;
  std::string source;  // the file it was read from; empty when made in memory

  nlohmann::ordered_json ToJson() const;
  std::string Text() const;  // ToJson, indented, with a final newline
  // "rrt-connect, seed 1", or "unknown" when the file names no planner.
  std::string PlannerSummary() const;
};

// Throws InputError "<what> (names) are not the scene's arm joints (...)" unless `names` are the
// scene's arm joints in order (a trajectory for another robot).
void RequireArmJoints(const std::vector<std::string>& names, const Scene& scene,
                      const std::string& what);

// A trajectory of `path` for this scene, with nothing else recorded.
TrajectoryFile MakeTrajectoryFile(const Scene& scene, const Path& path);

// Reads a trajectory file for this scene. Throws InputError naming the file and field: not
// JSON, another format or version, joint names that are not the scene's arm joints (a trajectory
// for another robot), a point without six finite positions, more points than urplan takes, a
// malformed optional field.
TrajectoryFile ReadTrajectoryFile(const std::string& path, const Scene& scene);
// The same from the file's text (`path` names it in messages).
TrajectoryFile ParseTrajectoryFile(const std::string& text, const std::string& path,
                                   const Scene& scene);
// The waypoints alone.
inline Path LoadTrajectory(const std::string& path, const Scene& scene) {
  return ReadTrajectoryFile(path, scene).path;
}

// Writes the JSON (and, when csv_path is not empty, the CSV) atomically: both or neither.
void WriteTrajectoryFile(const TrajectoryFile& trajectory, const std::string& path,
                         const std::string& csv_path = "");

std::string PathCsv(const Path& path);

// Six joint values as a JSON array (the form of every configuration in urplan's files).
nlohmann::ordered_json JointsJson(const JointVector& q);

// The most waypoints a trajectory (and each of its raw path and trees) may have.
constexpr std::size_t kMaxTrajectoryPoints = 1000000;

}  // namespace urplan
