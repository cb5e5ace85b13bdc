// Obstacle lists in files, for urplan scene import and export: the N x 7 capsule matrix as CSV,
// and JSON of every obstacle type.
#pragma once

#include <string>
#include <vector>

#include "src/edit/obstacle.h"

namespace urplan {

// Obstacles from a file: the N x 7 matrix as CSV (optional header; '#' comments) of capsules,
// or JSON (an array of 7-arrays or of objects, or {"obstacles": [...]}): an object is
// {"name", "type", ...} with the fields of its type (capsule, the default when there is no
// "type", and cylinder: "from", "to", "radius"; sphere: "pos", "radius"; box: "pos", "size"
// (half extents) and optionally "quat" (w x y z) or "euler_deg"). Errors name the line and
// column (CSV) or the index and field (JSON).
std::vector<Obstacle> ReadObstacles(const std::string& path);
// The same from the file's text; `path` names it and its extension picks CSV or JSON.
std::vector<Obstacle> ParseObstacles(const std::string& text, const std::string& path);

// The N x 7 CSV: the header name,x1,y1,z1,x2,y2,z2,r and a name column, or with `names` false
// the bare matrix (no header, no names: what MATLAB's readmatrix reads). The matrix holds
// capsules only: throws InputError naming the obstacles of other types.
std::string ObstaclesCsv(const std::vector<Obstacle>& obstacles, bool names = true);
// "name (type), ..." of the obstacles that are not capsules; empty when all are.
std::string NonCapsules(const std::vector<Obstacle>& obstacles);

}  // namespace urplan
