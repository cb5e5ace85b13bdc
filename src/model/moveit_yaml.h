// What the MoveIt readers share (src/app/moveit.cc, src/model/moveit_request.cc): a key's place in
// messages, and the geometry_msgs and sensor_msgs pieces as YAML.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "src/model/moveit_request.h"

namespace urplan::moveit_yaml {

// A key's place in messages: "world.collision_objects[2].primitives[0].dimensions".
struct Where {
  std::string file;
  std::string key;
  Where operator/(const std::string& child) const { return {file, key + "." + child}; }
  Where operator[](std::size_t i) const { return {file, key + "[" + std::to_string(i) + "]"}; }
  [[noreturn]] void Fail(const std::string& what) const;
};

// The file as a YAML mapping; InputError naming it otherwise.
YAML::Node Load(const std::string& path);
// A finite number; a list of them.
double Number(const YAML::Node& n, const Where& w);
std::vector<double> Numbers(const YAML::Node& n, const Where& w);
// geometry_msgs/Point: {x, y, z} or [x, y, z].
Eigen::Vector3d Point(const YAML::Node& n, const Where& w);
// geometry_msgs/Quaternion: {x, y, z, w} or [x, y, z, w]; unit within 1e-6 (then normalised).
Eigen::Quaterniond Orientation(const YAML::Node& n, const Where& w);
// geometry_msgs/Pose; an absent pose is the identity.
Eigen::Isometry3d PoseOf(const YAML::Node& n, const Where& w);
// sensor_msgs/JointState's names and positions; an absent one is empty.
JointValues JointState(const YAML::Node& n, const Where& w);

}  // namespace urplan::moveit_yaml
