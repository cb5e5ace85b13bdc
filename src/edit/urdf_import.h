// A URDF robot (and its SRDF) as MJCF, written by urplan from urdfdom's reading of it (issue 36):
// every number at full precision (MuJoCo's mj_saveLastXML keeps 6 digits, which moves joint
// limits such as +-3.14159265 inside a goal on its limit), `package://` and `file://` mesh paths
// resolved, collision geometry kept, visual meshes only when asked for, and an SRDF's
// disable_collisions as <exclude>s with MoveIt's rule for the rest (filterparent off).
#pragma once

#include <string>
#include <vector>

#include "src/edit/convex_pieces.h"

namespace urplan {

struct UrdfImportOptions {
  // Folders that hold ROS packages (a package NAME is the folder NAME inside one of them), before
  // ROS_PACKAGE_PATH's, before the URDF's own folder and the folders above it.
  std::vector<std::string> package_paths;
  std::string srdf;     // an SRDF of the robot, or empty
  bool visual = false;  // also the <visual> meshes MuJoCo can read (STL, OBJ), as contype 0 geoms
  // Collision meshes far from convex collided as convex pieces (src/edit/decompose_model.h, by
  // urplan scene new); false keeps MuJoCo's single hull of each.
  bool decompose = true;
  DecomposeOptions pieces;
};

struct UrdfImport {
  std::string mjcf;                // a complete <mujoco> model; mesh files relative to `folder`
  std::vector<std::string> notes;  // what was changed or skipped, one line each
};

// The mesh file a URDF names: `package://NAME/REST` in the package folders (NAME/REST inside
// each, or REST when the folder itself is NAME), `file://PATH`, or a path relative to the URDF's
// folder. Throws InputError naming the URI and every folder tried.
std::string ResolveUrdfPath(const std::string& uri, const std::string& urdf_path,
                            const std::vector<std::string>& package_paths);

// Whether `text` is a URDF (its root element is <robot>).
bool LooksLikeUrdf(const std::string& text);

// The URDF file's robot as MJCF, its mesh paths relative to the folder `folder`. Throws
// InputError naming the file for a URDF urdfdom cannot read, a floating or planar joint, a mesh
// that cannot be found; an SRDF that is not one, or names another robot.
UrdfImport ImportUrdf(const std::string& urdf_path, const std::string& folder,
                      const UrdfImportOptions& options);

}  // namespace urplan
