// Scenes built in code (Python's Scene.from_xml, Scene.with_obstacles and add_*): each is an
// MJCF file urplan writes, content-addressed, under a folder of its own (the model cache's
// folder's sibling "scenes", else the system's temporary folder), so that the scene is a file
// like any other (its identity, the model cache, pickling by path, `urplan` commands on it) and
// the same content gives the same file. The edits are `urplan scene add-*`'s (SceneFile).
#pragma once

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

}  // namespace urplan
