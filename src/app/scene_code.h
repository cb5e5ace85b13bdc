// Scenes built in code (Python's Scene.from_xml, Scene.with_obstacles and add_*): each is an
// MJCF file urplan writes, content-addressed, under a folder of its own (the model cache's
// folder's sibling "scenes", else the system's temporary folder), so that the scene is a file
// like any other (its identity, the model cache, pickling by path, `urplan` commands on it) and
// the same content gives the same file. The edits are `urplan scene add-*`'s (SceneFile).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "src/edit/obstacle.h"

namespace urplan {

// The folder code-built scenes are written under (made when missing).
std::string CodeSceneFolder();

// The scene at `path` with `obstacles` added (as `urplan scene add-*` adds them: named, checked,
// compiled), written beside the other code-built scenes; returns its path. Throws InputError
// naming the obstacle for one MuJoCo or urplan refuses.
std::string SceneWithObstacles(const std::string& path, const std::vector<Obstacle>& obstacles);

// An MJCF text and its assets (relative file name -> bytes: included files, meshes, textures),
// written into a folder of their own; returns the model's path. Throws InputError for an asset
// name that is absolute or climbs out of the folder ("..").
std::string SceneFromXml(const std::string& text, const std::map<std::string, std::string>& assets);

// The obstacles of the scene at `path` (its worldbody's capsule, box, cylinder and sphere geoms).
std::vector<Obstacle> SceneObstacles(const std::string& path);

// A mesh obstacle: a mesh geom directly in <worldbody>, placed at pos and quat (w x y z), of a
// mesh asset named NAME_mesh that is either the vertices themselves (MJCF's vertex=, no faces) or
// an STL file (its bytes copied, content-addressed, into the code-built scenes' folder "meshes").
// MuJoCo 2.2.2 collides a mesh as the convex hull of its vertices.
struct MeshObstacle {
  std::string name;                       // the geom's; empty: mesh_N, the first N not taken
  std::vector<Eigen::Vector3d> vertices;  // in the geom's frame (metres), at least 4 ...
  std::string file;                       // ... or an STL file
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Vector4d quat = Eigen::Vector4d(1, 0, 0, 0);
};

// The least number of vertices a mesh obstacle takes (a solid's: not all in one plane).
constexpr std::size_t kMinMeshVertices = 4;

// Whether the points span a solid: not all in one plane (nor on a line), relative to their size.
bool SpansSolid(const std::vector<Eigen::Vector3d>& points);

// The scene at `path` with the mesh obstacles added (compiled there: MuJoCo refuses vertices in
// one plane, a name taken, a file that is no STL), written beside the other code-built scenes;
// returns its path. Throws InputError naming the obstacle.
std::string SceneWithMeshes(const std::string& path, const std::vector<MeshObstacle>& meshes);

// The mesh obstacles of the scene at `path`: its worldbody's mesh geoms, each with its asset's
// vertices (vertex=) or file (an absolute path).
std::vector<MeshObstacle> SceneMeshObstacles(const std::string& path);

}  // namespace urplan
