// urplan bench --moveit (issue 36): a benchmark folder as MotionBenchMaker writes it, a folder per
// scenario of `sceneNNNN.yaml` (moveit_msgs/PlanningScene) and `requestNNNN.yaml`
// (moveit_msgs/MotionPlanRequest), on a robot given as MJCF or URDF. Each problem's scene is
// written as MJCF under the benchmark's folder and compiled once for all its runs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "src/edit/urdf_import.h"
#include "src/model/problem.h"
#include "src/model/scene.h"

namespace urplan {

struct MoveItBenchProblem {
  std::string scenario;  // the scenario folder's name
  std::string number;    // the NNNN of its files
  std::string scene_yaml, request_yaml;
};

// The problems under `dir`: each sub-folder holding sceneNNNN.yaml or requestNNNN.yaml files is a
// scenario, or `dir` itself when it holds them; problems in the order of scenario and number. A
// number with only one of its two files is a problem too (it fails to load: counted invalid).
// Throws InputError naming `dir` when it is not a folder or holds no problem.
std::vector<MoveItBenchProblem> FindMoveItProblems(const std::string& dir);

// Checks the robot before any run: `scene new` of it alone (URDF with `urdf`'s SRDF and
// packages, or MJCF), compiled in a temporary folder and loaded as urplan loads scenes. Throws
// InputError naming the robot file and what is wrong; writes nothing that stays.
void CheckMoveItRobot(const std::string& robot, const UrdfImportOptions& urdf);

struct MoveItBenchScene {
  std::shared_ptr<const Scene> scene;
  Problem problem;
  std::vector<std::string> notes;  // what the import and the request's reading adapted
};

// One problem: its planning scene on the robot written to `scene_out` (its folder must exist),
// compiled once (Scene::Load), and its request as a problem of that scene. Throws InputError (or
// MujocoError) naming the file when the scene or the request cannot be read.
MoveItBenchScene LoadMoveItProblem(const MoveItBenchProblem& problem, const std::string& robot,
                                   const UrdfImportOptions& urdf, const std::string& scene_out);

}  // namespace urplan
