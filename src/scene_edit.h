// Editing the obstacles and the robot mount of an MJCF scene as text: tinyxml2 reads the file,
// XmlText changes only the attributes and lines an edit is about (includes, comments, other
// elements and the layout stay as written), and MuJoCo compiles the result before anything is
// written. Obstacles are the capsule geoms directly in the file's <worldbody>: the report's
// N x 7 matrix [x1 y1 z1 x2 y2 z2 r].
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "src/xml_text.h"

namespace urplan {

struct Capsule {
  std::string name;
  Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
  double radius = 0.0;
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
  const std::vector<Capsule>& obstacles() const { return obstacles_; }
  const std::optional<Mount>& mount() const { return mount_; }
  // The total inflation recorded by `inflate` (metres), if any.
  std::optional<double> inflation() const { return inflation_; }

  // Edits (each command makes one); names are checked against every geom of the model.
  void AddCapsule(Capsule capsule);
  void Remove(const std::string& name);
  void Move(const std::string& name, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
            std::optional<double> radius);
  void Import(const std::vector<Capsule>& capsules, bool replace);
  void SetMount(double yaw, const std::optional<Eigen::Vector3d>& pos);
  // Grows every obstacle's radius by `margin` and records the total; refuses when a record is
  // there unless `again`.
  void Inflate(double margin, bool again);

  // The edited text for writing at `out` (include and asset paths rewritten when `out` is in
  // another folder), compiled there by MuJoCo first; throws InputError quoting MuJoCo.
  std::string Result(const std::string& out) const;

 private:
  const XmlText::Tag& WorldBody() const;
  const XmlText::Tag& ObstacleTag(const std::string& name) const;
  std::string FreeName() const;
  void RequireNewName(const std::string& name) const;
  std::string CapsuleLine(const Capsule& c) const;

  std::string path_;
  XmlText text_;
  std::vector<Capsule> obstacles_;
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

// A new scene: the robot file's model (its top-level sections copied, paths rewritten for
// `out`), its bodies inside a mount body at `pos` with `yaw`, and the obstacles; compiled.
std::string NewScene(const std::string& robot, const std::string& out,
                     const std::vector<Capsule>& obstacles, double yaw, const Eigen::Vector3d& pos);

// Compiles MJCF text as the file `out` would be (a temporary file beside it); throws
// InputError with MuJoCo's message.
void CompileAt(const std::string& text, const std::string& out);

// The N x 7 matrix: CSV (optional header; '#' comments) or JSON (an array of 7-arrays or of
// {"name", "from", "to", "radius"} objects, or {"obstacles": [...]}). Errors name the line and
// column (CSV) or the index (JSON).
std::vector<Capsule> ReadObstacles(const std::string& path);
// The same from the file's text; `path` names it and its extension picks CSV or JSON.
std::vector<Capsule> ParseObstacles(const std::string& text, const std::string& path);

// The most obstacles a scene may hold (import, add-capsule).
constexpr std::size_t kMaxObstacles = 20000;

std::string ObstaclesCsv(const std::vector<Capsule>& obstacles);

}  // namespace urplan
