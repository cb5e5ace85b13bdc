// Editing the obstacles and the robot mount of an MJCF scene as text: tinyxml2 reads the file,
// XmlText changes only the attributes and lines an edit is about (includes, comments, other
// elements and the layout stay as written), and MuJoCo compiles the result before anything is
// written. Obstacles (src/edit/obstacle.h) are the capsule, box, cylinder and sphere geoms
// directly in the file's <worldbody>. New scenes: src/edit/new_scene.h; obstacle files:
// src/edit/obstacle_io.h.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "src/edit/obstacle.h"
#include "src/edit/xml_text.h"

namespace urplan {

// What `scene move` changes; what is not given stays as it is. Which fields apply depends on
// the obstacle's type (capsule, cylinder: from and to, radius; box: pos, size, euler; sphere:
// pos, radius); Move refuses the others, naming them as the command line's options.
struct ObstacleChange {
  std::optional<Eigen::Vector3d> from, to, pos, size;
  std::optional<Eigen::Vector3d> euler;  // rad, MJCF's default sequence xyz (intrinsic)
  std::optional<double> radius;
};

// The body that carries the robot: the top-level body above the arm's first joint.
struct Mount {
  std::string body;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Vector4d quat = Eigen::Vector4d(1, 0, 0, 0);  // w x y z, as compiled
  double yaw = 0.0;                                    // rad about z (of the compiled quat)
  bool in_file = false;  // written in this file (not in an included one), so it can be edited
};

// The custom text element that records obstacle inflation.
inline constexpr char kInflationRecord[] = "urplan_inflation";

class SceneFile {
 public:
  // Reads and compiles the scene; throws InputError naming the file (not XML, not MJCF, MuJoCo's
  // own message when it does not compile).
  explicit SceneFile(const std::string& path);

  const std::string& path() const { return path_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  const std::optional<Mount>& mount() const { return mount_; }
  // The total inflation recorded by `inflate` (metres), if any.
  std::optional<double> inflation() const { return inflation_; }

  // Edits (each command makes one); names are checked against every geom of the model.
  void Add(Obstacle obstacle);
  void AddCapsule(Capsule capsule) { Add(std::move(capsule)); }
  void Remove(const std::string& name);
  void Move(const std::string& name, const ObstacleChange& change);
  void Import(const std::vector<Obstacle>& obstacles, bool replace);
  void SetMount(double yaw, const std::optional<Eigen::Vector3d>& pos);
  // Grows every obstacle by `margin` (capsules and spheres: the radius; cylinders: the radius
  // and the half-length; boxes: each half extent) and records the total; refuses when a record
  // is there unless `again`.
  void Inflate(double margin, bool again);

  // The edited text for writing at `out` (include and asset paths rewritten when `out` is in
  // another folder), compiled there by MuJoCo first; throws InputError quoting MuJoCo.
  std::string Result(const std::string& out) const;

 private:
  const XmlText::Tag& WorldBody() const;
  const XmlText::Tag& ObstacleTag(const std::string& name) const;
  std::string FreeName() const;
  void RequireNewName(const std::string& name) const;
  std::string ObstacleLine(const Obstacle& o) const;

  std::string path_;
  XmlText text_;
  std::vector<Obstacle> obstacles_;
  std::vector<std::size_t> obstacle_tags_;  // index into text_.tags() per obstacle
  std::vector<std::string> geom_names_;     // every named geom of the compiled model
  std::optional<Mount> mount_;
  std::size_t mount_tag_ = 0;
  std::optional<double> inflation_;
  std::optional<std::size_t> inflation_tag_;
  bool obstacle_class_ = false;  // the file defines <default class="obstacle">
  std::vector<std::string> added_names_;
  bool replaced_ = false;  // Import(..., replace) removed the file's obstacles
};

}  // namespace urplan
