// urplan task play: the task rendered headless, a frame per 1/fps of its timeline.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "src/render/png_io.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

TEST(TaskPlay, RendersOneFramePerStepOfTheTimeline) {
  testing::TempDir dir;
  const std::string result = (dir.path() / "t.json").string();
  const std::string frames = (dir.path() / "frames").string();
  testing::CliResult r = testing::RunCli(
      {"task", "plan", testing::SourcePath("mjcf/tasks/pick_place.json"), "--out", result});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = testing::RunCli({"task", "play", result, "--frames", frames, "--width", "64", "--height",
                       "48", "--fps", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  const int expected = static_cast<int>(std::floor(doc["duration_s"].get<double>() * 2)) + 1;
  EXPECT_EQ(doc["frames"].get<int>(), expected);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(frames)) ++files;
  EXPECT_EQ(files, expected);
  // `urplan play` takes a task as well (its --scene is the task's when it gives none).
  const std::string frames2 = (dir.path() / "frames2").string();
  r = testing::RunCli({"play", result, "--scene", testing::SourcePath("mjcf/scenes/pick_place.xml"),
                       "--frames", frames2, "--width", "32", "--height", "24", "--fps", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(frames2) / "frame_00000.png"));
  r = testing::RunCli({"play", result, "--scene", testing::SourcePath("mjcf/scenes/pick_place.xml"),
                       "--image", (dir.path() / "x.png").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("is a task: it plays as a video or frames"));
  // Progress on stderr, the gripper drawn, the zoom in the corner: each one switched off on its
  // own changes the frames.
  const std::string all = (dir.path() / "all").string(), bare = (dir.path() / "bare").string();
  const std::string no_zoom = (dir.path() / "no_zoom").string();
  r = testing::RunCli({"task", "play", result, "--frames", all, "--width", "96", "--height", "72",
                       "--fps", "1", "--quality", "fast"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const int n = nlohmann::json::parse(r.out)["frames"].get<int>();
  EXPECT_THAT(r.err, ::testing::HasSubstr("urplan task play: " + std::to_string(n) + "/" +
                                          std::to_string(n) + " frames"));
  r = testing::RunCli({"task", "play", result, "--frames", bare, "--width", "96", "--height", "72",
                       "--fps", "1", "--quality", "fast", "--no-gripper", "--no-zoom", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("frames"), std::string::npos) << r.err;
  r = testing::RunCli({"task", "play", result, "--frames", no_zoom, "--width", "96", "--height",
                       "72", "--fps", "1", "--quality", "fast", "--no-zoom", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int gripper_shown = 0, framed = 0;
  for (int k = 0; k < n; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%05d.png", k);
    const Image a = ReadPng(all + name), b = ReadPng(bare + name), c = ReadPng(no_zoom + name);
    ASSERT_EQ(a.width, 96);
    gripper_shown += b.rgb != c.rgb;
    // The zoom's white frame: 2 px about a 32 x 24 inset, 4 px from the bottom right corner.
    const auto white = [&a](int x, int y) {
      const std::uint8_t* p = a.rgb.data() + 3 * (y * a.width + x);
      return p[0] == 255 && p[1] == 255 && p[2] == 255;
    };
    framed += white(96 - 4 - 32 - 1, 72 - 4 - 12) && white(96 - 4 - 16, 72 - 4 - 24 - 1) &&
              !c.rgb.empty();
  }
  // The fingers are at the TCP in every frame; a pillar or the arm hides them in a few.
  EXPECT_GE(gripper_shown, n - n / 4);
  EXPECT_EQ(framed, n);
  // Bad input: both outputs.
  r = testing::RunCli({"task", "play", result, "--frames", frames, "--video", "x.mp4"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("exactly one of --video"));
}

}  // namespace
}  // namespace urplan
