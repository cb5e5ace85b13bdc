// urplan task play: the task rendered headless, a frame per 1/fps of its timeline.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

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
  // Bad input: both outputs.
  r = testing::RunCli({"task", "play", result, "--frames", frames, "--video", "x.mp4"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("exactly one of --video"));
}

}  // namespace
}  // namespace urplan
