// Issue 36's "Done when" on the robot nobody on the team wrote (../shared/models/ur5_robotiq85):
// MoveIt planning scenes and motion plan requests written from the message definitions
// (tests/data/moveit_shared/) go through the CLI as a MoveIt user's would: import-moveit with the
// SRDF, plan --request, verify, export; and the benchmark folder counts solved / valid / total per
// scenario. Every test skips where ../shared is absent; no verdict depends on a clock (the
// wall-clock limit is a safety net far above the quiet time).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

constexpr char kAbsent[] = "../shared/models/ur5_robotiq85 is absent";
const std::string kData = SourcePath("tests/data/moveit_shared");
const std::string kSafetyNet = std::to_string(testing::kSafetyNetSeconds);

// A fixture: its name (NAME_scene.yaml, NAME_request.yaml) and the request's arm start and goal.
struct Fixture {
  std::string name;
  std::vector<double> start, goal;
};
const std::vector<double> kLow = {-1.35, 1.8, -2.05, -1.57, 0.0};
std::vector<double> Pan(double pan, const std::vector<double>& rest) {
  std::vector<double> q = {pan};
  q.insert(q.end(), rest.begin(), rest.end());
  return q;
}
const Fixture kFixtures[] = {
    {"table", Pan(1.0, kLow), Pan(-1.0, kLow)},
    {"shelf", {1.57, -1.3, 1.3, -1.57, -1.57, 0.0}, {-1.57, -1.1, 1.9, -0.8, 1.57, 0.0}},
    {"cage", Pan(0.0, kLow), Pan(3.0, kLow)},
    {"box_with_lid", Pan(1.0, kLow), Pan(-1.0, kLow)},
};

void ExpectNear(const nlohmann::json& q, const std::vector<double>& expected, double tolerance) {
  ASSERT_EQ(q.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(q[i].get<double>(), expected[i], tolerance) << i;
}

class MoveItE2e : public ::testing::TestWithParam<Fixture> {
 protected:
  void SetUp() override {
    urdf_ = testing::SharedModel("ur5_robotiq85/ur5.urdf");
    if (urdf_.empty()) GTEST_SKIP() << kAbsent;
    srdf_ = testing::SharedModel("ur5_robotiq85/ur5.srdf");
  }
  std::string Path(const std::string& name) const { return (dir_.path() / name).string(); }
  testing::TempDir dir_;
  std::string urdf_, srdf_;
};

TEST_P(MoveItE2e, ImportPlanVerifyExport) {
  const std::string name = GetParam().name;
  const std::string scene = Path(name + ".xml");
  auto r = RunCli({"scene", "import-moveit", kData + "/" + name + "_scene.yaml", "--robot", urdf_,
                   "--srdf", srdf_, "--out", scene});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(scene));
  const std::string xml = testing::ReadFile(scene);
  EXPECT_THAT(xml, HasSubstr("filterparent=\"disable\"")) << "checked as MoveIt checks it";

  const std::string traj = Path(name + ".json");
  r = RunCli({"plan", "--request", kData + "/" + name + "_request.yaml", "--scene", scene, "--out",
              traj, "--time-limit", kSafetyNet});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(testing::ReadFile(traj));
  ASSERT_GE(doc["points"].size(), 2u);
  // The request's start (its gripper joints left out) and goal, within the goal's tolerance.
  ExpectNear(doc["points"].front()["positions"], GetParam().start, 1e-12);
  ExpectNear(doc["points"].back()["positions"], GetParam().goal, 0.001 + 1e-12);

  r = RunCli({"verify", traj, "--scene", scene});
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;

  const std::string script = Path(name + ".script");
  r = RunCli({"export", traj, "--scene", scene, "--out", script});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string program = testing::ReadFile(script);
  EXPECT_THAT(program, HasSubstr("movej("));
  // The program as written certifies too.
  r = RunCli({"verify", script, "--scene", scene});
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, MoveItE2e, ::testing::ValuesIn(kFixtures),
                         [](const auto& info) { return info.param.name; });

// The benchmark folder: table/request0002's start is in collision (counted invalid, not run).
TEST(MoveItE2eBench, CountsSolvedValidTotalPerScenario) {
  const std::string urdf = testing::SharedModel("ur5_robotiq85/ur5.urdf");
  if (urdf.empty()) GTEST_SKIP() << kAbsent;
  testing::TempDir dir;
  const std::string out = (dir.path() / "bench").string();
  const auto r =
      RunCli({"bench", "--moveit", kData + "/bench", "--robot", urdf, "--srdf",
              testing::SharedModel("ur5_robotiq85/ur5.srdf"), "--planners", "rrt-connect", "--runs",
              "2", "--time-limit", kSafetyNet, "--no-plots", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(testing::ReadFile(out + "/results.json"));
  EXPECT_FALSE(doc["interrupted"].get<bool>());
  std::map<std::string, nlohmann::json> by;
  for (const auto& row : doc["scenarios"]) {
    EXPECT_EQ(row["planner"], "rrt-connect");
    by[row["scenario"]] = row;
  }
  ASSERT_EQ(by.size(), 2u);
  const auto& table = by["table"];
  EXPECT_EQ(table["problems"], 3);
  EXPECT_EQ(table["total"], 6);
  EXPECT_EQ(table["valid"], 4);
  EXPECT_EQ(table["solved"], 4);
  EXPECT_EQ(table["verified"], 4);
  EXPECT_EQ(table["unreadable"], 0);
  const auto& shelf = by["shelf"];
  EXPECT_EQ(shelf["problems"], 3);
  EXPECT_EQ(shelf["total"], 6);
  EXPECT_EQ(shelf["valid"], 6);
  EXPECT_EQ(shelf["solved"], 6);
  EXPECT_EQ(shelf["verified"], 6);
  EXPECT_EQ(doc["moveit"]["scenes_compiled"], 6);
  const std::string report = testing::ReadFile(out + "/report.md");
  EXPECT_THAT(report, HasSubstr("| table | rrt-connect | 4 / 4 / 6 |"));
  EXPECT_THAT(report, HasSubstr("| shelf | rrt-connect | 6 / 6 / 6 |"));
  EXPECT_THAT(report, HasSubstr("table/request0002: start"));
}

}  // namespace
}  // namespace urplan
