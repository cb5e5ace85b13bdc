// Issue 36's "renders" on ../shared/models/ur5_robotiq85: a MoveIt fixture's scene
// (tests/data/moveit_shared/) imported with the SRDF, planned from its request and played with
// `urplan play`: frames are written, and they are neither blank nor flat. Skips where ../shared is
// absent; built only with URPLAN_RENDER (CMakeLists.txt's URPLAN_RENDER_TESTS).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "src/render/png_io.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using testing::RunCli;
using testing::SourcePath;

std::size_t Colours(const Image& image) {
  std::set<int> colours;
  for (std::size_t i = 0; i + 2 < image.rgb.size(); i += 3) {
    colours.insert(image.rgb[i] << 16 | image.rgb[i + 1] << 8 | image.rgb[i + 2]);
  }
  return colours.size();
}

TEST(MoveItE2eRender, AnImportedSceneAndPlannedRequestPlay) {
  const std::string urdf = testing::SharedModel("ur5_robotiq85/ur5.urdf");
  if (urdf.empty()) GTEST_SKIP() << "../shared/models/ur5_robotiq85 is absent";
  const std::string data = SourcePath("tests/data/moveit_shared");
  testing::TempDir dir;
  const std::string scene = (dir.path() / "shelf.xml").string();
  auto r = RunCli({"scene", "import-moveit", data + "/shelf_scene.yaml", "--robot", urdf, "--srdf",
                   testing::SharedModel("ur5_robotiq85/ur5.srdf"), "--out", scene});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string traj = (dir.path() / "t.json").string();
  r = RunCli({"plan", "--request", data + "/shelf_request.yaml", "--scene", scene, "--out", traj,
              "--time-limit", std::to_string(testing::kSafetyNetSeconds)});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const std::string frames = (dir.path() / "frames").string();
  r = RunCli({"play", "--scene", scene, traj, "--frames", frames, "--width", "160", "--height",
              "120", "--fps", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_GE(doc["frames"].get<int>(), 2);
  EXPECT_TRUE(doc["contacts"].empty());
  const Image first = ReadPng(frames + "/frame_00000.png");
  EXPECT_EQ(first.width, 160);
  EXPECT_EQ(first.height, 120);
  // A flat frame (nothing drawn, or one colour over all) has one or two colours; this one, 46 at
  // 160 x 120 on Mesa.
  EXPECT_GT(Colours(first), 10u) << "a blank or flat frame";
  char last[64];
  std::snprintf(last, sizeof last, "/frame_%05d.png", doc["frames"].get<int>() - 1);
  EXPECT_NE(first.rgb, ReadPng(frames + last).rgb) << "the arm did not move";
}

}  // namespace
}  // namespace urplan
