// urplan model decompose, and the same at URDF import (issue 37): every collision mesh geom of an
// MJCF model that is far from convex is collided as convex pieces (src/edit/convex_pieces.h)
// instead of MuJoCo's single hull. The pieces are new <mesh vertex="..."> assets (the pieces'
// hull vertices, in the mesh's compiled frame) and geoms beside the original, with its contact
// attributes, mass 0 and group 3; the original geom stays for its mass and its picture with
// contype and conaffinity 0. A mesh that cannot be decomposed keeps its hull, with a note.
#pragma once

#include <string>
#include <vector>

#include "src/edit/convex_pieces.h"

namespace urplan {

struct MeshPieces {
  std::string mesh, body;  // the mesh asset and the geom's body
  int pieces = 0;          // 0: kept as its hull (problem says why); 1: its hull is close enough
  double mesh_volume = 0.0, hull_volume = 0.0, pieces_volume = 0.0;
  std::string problem;
};

struct DecomposedModel {
  std::string mjcf;                // the model's text, edited
  std::vector<MeshPieces> meshes;  // one per collision mesh geom, in geom order
  std::vector<std::string> notes;  // one line per mesh decomposed or kept, and what was skipped
};

// Decomposes the collision meshes of the MJCF `text`, which compiles as the file `at` would (its
// relative paths resolve from at's folder). Throws InputError naming `at` when the text does not
// compile, or when the edited model does not.
DecomposedModel DecomposeMjcf(const std::string& text, const std::string& at,
                              const DecomposeOptions& options = {});

}  // namespace urplan
