// The problems of users' own arms (issue 14), shared by user_arms_test.cc and the render test:
// the mesh arm's cell (problem files in tests/data/mesh_arm) and MuJoCo Menagerie's UR5e among
// capsules (../shared/models, outside the repository: its problems are written at run time).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "src/core/types.h"
#include "tests/test_util.h"

namespace urplan::testing {

inline const char kUr5eScene[] = "menagerie_ur5e/scene_capsules.xml";
inline const char kUr5eTcp[] = "attachment_site";

struct UserProblem {
  std::string name;
  std::string problem_file;  // relative to the source tree; empty: built from the fields below
  std::string shared_scene;  // relative to ../shared/models
  std::string tcp_site;
  std::array<double, kArmJoints> start_deg{};
  std::array<double, kArmJoints> goal_deg{};
};

inline void PrintTo(const UserProblem& p, std::ostream* os) { *os << p.name; }

inline const UserProblem kUserProblems[] = {
    // Tool down between the block and the post to between the ellipsoid and the mesh post: the line
    // hits the block and the ellipsoid.
    {"mesh_cell_a", "tests/data/mesh_arm/mesh_cell_a.json", "", "", {}, {}},
    // From there to the rotated wall: the line goes through the mesh post.
    {"mesh_cell_b", "tests/data/mesh_arm/mesh_cell_b.json", "", "", {}, {}},
    // Tool down beside the post obs0 (x 0.45) to its other side: the line sweeps the wrist through
    // it.
    {"ur5e_a",
     "",
     kUr5eScene,
     kUr5eTcp,
     {194.0, -83.1, 111.2, -118.1, -90.0, 0.0},
     {135.9, -83.1, 111.2, -118.1, -90.0, 0.0}},
    // Between the posts obs1 and obs2 under the bar obs4, round to between obs3 and obs0: the line
    // passes obs1.
    {"ur5e_b",
     "",
     kUr5eScene,
     kUr5eTcp,
     {-66.0, -101.1, 120.5, -109.4, -90.0, 0.0},
     {100.3, -99.0, 126.8, -117.8, -90.0, 0.0}},
};

// The problem file of `p`: the repository's, or one written into `dir` for a shared model
// (empty when ../shared/models is absent).
inline std::string UserProblemFile(const UserProblem& p, const TempDir& dir) {
  if (!p.problem_file.empty()) return SourcePath(p.problem_file);
  const std::string scene = SharedModel(p.shared_scene);
  if (scene.empty()) return "";
  const nlohmann::json doc = {{"scene", scene},
                              {"tcp_site", p.tcp_site},
                              {"start_deg", p.start_deg},
                              {"goal_deg", p.goal_deg}};
  return dir.Write(p.name + ".json", doc.dump(2) + "\n");
}

}  // namespace urplan::testing
