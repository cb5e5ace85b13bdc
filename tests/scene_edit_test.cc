// urplan scene: editing obstacles, the mount and the margin as MJCF text, end to end.
#include "src/scene_edit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/types.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

class SceneEdit : public ::testing::Test {
 protected:
  void SetUp() override {
    // The seed workspace, written into a temporary folder (its include paths rewritten).
    scene_ = Path("seed.xml");
    const auto r = RunCli({"scene", "mount", SourcePath("mjcf/scenes/seed_workspace.xml"),
                           "--yaw-deg", "22.5", "--out", scene_});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::string Path(const std::string& name) const { return (dir_.path() / name).string(); }
  testing::TempDir dir_;
  std::string scene_;
};

TEST_F(SceneEdit, ImportThenExportGivesTheSameMatrix) {
  const std::string csv =
      dir_.Write("obs.csv",
                 "# the lab, metres\n"
                 "x1,y1,z1,x2,y2,z2,r\n"
                 "0.1,0.2,0.3,0.4,0.5,0.6,0.05\n"
                 "-0.123456789012345,1e-3,0,0.7,-0.25,0.5,0.0333333333333333\n");
  auto r = RunCli({"scene", "import", scene_, csv, "--replace"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli({"scene", "export", scene_});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<Capsule> back = ReadObstacles(dir_.Write("back.csv", r.out));
  const std::vector<Capsule> given = ReadObstacles(csv);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LE((back[i].from - given[i].from).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((back[i].to - given[i].to).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(back[i].radius, given[i].radius, 1e-12);
  }
  EXPECT_EQ(back[0].name, "obs_1");
  // JSON, as 7-arrays and as objects, gives the same.
  const std::string json = dir_.Write(
      "obs.json",
      R"([[0.1,0.2,0.3,0.4,0.5,0.6,0.05], {"name": "post", "from": [1,2,3], "to": [1,2,4], "radius": 0.5}])");
  r = RunCli({"scene", "import", scene_, json, "--replace"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli({"scene", "export", scene_, "--format", "json"});
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["obstacles"].size(), 2u);
  EXPECT_EQ(doc["obstacles"][1]["name"], "post");
  EXPECT_EQ(doc["obstacles"][1]["to"][2].get<double>(), 4.0);
  EXPECT_EQ(doc["obstacles"][0]["radius"].get<double>(), 0.05);
}

TEST_F(SceneEdit, NewThenListRoundTrip) {
  const std::string obs =
      dir_.Write("obs.csv", "0.45,0,0,0.45,0,0.46,0.07\n-0.6,0,-0.49,0.6,0,-0.49,0.5\n");
  const std::string lab = Path("lab.xml");
  auto r = RunCli({"scene", "new", "--robot", SourcePath("mjcf/ur5.xml"), "--obstacles", obs,
                   "--yaw-deg", "22.5", "--xyz", "0.1,0.2,0.3", "--out", lab});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli({"scene", "list", lab, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["obstacles"].size(), 2u);
  EXPECT_EQ(doc["obstacles"][0]["from"], nlohmann::json({0.45, 0.0, 0.0}));
  EXPECT_EQ(doc["obstacles"][1]["radius"].get<double>(), 0.5);
  EXPECT_NEAR(doc["mount"]["yaw_deg"].get<double>(), 22.5, 1e-12);
  EXPECT_EQ(doc["mount"]["pos"], nlohmann::json({0.1, 0.2, 0.3}));
  // The new scene is a scene urplan plans in.
  r = RunCli({"check", "--scene", lab, "--q", "-150,-80,75,-85,-90,0", "--deg"});
  EXPECT_NE(r.exit_code, 2) << r.err;
  // A user's model: Menagerie's UR5e.
  const std::string ur5e = testing::SharedModel("menagerie_ur5e/ur5e.xml");
  if (!ur5e.empty()) {
    r = RunCli({"scene", "new", "--robot", ur5e, "--obstacles", obs, "--out", Path("e.xml")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = RunCli({"check", "--scene", Path("e.xml"), "--q", "0,-90,90,-90,-90,0", "--deg", "--tcp",
                "attachment_site"});
    EXPECT_NE(r.exit_code, 2) << r.err;
  }
}

TEST_F(SceneEdit, AnObstacleInThePathMakesAValidConfigurationInvalid) {
  const std::vector<std::string> check = {
      "check", "--scene", scene_, "--q", "-150,-80,75,-85,-90,0", "--deg"};
  ASSERT_EQ(RunCli(check).exit_code, 0);
  // A capsule through the TCP at this configuration.
  auto r = RunCli({"scene", "add-capsule", scene_, "--from", "0.25,0.51,0.2", "--to",
                   "0.25,0.51,0.4", "--radius", "0.03", "--name", "intruder"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli(check);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.out, HasSubstr("intruder"));
  ASSERT_EQ(RunCli({"scene", "remove", scene_, "intruder"}).exit_code, 0);
  EXPECT_EQ(RunCli(check).exit_code, 0);
}

TEST_F(SceneEdit, MountYawRotatesTheTcpExactly) {
  const std::vector<std::string> fk = {"fk",   "--scene", scene_, "--q", "-150,-80,75,-85,-90,0",
                                       "--deg"};
  ASSERT_EQ(RunCli({"scene", "mount", scene_, "--yaw-deg", "0"}).exit_code, 0);
  const auto zero = nlohmann::json::parse(RunCli(fk).out)["pos"];
  ASSERT_EQ(RunCli({"scene", "mount", scene_, "--yaw-deg", "40"}).exit_code, 0);
  const auto turned = nlohmann::json::parse(RunCli(fk).out)["pos"];
  const double c = std::cos(DegToRad(40)), s = std::sin(DegToRad(40));
  const double x = zero[0].get<double>(), y = zero[1].get<double>();
  EXPECT_NEAR(turned[0].get<double>(), c * x - s * y, 1e-12);
  EXPECT_NEAR(turned[1].get<double>(), s * x + c * y, 1e-12);
  EXPECT_NEAR(turned[2].get<double>(), zero[2].get<double>(), 1e-12);
}

TEST_F(SceneEdit, InflateIsRecordedAndNotAppliedTwice) {
  auto r = RunCli({"scene", "inflate", scene_, "--margin", "0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const SceneFile once(scene_);
  EXPECT_EQ(*once.inflation(), 0.01);
  for (const Capsule& c : once.obstacles()) {
    if (c.name == "obs_post") {
      EXPECT_EQ(c.radius, 0.08);
    }
  }
  const std::string before = testing::ReadFile(scene_);
  r = RunCli({"scene", "inflate", scene_, "--margin", "0.01"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("already inflated by 0.01 m"));
  EXPECT_EQ(testing::ReadFile(scene_), before) << "a refused edit changed the file";
  r = RunCli({"scene", "inflate", scene_, "--margin", "0.01", "--again"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(*SceneFile(scene_).inflation(), 0.02);
}

TEST_F(SceneEdit, EverythingElseSurvivesAnEdit) {
  const std::string before = testing::ReadFile(scene_);
  auto r = RunCli({"scene", "add-capsule", scene_, "--from", "1,1,0", "--to", "1,1,1", "--radius",
                   "0.05", "--name", "extra"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string after = testing::ReadFile(scene_);
  const std::string line =
      "    <geom name=\"extra\" class=\"obstacle\" type=\"capsule\" fromto=\"1 1 0 1 1 1\" "
      "size=\"0.05\"/>\n";
  ASSERT_THAT(after, HasSubstr(line));
  after.erase(after.find(line), line.size());
  EXPECT_EQ(after, before) << "the edit touched more than its line";
  EXPECT_THAT(before, HasSubstr("<!-- the obstacle in the middle of the way"));
  // --out leaves the input as it is; --dry-run writes nothing.
  const std::string now = testing::ReadFile(scene_);
  r = RunCli({"scene", "remove", scene_, "extra", "--out", Path("other.xml")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::ReadFile(scene_), now);
  EXPECT_EQ(testing::ReadFile(Path("other.xml")), before);
  r = RunCli({"scene", "remove", scene_, "extra", "--dry-run"});
  EXPECT_EQ(r.out, before);
  EXPECT_EQ(testing::ReadFile(scene_), now);
}

TEST_F(SceneEdit, BadInputIsRefusedAndTheFileIsUntouched) {
  const std::string before = testing::ReadFile(scene_);
  const std::string not_mjcf = dir_.Write("x.xml", "<robot><link/></robot>\n");
  const std::string broken = dir_.Write("b.xml", "<mujoco><worldbody></mujoco>\n");
  const std::string bad_csv = dir_.Write("bad.csv", "0,0,0,1,1,1,0.1\n0,0,zero,1,1,1,0.1\n");
  const std::string short_csv = dir_.Write("short.csv", "0,0,0,1,1,1\n");
  const std::string zero_csv = dir_.Write("zero.csv", "0,0,0,1,1,1,0\n");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"scene", "remove", scene_, "nope"}, "no obstacle named 'nope' (obstacles: obs_table"},
      {{"scene", "add-capsule", scene_, "--from", "0,0,0", "--to", "0,0,1", "--radius", "0.1",
        "--name", "obs_post"},
       "a geom named 'obs_post' already exists"},
      {{"scene", "add-capsule", scene_, "--from", "0,0,0", "--to", "0,0,1", "--radius", "-0.1"},
       "the radius must be > 0 m"},
      {{"scene", "add-capsule", scene_, "--from", "0,0,0", "--to", "0,0,1", "--radius", "0"},
       "the radius must be > 0 m"},
      {{"scene", "add-capsule", scene_, "--from", "0,0", "--to", "0,0,1", "--radius", "0.1"},
       "--from has 2 values; expected X,Y,Z"},
      {{"scene", "add-capsule", scene_, "--from", "0,0,x", "--to", "0,0,1", "--radius", "0.1"},
       "--from: value 3 ('x') is not a number"},
      {{"scene", "import", scene_, bad_csv}, "bad.csv:2: column 3 ('zero') is not a finite number"},
      {{"scene", "import", scene_, short_csv}, "short.csv:1: 6 fields; expected 7"},
      {{"scene", "import", scene_, zero_csv}, "zero.csv:1: the radius (column 7) must be > 0 m"},
      {{"scene", "move", scene_, "floor", "--from", "0,0,0", "--to", "0,0,1"},
       "geom 'floor' is not a capsule obstacle"},
      {{"scene", "list", not_mjcf}, "not an MJCF file (root element <robot>"},
      {{"scene", "list", broken}, "not XML"},
      {{"scene", "list", Path("missing.xml")}, "cannot be read"},
      {{"scene", "mount", scene_, "--yaw-deg", "nan"}, "yaw"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << args[1] << " " << message << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(message));
  }
  EXPECT_EQ(testing::ReadFile(scene_), before);
  // An edit that MuJoCo refuses: removing a geom a <pair> names. MuJoCo's message is quoted.
  std::string with_pair = before;
  with_pair.insert(
      with_pair.find("</mujoco>"),
      "  <contact>\n    <pair geom1=\"obs_post\" geom2=\"tool_col\"/>\n  </contact>\n");
  const std::string paired = dir_.Write("paired.xml", with_pair);
  const auto r = RunCli({"scene", "remove", paired, "obs_post"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("does not compile, MuJoCo says:"));
  EXPECT_THAT(r.err, HasSubstr("obs_post"));
  EXPECT_EQ(testing::ReadFile(paired), with_pair);
  for (const auto& e : std::filesystem::directory_iterator(dir_.path())) {
    EXPECT_EQ(e.path().filename().string()[0] == '.', false) << "left behind: " << e.path();
  }
}

}  // namespace
}  // namespace urplan
