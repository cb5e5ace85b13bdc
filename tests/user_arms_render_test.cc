// Users' own arms in pictures (issue 14): a planned path of the mesh arm and of Menagerie's UR5e
// plays to a PNG. A render test: built only with URPLAN_RENDER (CMakeLists.txt).
#include <gtest/gtest.h>

#include <filesystem>

#include "src/render/png_io.h"
#include "tests/test_util.h"
#include "tests/user_arm_problems.h"

namespace urplan {
namespace {

using testing::RunCli;

class UserArmsRender : public ::testing::TestWithParam<testing::UserProblem> {};

TEST_P(UserArmsRender, PlannedPathPlaysToAPicture) {
  const testing::UserProblem& p = GetParam();
  if (!p.shared_scene.empty()) URPLAN_REQUIRE_SHARED(testing::SharedModel(p.shared_scene));
  testing::TempDir dir;
  const std::string problem = testing::UserProblemFile(p, dir);
  const std::string trajectory = (dir.path() / "t.json").string();
  const auto plan = RunCli({"plan", "--problem", problem, "--seed", "1", "--out", trajectory});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;

  const std::string scene =
      nlohmann::json::parse(testing::ReadFile(trajectory))["problem"]["scene"];
  std::vector<std::string> args = {
      "play",    "--scene", scene,      trajectory, "--image", (dir.path() / "f.png").string(),
      "--width", "320",     "--height", "240"};
  if (!p.tcp_site.empty()) args.insert(args.end(), {"--tcp", p.tcp_site});
  const auto play = RunCli(args);
  ASSERT_EQ(play.exit_code, 0) << play.err;
  ASSERT_GT(std::filesystem::file_size(dir.path() / "f.png"), 0u);
  const Image picture = ReadPng((dir.path() / "f.png").string());
  EXPECT_EQ(picture.width, 320);
  EXPECT_EQ(picture.height, 240);
}

// One problem per model.
INSTANTIATE_TEST_SUITE_P(UserArms, UserArmsRender,
                         ::testing::Values(testing::kUserProblems[0], testing::kUserProblems[2]),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace urplan
