// Replays the inputs the fuzzers found (tests/fuzz/regressions/TARGET/*) through the fuzz
// targets' bodies: each must end cleanly (a trap, an exception other than InputError, or a
// sanitizer report in the sanitizer build fails the test).
#include <filesystem>
#include <functional>
#include <map>

#include "tests/fuzz/targets.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;

const std::map<std::string, std::function<int(const std::uint8_t*, std::size_t)>>& Targets() {
  static const std::map<std::string, std::function<int(const std::uint8_t*, std::size_t)>> t = {
      {"problem", fuzz::FuzzProblem},    {"trajectory", fuzz::FuzzTrajectory},
      {"urscript", fuzz::FuzzUrScript},  {"obstacles", fuzz::FuzzObstacles},
      {"scene", fuzz::FuzzSceneEditor},  {"rtde", fuzz::FuzzRtde},
      {"secondary", fuzz::FuzzSecondary}};
  return t;
}

TEST(FuzzRegressions, EveryFoundInputEndsCleanly) {
  const fs::path root = testing::SourcePath("tests/fuzz/regressions");
  int inputs = 0;
  for (const auto& [name, target] : Targets()) {
    const fs::path dir = root / name;
    if (!fs::exists(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string bytes = testing::ReadFile(entry.path().string());
      SCOPED_TRACE(entry.path().string());
      EXPECT_EQ(target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
      ++inputs;
    }
  }
  EXPECT_GT(inputs, 0) << "no regression inputs under " << root;
}

}  // namespace
}  // namespace urplan
