// MuJoCo's errors as exceptions (src/model/mujoco_handlers.h): thrown through MuJoCo's C frames,
// caught by the caller on its own thread, the mjData usable again after mj_resetData; the command
// line reports them with exit status 3 and leaves no partial output.
#include "src/model/mujoco_handlers.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "src/model/mujoco_ptr.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::SourcePath;

// A UR5 among 300 small boxes in the sweep of its shoulder, with an mjData stack (nstack, in
// mjtNums) big enough for MuJoCo's compiler at qpos0 (about 3300) but not for the contacts of the
// sweep (6000 to 10000 in MuJoCo 2.2.2): stepping through the sweep raises "Stack overflow".
constexpr int kSmallStack = 4500;

std::string WriteCrowdedScene(const testing::TempDir& dir) {
  // Include paths are relative to the scene's folder (absolute ones break, docs/PITFALLS.md).
  const std::string ur5 = fs::relative(SourcePath("mjcf/ur5"), dir.path()).string();
  std::ostringstream xml;
  xml << "<mujoco model=\"crowded\">\n  <include file=\"" << ur5 << "/ur5_common.xml\"/>\n"
      << "  <size nstack=\"" << kSmallStack << "\" nconmax=\"2000\" njmax=\"3000\"/>\n"
      << "  <worldbody>\n    <body name=\"mount\">\n      <include file=\"" << ur5
      << "/ur5_arm.xml\"/>\n    </body>\n";
  for (int a = 0; a < 12; ++a) {
    for (int r = 0; r < 5; ++r) {
      for (int z = 0; z < 5; ++z) {
        const double angle = 3.3 + 0.06 * a, radius = 0.3 + 0.1 * r;
        xml << "    <geom type=\"box\" size=\"0.03 0.03 0.03\" pos=\"" << radius * std::cos(angle)
            << " " << radius * std::sin(angle) << " " << -0.05 + 0.1 * z << "\"/>\n";
      }
    }
  }
  xml << "  </worldbody>\n</mujoco>\n";
  return dir.Write("crowded.xml", xml.str());
}

// The shoulder's sweep through the boxes, base to tip (the UR5's joints and actuators in order).
const std::vector<double> kSweepFrom = {-0.5, -0.6, 1.2, -0.6, -1.57, 0};
const std::vector<double> kSweepTo = {1.5, -0.6, 1.2, -0.6, -1.57, 0};

ModelPtr Load(const std::string& path) {
  char error[1024] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  EXPECT_NE(m.get(), nullptr) << error;
  return m;
}

TEST(MujocoHandlers, ErrorThrowsThroughMujocosFrames) {
  InstallMujocoHandlers();
  const ModelPtr m = Load(SourcePath("mjcf/ur5.xml"));
  ASSERT_NE(m, nullptr);
  const DataPtr d = MakeData(m.get());
  // mj_stackAlloc raises the error inside libmujoco and would hand out memory past the stack
  // if the handler returned.
  try {
    mj_stackAlloc(d.get(), d->nstack + 1);
    ADD_FAILURE() << "mj_stackAlloc returned";
  } catch (const MujocoError& e) {
    EXPECT_STREQ(e.what(), "Stack overflow");
  }
  mj_resetData(m.get(), d.get());
  EXPECT_EQ(d->pstack, 0);
  mj_forward(m.get(), d.get());
  EXPECT_TRUE(std::isfinite(d->qacc[0]));
}

// A real engine error: the constraint solver runs out of stack, several C frames deep in
// mj_forward, with the arm posed along the sweep, deep in the boxes.
TEST(MujocoHandlers, ConstraintSolverStackOverflowThrows) {
  InstallMujocoHandlers();
  testing::TempDir dir;
  const ModelPtr m = Load(WriteCrowdedScene(dir));
  ASSERT_NE(m, nullptr);
  const DataPtr d = MakeData(m.get());
  auto sweep = [&] {
    for (int k = 0; k <= 100; ++k) {
      for (int i = 0; i < 6; ++i) {
        d->qpos[i] = kSweepFrom[i] + k / 100.0 * (kSweepTo[i] - kSweepFrom[i]);
      }
      mj_forward(m.get(), d.get());
    }
  };
  EXPECT_THROW(sweep(), MujocoError);
  // On another thread, the exception reaches that thread's caller.
  mj_resetData(m.get(), d.get());
  std::future<void> other = std::async(std::launch::async, sweep);
  EXPECT_THROW(other.get(), MujocoError);
}

#ifdef URPLAN_HAVE_RENDER
// The command line: MuJoCo's message, exit status 3, nothing on stdout and no frames left.
TEST(MujocoHandlers, PlayReportsInternalErrorWithStatus3) {
  testing::TempDir dir;
  const std::string scene = WriteCrowdedScene(dir);
  const nlohmann::json trajectory = {{"format", "urplan-trajectory"},
                                     {"version", 1},
                                     {"points",
                                      {{{"positions", kSweepFrom}, {"time_from_start", 0.0}},
                                       {{"positions", kSweepTo}, {"time_from_start", 2.0}}}}};
  const std::string path = dir.Write("sweep.json", trajectory.dump());
  const std::string frames = (dir.path() / "frames").string();
  const auto r = testing::RunCli({"play", "--scene", scene, path, "--frames", frames, "--width",
                                  "32", "--height", "32", "--fps", "4", "--dynamic", "--quiet"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("urplan: internal error in MuJoCo: Stack overflow\n"));
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(frames));
}
#endif

}  // namespace
}  // namespace urplan
