// Issue 35: an exported program is bound to every file of its scene (the model identity), not its
// top file alone: send --scene refuses a scene whose included file changed, naming the file, and
// a program stamped by an older urplan with the top file's SHA-256.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "src/io/script_stamp.h"
#include "src/model/scene.h"
#include "src/platform/sha256.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;

class IdentityStamp : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.Write("ur5/ur5_common.xml", testing::ReadSource("mjcf/ur5/ur5_common.xml"));
    dir_.Write("ur5/ur5_arm.xml", testing::ReadSource("mjcf/ur5/ur5_arm.xml"));
    std::string xml = testing::ReadSource("mjcf/scenes/seed_workspace.xml");
    // One more obstacle, in a file of its own.
    xml.replace(xml.rfind("</mujoco>"), 9, "  <include file=\"wall.xml\"/>\n</mujoco>");
    scene_ = dir_.Write("scenes/seed_workspace.xml", xml);
    Wall(-0.9);
    dir_.Write("problems/seed.json", testing::ReadSource("mjcf/problems/seed.json"));
    trajectory_ = (dir_.path() / "t.json").string();
    program_ = (dir_.path() / "p.script").string();
    const auto plan = RunCli({"plan", "--problem", (dir_.path() / "problems/seed.json").string(),
                              "--seed", "3", "--out", trajectory_});
    ASSERT_EQ(plan.exit_code, 0) << plan.err;
    const auto exported = RunCli({"export", "--scene", scene_, trajectory_, "--out", program_});
    ASSERT_EQ(exported.exit_code, 0) << exported.err;
  }
  // A wall behind the robot, out of the way, at x.
  void Wall(double x) const {
    dir_.Write("scenes/wall.xml", "<mujoco><worldbody><geom name=\"wall\" type=\"box\" pos=\"" +
                                      std::to_string(x) +
                                      " 0 0.5\" size=\"0.01 0.3 0.3\"/></worldbody></mujoco>");
  }
  testing::CliResult Send(const std::string& program) const {
    return RunCli({"send", program, "--host", "127.0.0.1", "--port", "9", "--timeout", "1",
                   "--scene", scene_});
  }

  testing::TempDir dir_;
  std::string scene_, trajectory_, program_;
};

TEST_F(IdentityStamp, TheProgramRecordsEveryFileOfItsScene) {
  const std::string text = testing::ReadFile(program_);
  const StampCheck stamp = CheckStamp(text);
  EXPECT_EQ(stamp.status, StampCheck::Status::kValid);
  const auto scene = Scene::Load(scene_);
  EXPECT_EQ(stamp.scene.sha256, scene->identity().sha256);
  ASSERT_EQ(stamp.scene.files.size(), scene->identity().files.size());
  EXPECT_THAT(text, HasSubstr(" include wall.xml\n"));
  EXPECT_THAT(text, HasSubstr(" include ../ur5/ur5_arm.xml\n"));
  EXPECT_EQ(SceneMismatch(stamp, scene->identity(), scene_), "");
  // verify's report names the identity and each file.
  const auto r = RunCli({"verify", "--scene", scene_, program_});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["scene"]["identity"], scene->identity().sha256);
  EXPECT_EQ(doc["scene"]["files"].size(), scene->identity().files.size());
  EXPECT_EQ(doc["program"]["scene_identity_matches"], true);
}

TEST_F(IdentityStamp, SendRefusesASceneWhoseIncludedFileChangedNamingIt) {
  // The top file is the same byte for byte; the wall in its include moved.
  Wall(-0.95);
  const auto sent = Send(program_);
  EXPECT_EQ(sent.exit_code, 1);
  EXPECT_THAT(sent.err, HasSubstr("verified in another scene"));
  EXPECT_THAT(sent.err, HasSubstr("include 'wall.xml' differs"));
  EXPECT_THAT(sent.err, HasSubstr("nothing sent"));
  const auto verified = RunCli({"verify", "--scene", scene_, program_});
  const auto doc = nlohmann::json::parse(verified.out);
  EXPECT_EQ(doc["program"]["scene_identity_matches"], false);
  // Moved back, the identity is the exported one again (the refusal was the wall's).
  Wall(-0.9);
  EXPECT_THAT(Send(program_).err, ::testing::Not(HasSubstr("another scene")));
}

TEST_F(IdentityStamp, AProgramStampedWithTheTopFileAloneIsRefusedSayingToExportAgain) {
  // The program as an older urplan stamped it: the top file's SHA-256, a valid stamp.
  std::string text = testing::ReadFile(program_);
  std::string old;
  std::size_t begin = 0;
  bool replaced = false;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin) + 1;
    const std::string line = text.substr(begin, end - begin);
    if (line.find("# urplan-stamp: ") != std::string::npos ||
        line.find("# scene_file: ") != std::string::npos) {
    } else if (line.find("# scene_identity: ") != std::string::npos) {
      old += line.substr(0, line.find('#')) + "# scene_sha256: " + Sha256OfFile(scene_) + "\n";
      replaced = true;
    } else {
      old += line;
    }
    begin = end;
  }
  ASSERT_TRUE(replaced);
  const std::string stale =
      dir_.Write("stale.script", InsertStamp(old, "# the TCP of the controller"));
  ASSERT_EQ(CheckStamp(testing::ReadFile(stale)).status, StampCheck::Status::kValid);
  const auto sent = Send(stale);
  EXPECT_EQ(sent.exit_code, 1);
  EXPECT_THAT(sent.err, HasSubstr("covers the scene's top file only"));
  EXPECT_THAT(sent.err, HasSubstr("export it again"));
}

}  // namespace
}  // namespace urplan
