// Headless rendering: a real EGL context (Mesa's llvmpipe on a CPU machine), real pixels.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "src/model/problem.h"
#include "src/platform/atomic_file.h"
#include "src/render/renderer.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::SourcePath;

class Render : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { context_ = new EglContext(); }
  static void TearDownTestSuite() {
    delete context_;
    context_ = nullptr;
  }
  RenderOptions Options(int w, int h) const {
    RenderOptions o;
    o.width = w;
    o.height = h;
    o.high_quality = false;
    return o;
  }
  static EglContext* context_;
  Problem problem_ = LoadProblem(SourcePath("mjcf/problems/seed.json"));
  std::shared_ptr<const Scene> scene_ = Scene::Load(problem_.scene_path);
};
EglContext* Render::context_ = nullptr;

// The pixel at (x, y) as r, g, b in 0..255.
std::array<int, 3> Pixel(const Image& image, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * image.width + x) * 3;
  return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}

TEST_F(Render, SeedWorkspaceIsNotBlankAndHasTheRequestedSize) {
  EXPECT_FALSE(context_->renderer().empty());
  Renderer renderer(scene_, Options(320, 200), *context_);
  const Image& image = renderer.Render(problem_.start);
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 200);
  ASSERT_EQ(image.rgb.size(), 320u * 200u * 3u);
  std::set<int> colours;
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    colours.insert(image.rgb[i] << 16 | image.rgb[i + 1] << 8 | image.rgb[i + 2]);
  }
  EXPECT_GT(colours.size(), 200u) << "a blank or flat image";
}

TEST_F(Render, TheObstacleColourAppearsWhereTheObstacleProjects) {
  // A free camera looking straight at obs_post's middle (0.45, 0, 0.23) from the -y side.
  RenderOptions o = Options(160, 120);
  o.camera.lookat = Eigen::Vector3d(0.45, 0.0, 0.23);
  o.camera.azimuth = 90.0;
  o.camera.elevation = 0.0;
  o.camera.distance = 0.6;
  Renderer renderer(scene_, o, *context_);
  const Image& image = renderer.Render(problem_.start);
  const auto centre = Pixel(image, 80, 60);
  // obs_post is rgba 0.8 0.35 0.3: red well above green and blue.
  EXPECT_GT(centre[0], centre[1] + 40) << centre[0] << " " << centre[1] << " " << centre[2];
  EXPECT_GT(centre[0], centre[2] + 40);
  // A corner is the sky, not the obstacle.
  const auto corner = Pixel(image, 2, 2);
  EXPECT_LT(corner[0], corner[2]);
}

TEST_F(Render, DifferentConfigurationsDifferAndTheSameRendersTheSame) {
  Renderer renderer(scene_, Options(200, 150), *context_);
  const Image start = renderer.Render(problem_.start);
  const Image again = renderer.Render(problem_.start);
  const Image goal = renderer.Render(problem_.goal);
  EXPECT_EQ(start.rgb, again.rgb) << "the same configuration rendered different pixels";
  std::size_t differing = 0;
  for (std::size_t i = 0; i < start.rgb.size(); ++i) differing += start.rgb[i] != goal.rgb[i];
  EXPECT_GT(differing, start.rgb.size() / 100) << "start and goal look the same";
}

TEST_F(Render, OverlaysAndContactsChangeThePicture) {
  Renderer renderer(scene_, Options(200, 150), *context_);
  const Image plain = renderer.Render(problem_.start);
  Overlay overlay;
  overlay.ghosts.push_back({problem_.goal, 0.5f});
  for (int g = 0; g < scene_->model()->ngeom; ++g) {
    if (scene_->geom_role(g) == GeomRole::kArm) overlay.red_geoms.push_back(g);
  }
  const Image marked = renderer.Render(problem_.start, overlay);
  EXPECT_NE(plain.rgb, marked.rgb);
  // Red arm: more strongly red pixels than before.
  auto reds = [](const Image& im) {
    int n = 0;
    for (std::size_t i = 0; i < im.rgb.size(); i += 3) {
      n += im.rgb[i] > 120 && im.rgb[i + 1] < 60 && im.rgb[i + 2] < 60;
    }
    return n;
  };
  EXPECT_GT(reds(marked), reds(plain) + 50);
}

TEST_F(Render, PngRoundTripAndLargerThanTheModelsBuffer) {
  RenderOptions o = Options(2000, 1100);  // the seed scene's buffer is 1920x1080
  Renderer renderer(scene_, o, *context_);
  EXPECT_TRUE(renderer.enlarged());
  const Image& image = renderer.Render(problem_.start);
  testing::TempDir dir;
  const std::string path = (dir.path() / "big.png").string();
  WriteFileAtomically(path, EncodePng(image));
  const Image back = ReadPng(path);
  EXPECT_EQ(back.width, 2000);
  EXPECT_EQ(back.height, 1100);
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_THROW(ReadPng(dir.Write("not.png", "hello")), InputError);
}

TEST_F(Render, UnknownCameraListsTheModelsCameras) {
  RenderOptions o = Options(64, 48);
  o.camera.name = "nope";
  try {
    Renderer renderer(scene_, o, *context_);
    FAIL() << "accepted an unknown camera";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no camera 'nope'; its cameras: overview"));
  }
}

TEST(EglContext, AMissingDeviceIsAClearError) {
  try {
    EglContext context(999);
    FAIL() << "device 999 exists?";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("EGL device 999 does not exist"));
  }
}

}  // namespace
}  // namespace urplan
