// What a scene gains beside its obstacles (src/edit/obstacle.h) when a MoveIt planning scene comes
// in (src/app/moveit.h): mesh and plane geoms, bodies of their own for objects that take part in
// <exclude>s (static bodies in the world, or bodies fixed inside a robot body for carried
// objects), and <contact><exclude>s, each written with its reason.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "src/edit/obstacle.h"

namespace urplan {

// A mesh asset: inline vertices and triangles (MJCF's vertex= and face=), or a file.
struct PartMesh {
  std::string name;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  std::string file;  // an absolute path (written relative to the scene's folder or its meshdir)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

// One geom, in the frame of the body that holds it.
struct PartGeom {
  enum class Kind { kPrimitive, kMesh, kPlane };
  Kind kind = Kind::kPrimitive;
  Obstacle primitive;  // kPrimitive: its name, type, size and placement
  std::string name;    // kMesh, kPlane: the geom's name
  std::string mesh;    // kMesh: the asset's name
  // kMesh, kPlane: the geom's frame (a plane is MuJoCo's half-space: solid below its z = 0).
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Vector4d quat = Eigen::Vector4d(1, 0, 0, 0);  // w x y z
};

// A body without joints at the origin of its parent (the world when `parent` is empty), holding
// its geoms in the parent's frame.
struct PartBody {
  std::string name, parent, comment;
  std::vector<PartGeom> geoms;
};

struct PartExclude {
  std::string body1, body2, reason;
};

struct SceneParts {
  std::vector<PartMesh> meshes;
  std::vector<PartGeom> world_geoms;  // directly in <worldbody>
  std::vector<PartBody> bodies;
  std::vector<PartExclude> excludes;
  bool empty() const {
    return meshes.empty() && world_geoms.empty() && bodies.empty() && excludes.empty();
  }
};

// `text`, an MJCF scene written for `out`, with the parts added and compiled there. A parent body
// that comes from an <include> inside <worldbody> has that include replaced by the included
// file's content (MuJoCo resolves the paths in an included file from the top file's folder, so
// they keep their meaning); *inlined receives the files. Throws InputError quoting MuJoCo.
std::string AddSceneParts(const std::string& text, const std::string& out, const SceneParts& parts,
                          std::vector<std::string>* inlined = nullptr);

}  // namespace urplan
