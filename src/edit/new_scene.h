// urplan scene new: a scene made from a robot's MJCF file, with the robot on a mount body and
// obstacles put in through the scene editor (src/edit/scene_edit.h).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "src/edit/obstacle.h"
#include "src/edit/urdf_import.h"

namespace urplan {

// A new scene: the robot file's model (its top-level sections copied, paths rewritten for
// `out`), its bodies inside a mount body at `pos` with `yaw`, and the obstacles; compiled. A URDF
// robot is written as MJCF first (src/edit/urdf_import.h, with `urdf`'s SRDF and package
// folders) and its collision meshes decomposed into convex pieces unless urdf.decompose is false
// (src/edit/decompose_model.h); what that changed or skipped goes to *notes.
std::string NewScene(const std::string& robot, const std::string& out,
                     const std::vector<Obstacle>& obstacles, double yaw, const Eigen::Vector3d& pos,
                     const UrdfImportOptions& urdf = {}, std::vector<std::string>* notes = nullptr);

}  // namespace urplan
