// What a command loads at start-up: OMPL (with Boost) and EGL are loaded only by the commands
// that use them, and a missing OMPL module is named.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "planners/ompl_planner.h"
#include "planners/registry.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::RunCli;
using testing::SourcePath;
using testing::TempDir;

// The shared libraries the urplan program names (its ELF DT_NEEDED entries), one per line.
std::string NeededLibraries() {
  const std::string command = "objdump -p '" + std::string(URPLAN_BINARY) + "' 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {};
  std::string out;
  char line[512];
  while (std::fgets(line, sizeof line, pipe)) {
    if (std::string(line).find("NEEDED") != std::string::npos) out += line;
  }
  pclose(pipe);
  return out;
}

TEST(Startup, TheCommandLinksNeitherOmplNorEglNorLibcrypto) {
  const std::string needed = NeededLibraries();
  if (needed.empty()) GTEST_SKIP() << "objdump (binutils) is not installed";
  EXPECT_THAT(needed, HasSubstr("libmujoco"));
  EXPECT_THAT(needed, Not(HasSubstr("libompl")));
  EXPECT_THAT(needed, Not(HasSubstr("libboost")));
  EXPECT_THAT(needed, Not(HasSubstr("libEGL")));
  EXPECT_THAT(needed, Not(HasSubstr("libOpenGL")));
  EXPECT_THAT(needed, Not(HasSubstr("libcrypto")));
}

TEST(Startup, TheCommandExportsUrplansSymbolsOnlyForItsModule) {
  // Eigen's templates exported from the program were bound by libompl in place of its own (a
  // crash in OMPL's setup when the program was built for another CPU).
  const std::string command =
      "nm -DC --defined-only '" + std::string(URPLAN_BINARY) + "' 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string line, offending;
  char buffer[4096];
  int urplan = 0;
  while (std::fgets(buffer, sizeof buffer, pipe)) {
    line = buffer;
    if (line.find("urplan::") != std::string::npos) {
      ++urplan;
    } else if (line.find("Eigen::") != std::string::npos) {
      offending += line;
    }
  }
  pclose(pipe);
  if (urplan == 0 && offending.empty()) GTEST_SKIP() << "nm (binutils) is not installed";
  EXPECT_EQ(offending, "");
  if (HaveOmpl()) {
    EXPECT_GT(urplan, 0) << "the OMPL module binds to urplan's symbols";
  }
}

TEST(Startup, AnOmplPlannerLoadsItsModule) {
  if (!HaveOmpl()) GTEST_SKIP() << "built without OMPL";
  TempDir dir;
  const std::string out = (dir.path() / "t.json").string();
  const auto r = RunCli({"plan", "--problem", SourcePath("mjcf/problems/seed.json"), "--planner",
                         "ompl:RRTConnect", "--out", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("ompl:RRTConnect solved"));
}

TEST(Startup, AMissingOmplModuleIsNamedAndNothingIsWritten) {
  if (!HaveOmpl()) GTEST_SKIP() << "built without OMPL";
  TempDir dir;
  const std::string out = (dir.path() / "t.json").string();
  const std::string missing = (dir.path() / "liburplan_ompl.so").string();
  setenv("URPLAN_OMPL_MODULE", missing.c_str(), 1);
  const auto r = RunCli({"plan", "--problem", SourcePath("mjcf/problems/seed.json"), "--planner",
                         "ompl:RRTConnect", "--out", out});
  unsetenv("URPLAN_OMPL_MODULE");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("the OMPL module liburplan_ompl.so cannot be loaded"));
  EXPECT_THAT(r.err, HasSubstr(missing + ": no such file"));
  EXPECT_FALSE(std::filesystem::exists(out));
  // Our own planners need no module.
  setenv("URPLAN_OMPL_MODULE", missing.c_str(), 1);
  const auto ours =
      RunCli({"plan", "--problem", SourcePath("mjcf/problems/seed.json"), "--out", out});
  unsetenv("URPLAN_OMPL_MODULE");
  EXPECT_EQ(ours.exit_code, 0) << ours.err;
}

TEST(Startup, ProgramsThatLinkOmplsCodeNeedNoModule) {
  if (!HaveOmpl()) GTEST_SKIP() << "built without OMPL";
  // The test program links planners/ompl_search.cc itself (as the Python module does).
  setenv("URPLAN_OMPL_MODULE", "/nonexistent/liburplan_ompl.so", 1);
  EXPECT_NE(MakeSearchAlgorithm("ompl:RRTConnect"), nullptr);
  unsetenv("URPLAN_OMPL_MODULE");
}

}  // namespace
}  // namespace urplan
