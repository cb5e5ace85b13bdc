// urplan scene: editing obstacles, the mount and the margin as MJCF text, end to end.
#include "src/edit/scene_edit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/core/types.h"
#include "src/edit/obstacle_io.h"
#include "src/model/mujoco_ptr.h"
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
       "geom 'floor' is not an obstacle"},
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

// The compiled model of a scene file, with its kinematics computed (geom_xpos, geom_xmat).
class Compiled {
 public:
  explicit Compiled(const std::string& path) {
    char error[1024] = "";
    m_.reset(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
    if (!m_) throw std::runtime_error(error);
    d_ = MakeData(m_.get());
    mj_kinematics(m_.get(), d_.get());
  }
  int Geom(const std::string& name) const { return mj_name2id(m_.get(), mjOBJ_GEOM, name.c_str()); }
  int Type(int g) const { return m_->geom_type[g]; }
  Eigen::Vector3d Size(int g) const { return Eigen::Vector3d(m_->geom_size + 3 * g); }
  Eigen::Vector3d Pos(int g) const { return Eigen::Vector3d(d_->geom_xpos + 3 * g); }
  Eigen::Matrix3d Rot(int g) const {
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->geom_xmat + 9 * g);
  }

 private:
  ModelPtr m_;
  DataPtr d_;
};

Eigen::Matrix3d AxisRotation(int axis, double deg) {
  return Eigen::AngleAxisd(DegToRad(deg), Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

nlohmann::json ListedObstacles(const std::string& scene) {
  const auto r = RunCli({"scene", "list", scene, "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out)["obstacles"];
}

// The seed scene with one obstacle of each new type added through the command line.
class SceneTypes : public SceneEdit {
 protected:
  void SetUp() override {
    SceneEdit::SetUp();
    before_ = testing::ReadFile(scene_);
    for (const std::vector<std::string>& add : std::vector<std::vector<std::string>>{
             {"add-box", "--pos", "0.5,-0.1,0.2", "--size", "0.1,0.2,0.05", "--euler", "30,-20,50",
              "--name", "crate"},
             {"add-cylinder", "--from", "0.4,0.3,0", "--to", "0.4,0.5,0.6", "--radius", "0.04",
              "--name", "drum"},
             {"add-sphere", "--pos", "-0.3,0.4,0.5", "--radius", "0.08", "--name", "ball"}}) {
      std::vector<std::string> args = {"scene", add[0], scene_};
      args.insert(args.end(), add.begin() + 1, add.end());
      const auto r = RunCli(args);
      ASSERT_EQ(r.exit_code, 0) << add[0] << ": " << r.err;
    }
  }
  std::string before_;
};

TEST_F(SceneTypes, MujocoCompilesEachTypeAsAsked) {
  const Compiled c(scene_);
  // The box: MJCF's euler "30 -20 50" (degrees, eulerseq xyz) is about x, then the new y, then
  // the new z.
  const int box = c.Geom("crate");
  ASSERT_GE(box, 0);
  EXPECT_EQ(c.Type(box), mjGEOM_BOX);
  EXPECT_LE((c.Size(box) - Eigen::Vector3d(0.1, 0.2, 0.05)).norm(), 1e-15);
  EXPECT_LE((c.Pos(box) - Eigen::Vector3d(0.5, -0.1, 0.2)).norm(), 1e-15);
  const Eigen::Matrix3d expected = AxisRotation(0, 30) * AxisRotation(1, -20) * AxisRotation(2, 50);
  EXPECT_LE((c.Rot(box) - expected).cwiseAbs().maxCoeff(), 1e-12) << c.Rot(box);
  // The same as MuJoCo makes of the euler attribute itself.
  testing::TempDir dir;
  const Compiled own(
      dir.Write("euler.xml",
                "<mujoco><compiler angle=\"degree\"/><worldbody><geom name=\"b\" type=\"box\" "
                "size=\"0.1 0.2 0.05\" euler=\"30 -20 50\"/></worldbody></mujoco>\n"));
  EXPECT_LE((c.Rot(box) - own.Rot(own.Geom("b"))).cwiseAbs().maxCoeff(), 1e-12);
  // The cylinder: radius and half-length, centred between its ends, its z along the segment.
  const int drum = c.Geom("drum");
  ASSERT_GE(drum, 0);
  EXPECT_EQ(c.Type(drum), mjGEOM_CYLINDER);
  const Eigen::Vector3d from(0.4, 0.3, 0), to(0.4, 0.5, 0.6);
  EXPECT_NEAR(c.Size(drum)[0], 0.04, 1e-15);
  EXPECT_NEAR(c.Size(drum)[1], (to - from).norm() / 2, 1e-12);
  EXPECT_LE((c.Pos(drum) - (from + to) / 2).norm(), 1e-12);
  // (MuJoCo points a fromto geom's z from `to` to `from`; a cylinder is the same either way.)
  EXPECT_NEAR(std::abs(c.Rot(drum).col(2).dot((to - from).normalized())), 1.0, 1e-12);
  const int ball = c.Geom("ball");
  ASSERT_GE(ball, 0);
  EXPECT_EQ(c.Type(ball), mjGEOM_SPHERE);
  EXPECT_EQ(c.Size(ball)[0], 0.08);
  EXPECT_LE((c.Pos(ball) - Eigen::Vector3d(-0.3, 0.4, 0.5)).norm(), 1e-15);
  // Each added line is its own; the rest of the file is as it was.
  std::string after = testing::ReadFile(scene_);
  for (const std::string line :
       {"    <geom name=\"crate\" class=\"obstacle\" type=\"box\" pos=\"0.5 -0.1 0.2\" "
        "size=\"0.1 0.2 0.05\" quat=\"",
        "    <geom name=\"drum\" class=\"obstacle\" type=\"cylinder\" fromto=\"0.4 0.3 0 0.4 0.5 "
        "0.6\" size=\"0.04\"/>\n",
        "    <geom name=\"ball\" class=\"obstacle\" type=\"sphere\" pos=\"-0.3 0.4 0.5\" "
        "size=\"0.08\"/>\n"}) {
    const std::size_t at = after.find(line);
    ASSERT_NE(at, std::string::npos) << line;
    after.erase(at, after.find('\n', at) + 1 - at);
  }
  EXPECT_EQ(after, before_);
}

TEST_F(SceneTypes, ListShowsEachTypeAndJsonRoundTrips) {
  const nlohmann::json listed = ListedObstacles(scene_);
  ASSERT_EQ(listed.size(), 12u);  // the seed's nine capsules and three
  EXPECT_EQ(listed[0]["type"], "capsule");
  EXPECT_EQ(listed[0]["radius"].get<double>(), 0.5);  // the fields capsules always had
  EXPECT_EQ(listed[9]["name"], "crate");
  EXPECT_EQ(listed[9]["type"], "box");
  EXPECT_EQ(listed[9]["size"], nlohmann::json({0.1, 0.2, 0.05}));
  EXPECT_EQ(listed[9]["pos"], nlohmann::json({0.5, -0.1, 0.2}));
  const Eigen::Vector4d q = QuatFromEuler({DegToRad(30), DegToRad(-20), DegToRad(50)});
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(listed[9]["quat"][i].get<double>(), q[i], 1e-15);
  EXPECT_EQ(listed[10]["type"], "cylinder");
  EXPECT_EQ(listed[10]["to"], nlohmann::json({0.4, 0.5, 0.6}));
  EXPECT_EQ(listed[11]["type"], "sphere");
  EXPECT_EQ(listed[11]["radius"].get<double>(), 0.08);
  EXPECT_FALSE(listed[11].contains("from"));
  // The table: each with its type, the box's orientation in the terms it was given.
  auto r = RunCli({"scene", "list", scene_});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("12 obstacles"));
  EXPECT_THAT(r.out, HasSubstr("crate            box         0.5000   -0.1000    0.2000  half "
                               "0.1000 0.2000 0.0500  euler 30 -20 50 deg"));
  EXPECT_THAT(r.out,
              HasSubstr("ball             sphere     -0.3000    0.4000    0.5000  r 0.0800"));
  EXPECT_THAT(r.out, HasSubstr("drum             cylinder"));
  // Export, import into a fresh scene, list: the same obstacles, number for number.
  r = RunCli({"scene", "export", scene_, "--format", "json", "--out", Path("all.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string fresh = Path("fresh.xml");
  r = RunCli({"scene", "new", "--robot", SourcePath("mjcf/ur5.xml"), "--out", fresh});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(ListedObstacles(fresh).size(), 0u);
  r = RunCli({"scene", "import", fresh, Path("all.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ListedObstacles(fresh), listed);
  // And once more: what urplan wrote reads back as the same text.
  r = RunCli({"scene", "export", fresh, "--format", "json"});
  EXPECT_EQ(r.out, testing::ReadFile(Path("all.json")));
  // Hand-written typed objects: a box by euler_deg, a capsule without "type".
  const std::string hand = dir_.Write(
      "hand.json",
      R"({"obstacles": [{"name": "b2", "type": "box", "pos": [1, 0, 0], "size": [0.1, 0.1, 0.1],
           "euler_deg": [30, -20, 50]}, {"name": "c2", "from": [0, 0, 0], "to": [0, 0, 1],
           "radius": 0.1}, {"type": "sphere", "pos": [0, 1, 0], "radius": 0.2}]})");
  r = RunCli({"scene", "import", fresh, hand, "--replace"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json back = ListedObstacles(fresh);
  ASSERT_EQ(back.size(), 3u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(back[0]["quat"][i].get<double>(), q[i], 1e-15);
  EXPECT_EQ(back[1]["type"], "capsule");
  EXPECT_EQ(back[2]["type"], "sphere");
  EXPECT_EQ(back[2]["name"], "obs_1");
}

TEST_F(SceneTypes, MoveAndRemoveEachType) {
  auto r = RunCli({"scene", "move", scene_, "crate", "--pos", "0.6,0,0.25", "--euler", "0,0,90"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli({"scene", "move", scene_, "ball", "--radius", "0.1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli({"scene", "move", scene_, "drum", "--from", "0,0,0", "--to", "0,0,0.4"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    const Compiled c(scene_);
    const int box = c.Geom("crate");
    EXPECT_LE((c.Pos(box) - Eigen::Vector3d(0.6, 0, 0.25)).norm(), 1e-15);
    EXPECT_LE((c.Size(box) - Eigen::Vector3d(0.1, 0.2, 0.05)).norm(), 1e-15) << "size kept";
    EXPECT_LE((c.Rot(box) - AxisRotation(2, 90)).cwiseAbs().maxCoeff(), 1e-12);
    const int ball = c.Geom("ball");
    EXPECT_EQ(c.Size(ball)[0], 0.1);
    EXPECT_LE((c.Pos(ball) - Eigen::Vector3d(-0.3, 0.4, 0.5)).norm(), 1e-15) << "centre kept";
    const int drum = c.Geom("drum");
    EXPECT_NEAR(c.Size(drum)[0], 0.04, 1e-15) << "radius kept";
    EXPECT_NEAR(c.Size(drum)[1], 0.2, 1e-15);
    EXPECT_LE((c.Pos(drum) - Eigen::Vector3d(0, 0, 0.2)).norm(), 1e-15);
  }
  r = RunCli({"scene", "move", scene_, "crate", "--size", "0.3,0.3,0.3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    const Compiled c(scene_);
    EXPECT_LE((c.Rot(c.Geom("crate")) - AxisRotation(2, 90)).cwiseAbs().maxCoeff(), 1e-12)
        << "orientation kept";
    EXPECT_EQ(c.Size(c.Geom("crate")), Eigen::Vector3d(0.3, 0.3, 0.3));
  }
  for (const char* name : {"crate", "drum", "ball"}) {
    r = RunCli({"scene", "remove", scene_, name});
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
  }
  EXPECT_EQ(testing::ReadFile(scene_), before_) << "removing what was added restores the file";
}

TEST_F(SceneTypes, InflateGrowsEachTypeToHoldItsOffset) {
  auto r = RunCli({"scene", "inflate", scene_, "--margin", "0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const SceneFile file(scene_);
  std::map<std::string, Obstacle> by_name;
  for (const Obstacle& o : file.obstacles()) by_name[o.name] = o;
  EXPECT_EQ(by_name["obs_post"].radius, 0.08);
  EXPECT_EQ(by_name["crate"].size, Eigen::Vector3d(0.11, 0.21, 0.06));
  EXPECT_EQ(by_name["ball"].radius, 0.09);
  const Obstacle& drum = by_name["drum"];
  EXPECT_EQ(drum.radius, 0.05);
  const Eigen::Vector3d from(0.4, 0.3, 0), to(0.4, 0.5, 0.6), axis = (to - from).normalized();
  EXPECT_LE((drum.from - (from - 0.01 * axis)).norm(), 1e-15);
  EXPECT_LE((drum.to - (to + 0.01 * axis)).norm(), 1e-15);
  EXPECT_NEAR((drum.to - drum.from).norm(), (to - from).norm() + 0.02, 1e-15);
}

TEST_F(SceneTypes, CsvHoldsCapsulesOnly) {
  const std::string csv = Path("obs.csv");
  auto r = RunCli({"scene", "export", scene_, "--format", "csv", "--out", csv});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("the N x 7 CSV holds capsules only, and these obstacles are not "
                               "capsules: crate (box), drum (cylinder), ball (sphere); use "
                               "--format json, or --capsules-only to leave them out"));
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(std::filesystem::exists(csv));
  r = RunCli({"scene", "export", scene_, "--capsules-only"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("left out (not capsules): crate (box), drum (cylinder), ball "
                               "(sphere)"));
  EXPECT_EQ(ReadObstacles(dir_.Write("capsules.csv", r.out)).size(), 9u);
  // --no-names: the bare matrix, exactly.
  const std::string two = Path("two.xml");
  r = RunCli(
      {"scene", "new", "--robot", SourcePath("mjcf/ur5.xml"), "--out", two, "--obstacles",
       dir_.Write("two.csv", "0.1,0.2,0.3,0.4,0.5,0.6,0.05\n-1e-3,0,0,0.7,-0.25,0.5,0.125\n")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli({"scene", "export", two, "--no-names"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "0.1,0.2,0.3,0.4,0.5,0.6,0.05\n-0.001,0,0,0.7,-0.25,0.5,0.125\n");
  r = RunCli({"scene", "export", two});
  EXPECT_EQ(r.out,
            "name,x1,y1,z1,x2,y2,z2,r\nobs_1,0.1,0.2,0.3,0.4,0.5,0.6,0.05\n"
            "obs_2,-0.001,0,0,0.7,-0.25,0.5,0.125\n");
  r = RunCli({"scene", "export", two, "--format", "json", "--no-names"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--no-names applies to --format csv only"));
}

TEST_F(SceneTypes, BadInputIsRefusedAndTheFileIsUntouched) {
  const std::string before = testing::ReadFile(scene_);
  const std::string radius_box = dir_.Write(
      "rb.json", R"([{"type": "box", "pos": [0, 0, 0], "size": [1, 1, 1], "radius": 1}])");
  const std::string cone = dir_.Write("cone.json", R"([{"type": "cone", "pos": [0, 0, 0]}])");
  const std::string flat = dir_.Write(
      "flat.json", R"({"obstacles": [{"type": "box", "pos": [0, 0, 0], "size": [1, 0, 1]}]})");
  const std::string no_pos = dir_.Write("np.json", R"([{"type": "sphere", "radius": 1}])");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"scene", "add-box", scene_, "--pos", "0,0,0", "--size", "0.1,-0.2,0.1"},
       "obstacle 'obs_1': the half extents must be > 0 m (got 0.1 -0.2 0.1)"},
      {{"scene", "add-box", scene_, "--pos", "0,0,0", "--size", "0.1,nan,0.1"},
       "--size: value 2 is not a finite number"},
      {{"scene", "add-box", scene_, "--pos", "0,0,0", "--size", "0.1,0.1"},
       "--size has 2 values; expected X,Y,Z"},
      {{"scene", "add-box", scene_, "--pos", "0,0,0", "--size", "0.1,0.1,0.1", "--euler", "0,90"},
       "--euler has 2 values"},
      {{"scene", "add-box", scene_, "--pos", "0,0,0", "--size", "0.1,0.1,0.1", "--name", "floor"},
       "a geom named 'floor' already exists"},
      {{"scene", "add-sphere", scene_, "--pos", "0,0,0", "--radius", "nan", "--name", "s"},
       "--radius: 'nan' is not a finite number"},
      {{"scene", "add-sphere", scene_, "--pos", "0,0,0", "--radius", "-1"},
       "the radius must be > 0 m (got -1)"},
      {{"scene", "add-cylinder", scene_, "--from", "0,0,1", "--to", "0,0,1", "--radius", "0.1"},
       "from and to are the same point (use a sphere, not a cylinder)"},
      {{"scene", "add-cylinder", scene_, "--from", "0,0,1", "--to", "0,0,2", "--radius", "0"},
       "the radius must be > 0 m"},
      {{"scene", "move", scene_, "crate", "--from", "0,0,0", "--to", "0,0,1"},
       "obstacle 'crate' is a box: --from does not apply to it (move it with --pos, --size, "
       "--euler)"},
      {{"scene", "move", scene_, "ball", "--size", "1,1,1"},
       "obstacle 'ball' is a sphere: --size does not apply to it (move it with --pos, --radius)"},
      {{"scene", "move", scene_, "obs_post", "--pos", "0,0,0"},
       "obstacle 'obs_post' is a capsule: --pos does not apply to it (move it with --from and --to "
       "[--radius])"},
      {{"scene", "move", scene_, "drum", "--radius", "0.2"},
       "obstacle 'drum' is a cylinder: move it with --from and --to [--radius]"},
      {{"scene", "move", scene_, "crate"}, "obstacle 'crate' is a box: move it with --pos"},
      {{"scene", "move", scene_, "crate", "--size", "0,1,1"}, "the half extents must be > 0 m"},
      {{"scene", "move", scene_, "ball", "--radius", "nan"},
       "--radius: 'nan' is not a finite number"},
      {{"scene", "move", scene_, "crate", "--euler", "0,0,inf"},
       "--euler: value 3 is not a finite number"},
      {{"scene", "move", scene_, "nope", "--pos", "0,0,0"}, "no obstacle named 'nope'"},
      {{"scene", "remove", scene_, "nope"}, "no obstacle named 'nope'"},
      {{"scene", "import", scene_, radius_box}, "rb.json: [0]: a box has no \"radius\""},
      {{"scene", "import", scene_, cone}, "cone.json: [0].type must be \"capsule\", \"box\""},
      {{"scene", "import", scene_, flat}, "flat.json: [0]: the half extents must be > 0 m"},
      {{"scene", "import", scene_, no_pos}, "np.json: [0]: a sphere needs \"pos\""},
  };
  for (const auto& [args, message] : cases) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << args[1] << " " << message << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(message)) << args[1];
    EXPECT_EQ(r.out, "");
  }
  EXPECT_EQ(testing::ReadFile(scene_), before);
}

}  // namespace
}  // namespace urplan
