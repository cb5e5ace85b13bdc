// Editing the obstacles and the robot mount of an MJCF scene as text: tinyxml2 reads the file,
// XmlText changes only the attributes and lines an edit is about (includes, comments, other
// elements and the layout stay as written), and MuJoCo compiles the result before anything is
// written. Obstacles are the capsule, box, cylinder and sphere geoms directly in the file's
// <worldbody>; the capsules are the report's N x 7 matrix [x1 y1 z1 x2 y2 z2 r].
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "src/scene/xml_text.h"

namespace urplan {

enum class ObstacleType { kCapsule, kBox, kCylinder, kSphere };

// "capsule", "box", "cylinder", "sphere": the MJCF geom type.
const char* TypeName(ObstacleType type);

// One obstacle geom. Capsules and cylinders are a segment and a radius (a cylinder's flat ends
// lie at `from` and `to`), spheres a centre and a radius, boxes a centre, half extents and an
// orientation. The first four fields come first so that a capsule reads {name, from, to, r}.
struct Obstacle {
  std::string name;
  Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
  double radius = 0.0;
  ObstacleType type = ObstacleType::kCapsule;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();       // box, sphere: the centre
  Eigen::Vector3d size = Eigen::Vector3d::Zero();      // box: half extents
  Eigen::Vector4d quat = Eigen::Vector4d(1, 0, 0, 0);  // box: w x y z, as MJCF's quat
};
// The N x 7 row, from before obstacles had a type (an Obstacle is a capsule unless told).
using Capsule = Obstacle;

// What `scene move` changes; what is not given stays as it is. Which fields apply depends on
// the obstacle's type (capsule, cylinder: from and to, radius; box: pos, size, euler; sphere:
// pos, radius); Move refuses the others, naming them as the command line's options.
struct ObstacleChange {
  std::optional<Eigen::Vector3d> from, to, pos, size;
  std::optional<Eigen::Vector3d> euler;  // rad, MJCF's default sequence xyz (intrinsic)
  std::optional<double> radius;
};

// The rotation of MJCF's euler="a b c" under the default eulerseq "xyz": about x, then about the
// rotated y, then the rotated z (R = Rx(a) Ry(b) Rz(c)); angles in radians. Returns w x y z.
Eigen::Vector4d QuatFromEuler(const Eigen::Vector3d& euler);
// The inverse (b in [-pi/2, pi/2]), for showing an orientation in the same terms.
Eigen::Vector3d EulerFromQuat(const Eigen::Vector4d& quat);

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

// A new scene: the robot file's model (its top-level sections copied, paths rewritten for
// `out`), its bodies inside a mount body at `pos` with `yaw`, and the obstacles; compiled.
std::string NewScene(const std::string& robot, const std::string& out,
                     const std::vector<Obstacle>& obstacles, double yaw,
                     const Eigen::Vector3d& pos);

// Compiles MJCF text as the file `out` would be (a temporary file beside it); throws
// InputError with MuJoCo's message.
void CompileAt(const std::string& text, const std::string& out);

// Obstacles from a file: the N x 7 matrix as CSV (optional header; '#' comments) of capsules,
// or JSON (an array of 7-arrays or of objects, or {"obstacles": [...]}): an object is
// {"name", "type", ...} with the fields of its type (capsule, the default when there is no
// "type", and cylinder: "from", "to", "radius"; sphere: "pos", "radius"; box: "pos", "size"
// (half extents) and optionally "quat" (w x y z) or "euler_deg"). Errors name the line and
// column (CSV) or the index and field (JSON).
std::vector<Obstacle> ReadObstacles(const std::string& path);
// The same from the file's text; `path` names it and its extension picks CSV or JSON.
std::vector<Obstacle> ParseObstacles(const std::string& text, const std::string& path);

// The most obstacles a scene may hold (import, add-*).
constexpr std::size_t kMaxObstacles = 20000;

// The N x 7 CSV: the header name,x1,y1,z1,x2,y2,z2,r and a name column, or with `names` false
// the bare matrix (no header, no names: what MATLAB's readmatrix reads). The matrix holds
// capsules only: throws InputError naming the obstacles of other types.
std::string ObstaclesCsv(const std::vector<Obstacle>& obstacles, bool names = true);
// "name (type), ..." of the obstacles that are not capsules; empty when all are.
std::string NonCapsules(const std::vector<Obstacle>& obstacles);

}  // namespace urplan
