// urplan play end to end: frames, video, picture, dynamic playback, trees, bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "src/io/urscript.h"
#include "src/render/frame_sink.h"
#include "src/render/png_io.h"
#include "tests/fake_controller.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

const std::string kSeedScene = SourcePath("mjcf/scenes/seed_workspace.xml");
const std::string kSeedProblem = SourcePath("mjcf/problems/seed.json");

class Play : public ::testing::Test {
 protected:
  void SetUp() override {
    trajectory_ = (dir_.path() / "t.json").string();
    auto r = RunCli({"plan", "--problem", kSeedProblem, "--out", trajectory_, "--save-tree"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    script_ = (dir_.path() / "p.script").string();
    r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", script_, "--sleep", "0.5"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::string Path(const std::string& name) const { return (dir_.path() / name).string(); }
  testing::TempDir dir_;
  std::string trajectory_, script_;
};

int CountFiles(const std::string& folder) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(folder)) n += e.is_regular_file();
  return n;
}

TEST_F(Play, FramesMatchDurationTimesFpsAndAreReadablePngs) {
  const std::string frames = Path("frames");
  const auto r = RunCli({"play", "--scene", kSeedScene, trajectory_, "--frames", frames, "--width",
                         "96", "--height", "64", "--fps", "4"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  const double duration = doc["duration_s"].get<double>();
  const int expected = static_cast<int>(std::floor(duration * 4 + 1e-9)) + 1;
  EXPECT_EQ(doc["frames"].get<int>(), expected);
  EXPECT_EQ(CountFiles(frames), expected);
  EXPECT_GT(doc["render_fps"].get<double>(), 0.0);
  EXPECT_EQ(doc["mode"], "kinematic");
  EXPECT_TRUE(doc["contacts"].empty());
  EXPECT_THAT(r.err, HasSubstr("rendering with"));
  const Image first = ReadPng(frames + "/frame_00000.png");
  EXPECT_EQ(first.width, 96);
  EXPECT_EQ(first.height, 64);
  char last[64];
  std::snprintf(last, sizeof last, "/frame_%05d.png", expected - 1);
  EXPECT_NE(first.rgb, ReadPng(frames + last).rgb) << "the arm did not move";
  // The motion's duration is the movej timing of the file.
  std::ifstream in(trajectory_);
  EXPECT_NEAR(duration, nlohmann::json::parse(in)["timing"]["duration_s"].get<double>(), 1e-9);
}

TEST_F(Play, AProgramPlaysWithItsSleeps) {
  const std::string frames = Path("frames");
  const auto r = RunCli({"play", "--scene", kSeedScene, script_, "--frames", frames, "--width",
                         "64", "--height", "48", "--fps", "2", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  const auto v = RunCli({"verify", "--scene", kSeedScene, script_});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NEAR(doc["duration_s"].get<double>(),
              nlohmann::json::parse(v.out)["duration_s"].get<double>(), 1e-9);
  EXPECT_EQ(r.err, "");  // --quiet
}

TEST_F(Play, ImageIsAPictureOfTheRequestedSize) {
  const std::string image = Path("seed.png");
  const auto r = RunCli({"play", "--scene", kSeedScene, trajectory_, "--image", image, "--width",
                         "320", "--height", "180", "--tree"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image picture = ReadPng(image);
  EXPECT_EQ(picture.width, 320);
  EXPECT_EQ(picture.height, 180);
  // The same picture without the tree differs: the tree is drawn.
  const std::string plain = Path("plain.png");
  ASSERT_EQ(RunCli({"play", "--scene", kSeedScene, trajectory_, "--image", plain, "--width", "320",
                    "--height", "180"})
                .exit_code,
            0);
  EXPECT_NE(ReadPng(plain).rgb, picture.rgb);
  // The start's TCP is marked green and the goal's red: pixels of those hues, which nothing
  // else in the seed scene has (its obstacles' red is G/R 0.44, the trace blue). The start's
  // mark is mostly behind the arm there (the labels say which is which, in front of all).
  const std::string large = Path("large.png");
  ASSERT_EQ(RunCli({"play", "--scene", kSeedScene, trajectory_, "--image", large}).exit_code, 0);
  int green = 0, red = 0;
  const Image p = ReadPng(large);
  for (std::size_t i = 0; i + 2 < p.rgb.size(); i += 3) {
    const int r = p.rgb[i], g = p.rgb[i + 1], b = p.rgb[i + 2];
    green += g > 1.2 * r && g > 1.2 * b;
    red += r > 100 && g < 0.25 * r && b < 0.3 * r;
  }
  EXPECT_GT(green, 5);
  EXPECT_GT(red, 20);
}

TEST_F(Play, VideoWhenFfmpegIsInstalled) {
  if (!FfmpegAvailable()) GTEST_SKIP() << "ffmpeg is not installed: no video to test";
  const std::string video = Path("seed.mp4");
  const auto r = RunCli({"play", "--scene", kSeedScene, trajectory_, "--video", video, "--width",
                         "96", "--height", "64", "--fps", "5", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(video, std::ios::binary);
  std::string head(12, '\0');
  in.read(head.data(), 12);
  EXPECT_EQ(head.substr(4, 4), "ftyp") << "not an MP4 file";
  EXPECT_GT(std::filesystem::file_size(video), 1000u);
  for (const auto& e : std::filesystem::directory_iterator(dir_.path())) {
    EXPECT_EQ(e.path().string().find("partial"), std::string::npos) << e.path();
  }
}

TEST_F(Play, DynamicPlaybackOfAVerifiedProgramTracksWithoutContacts) {
  const auto r = RunCli({"play", "--scene", kSeedScene, script_, "--frames", Path("dyn"), "--width",
                         "64", "--height", "48", "--fps", "2", "--dynamic", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["mode"], "dynamic");
  EXPECT_TRUE(doc["contacts"].empty()) << doc["contacts"].dump();
  for (const auto& e : doc["max_tracking_error"]) EXPECT_LT(e.get<double>(), 1e-3);
  for (const auto& t : doc["peak_torque"]) EXPECT_LT(t.get<double>(), 150.0);
  // Servos alone lag and sag: larger errors (and here they touch the post).
  const auto plain =
      RunCli({"play", "--scene", kSeedScene, script_, "--frames", Path("dyn2"), "--width", "64",
              "--height", "48", "--fps", "2", "--dynamic", "--no-feedforward", "--quiet"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto p = nlohmann::json::parse(plain.out);
  EXPECT_GT(p["max_tracking_error"][0].get<double>(),
            10 * doc["max_tracking_error"][0].get<double>());
}

TEST_F(Play, BadInput) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"play", "--scene", kSeedScene, trajectory_}, "exactly one of --frames"},
      {{"play", "--scene", kSeedScene, trajectory_, "--frames", Path("a"), "--image",
        Path("b.png")},
       "exactly one of --frames"},
      {{"play", "--scene", kSeedScene, trajectory_, "--image", Path("b.png"), "--dynamic"},
       "drop --dynamic"},
      {{"play", "--scene", kSeedScene, trajectory_, "--image", Path("b.png"), "--camera", "top"},
       "no camera 'top'; its cameras: overview"},
      {{"play", "--scene", kSeedScene, script_, "--image", Path("b.png"), "--tree"},
       "is a program"},
      {{"play", "--scene", kSeedScene, trajectory_, "--image", Path("b.png"), "--lookat", "1,2"},
       "--lookat has 2 values; expected X,Y,Z"},
      {{"play", "--scene", kSeedScene, trajectory_, "--image", Path("b.png"), "--width", "0"},
       "--width"},
      {{"play", "--scene", kSeedScene, trajectory_, "--image", Path("b.png"), "--egl-device", "77"},
       "EGL device 77 does not exist"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << args.back();
    EXPECT_THAT(r.err, HasSubstr(message));
  }
  EXPECT_FALSE(std::filesystem::exists(Path("b.png")));
  // A trajectory planned without --save-tree has no tree to draw.
  const std::string bare = Path("bare.json");
  ASSERT_EQ(RunCli({"plan", "--problem", kSeedProblem, "--out", bare}).exit_code, 0);
  const auto r = RunCli({"play", "--scene", kSeedScene, bare, "--image", Path("c.png"), "--tree"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("has no search trees: plan with --save-tree"));
}

}  // namespace
}  // namespace urplan

namespace urplan {
namespace {

// play --log: a run recorded by send --follow --log, against the fake controller, drawn as it
// moved beside its plan, and its deviation plotted.
TEST_F(Play, ARunLogIsDrawnBesideThePlanWithItsDeviation) {
  // A program send can follow: its stop certified (the arm alone, a short slow move, room for
  // a 1 s silence and 0.5 s stop deadlines, so that a busy machine is never a lost sight).
  const std::string arm = SourcePath("mjcf/ur5.xml");
  const std::string moved = Path("arm.json"), program = Path("arm.script");
  ASSERT_EQ(RunCli({"plan", "--scene", arm, "--start", "-150,-80,75,-85,-90,0", "--goal",
                    "-170,-80,75,-85,-90,0", "--deg", "--out", moved})
                .exit_code,
            0);
  ASSERT_EQ(RunCli({"export", "--scene", arm, moved, "--out", program, "--v", "0.05",
                    "--follow-tube", "0.01", "--follow-silence", "1", "--stop-deadline", "0.5"})
                .exit_code,
            0);
  testing::FakeControllerOptions o;
  o.q = MotionOf(LoadUrScript(program), program).path.front();
  o.fault = testing::FakeControllerOptions::Fault::kDrift;
  o.at = 1.0;
  o.joint = 2;
  testing::FakeController controller(o);
  const std::string log = Path("run.json");
  auto r = RunCli({"send", program, "--host", "127.0.0.1", "--port",
                   std::to_string(controller.secondary_port()), "--rtde-port",
                   std::to_string(controller.rtde_port()), "--dashboard-port",
                   std::to_string(controller.dashboard_port()), "--timeout", "20", "--follow",
                   "--log", log});
  ASSERT_EQ(r.exit_code, 1) << r.err;
  ASSERT_THAT(r.err, HasSubstr("left the certified path: joint 3 (elbow)"));
  const std::string image = Path("run.png"), plot = Path("run.svg"), frames = Path("frames");
  r = RunCli({"play", "--scene", arm, program, "--log", log, "--image", image, "--plot", plot,
              "--width", "160", "--height", "120", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_GT(doc["max_distance"].get<double>(), 0.01);
  EXPECT_EQ(doc["completed"], false);
  EXPECT_EQ(doc["tube"], 0.01);
  EXPECT_TRUE(std::filesystem::exists(image));
  const std::string svg = testing::ReadFile(plot);
  EXPECT_THAT(svg, HasSubstr("<polyline"));
  EXPECT_THAT(svg, HasSubstr("tube 10 mrad"));
  // Frames at 10 fps over the run.
  r = RunCli({"play", "--scene", arm, program, "--log", log, "--frames", frames, "--fps", "10",
              "--width", "64", "--height", "48", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const int n = nlohmann::json::parse(r.out)["frames"];
  EXPECT_EQ(CountFiles(frames), n);
  EXPECT_GE(n, 10);  // the drift leaves the tube after more than a second
  // A run to its end, plotted too.
  testing::FakeControllerOptions fine;
  fine.q = o.q;
  testing::FakeController ok(fine);
  r = RunCli({"send", program, "--host", "127.0.0.1", "--port", std::to_string(ok.secondary_port()),
              "--rtde-port", std::to_string(ok.rtde_port()), "--dashboard-port",
              std::to_string(ok.dashboard_port()), "--timeout", "20", "--follow", "--log", log});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli({"play", "--scene", arm, program, "--log", log, "--image", image, "--plot", plot,
              "--width", "160", "--height", "120", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["completed"], true);
  EXPECT_THAT(testing::ReadFile(plot), HasSubstr("ran to its end"));
  // Not a run log: exit 2 naming the file; --plot without --log.
  r = RunCli({"play", "--scene", arm, program, "--log", trajectory_, "--image", image});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not a urplan run log"));
  r = RunCli({"play", "--scene", arm, program, "--plot", plot, "--image", image});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--plot draws a run log's deviation"));
}

}  // namespace
}  // namespace urplan
