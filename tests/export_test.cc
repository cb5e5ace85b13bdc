// urplan export, verify of a program and send, end to end: what is written is what was verified,
// what cannot be verified is not written, and an edited program is not sent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/scene/scene.h"
#include "src/io/trajectory_file.h"
#include "src/io/urscript.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

const std::string kSeedScene = SourcePath("mjcf/scenes/seed_workspace.xml");
const std::string kSeedProblem = SourcePath("mjcf/problems/seed.json");

class Export : public ::testing::Test {
 protected:
  void SetUp() override {
    trajectory_ = (dir_.path() / "t.json").string();
    const auto r = RunCli({"plan", "--problem", kSeedProblem, "--seed", "3", "--out", trajectory_});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::string Out(const std::string& name) const { return (dir_.path() / name).string(); }

  testing::TempDir dir_;
  std::string trajectory_;
};

TEST_F(Export, WritesTheVerifiedProgramThatReadsBackAsTheTrajectory) {
  const std::string out = Out("p.script");
  const auto r = RunCli(
      {"export", "--scene", kSeedScene, trajectory_, "--out", out, "--problem", kSeedProblem});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["verified"].get<bool>());
  const std::string text = testing::ReadFile(out);
  EXPECT_EQ(text.rfind("def urplan_program():\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("# scene: seed_workspace.xml\n"));
  EXPECT_THAT(text, HasSubstr("# scene_sha256: " + doc["scene_sha256"].get<std::string>()));
  EXPECT_THAT(text, HasSubstr("# planner: rrt-connect, seed 3\n"));
  EXPECT_THAT(text, HasSubstr("# min_clearance: "));
  EXPECT_THAT(text, HasSubstr("# movej: a=1 v=1 t=0 r=0; duration "));

  // Export -> parse: the trajectory's waypoints start -> goal, then back, bit for bit.
  const auto scene = Scene::Load(kSeedScene);
  const Path path = LoadTrajectory(trajectory_, *scene);
  const UrProgram program = LoadUrScript(out);
  const ScriptMotion motion = MotionOf(program, out);
  ASSERT_EQ(motion.path.size(), 2 * path.size() - 1);
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_EQ(motion.path[i], path[i]);
    EXPECT_EQ(motion.path[motion.path.size() - 1 - i], path[i]);
  }
  for (const MoveParameters& m : motion.moves) {
    EXPECT_EQ(m.a, 1.0);
    EXPECT_EQ(m.v, 1.0);
    EXPECT_EQ(m.t, 0.0);
    EXPECT_EQ(m.r, 0.0);
  }
  ASSERT_EQ(program.steps.size(), 2 * path.size() + 1);
  EXPECT_EQ(program.steps[path.size()].kind, ScriptStep::Kind::kSleep);
  EXPECT_EQ(program.steps[path.size()].seconds, 2.0);
  EXPECT_EQ(program.steps.back().kind, ScriptStep::Kind::kSleep);

  // verify reads the program and verifies the motion it encodes.
  const auto v = RunCli({"verify", "--scene", kSeedScene, out, "--problem", kSeedProblem});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const auto report = nlohmann::json::parse(v.out);
  EXPECT_EQ(report["program"]["stamp"], "valid");
  EXPECT_EQ(report["program"]["scene_sha256_matches"], true);
  EXPECT_EQ(report["min_clearance"].get<double>(), doc["min_clearance"].get<double>());
  EXPECT_EQ(report["segments"].get<int>(), static_cast<int>(2 * path.size() - 2));
  EXPECT_NEAR(report["duration_s"].get<double>(), doc["duration_s"].get<double>(), 1e-12);
}

TEST_F(Export, OptionsOneWayBareSleepAndParameters) {
  const std::string one = Out("one.script"), bare = Out("bare.script");
  auto r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", one, "--one-way",
                   "--sleep", "0.5", "--a", "0.8", "--v", "0.6", "--name", "pick_1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const UrProgram p = LoadUrScript(one);
  EXPECT_EQ(p.name, "pick_1");
  EXPECT_EQ(p.steps.back().kind, ScriptStep::Kind::kSleep);
  EXPECT_EQ(p.steps.back().seconds, 0.5);
  EXPECT_EQ(p.steps[0].move.a, 0.8);
  EXPECT_EQ(p.steps[0].move.v, 0.6);
  EXPECT_EQ(MotionOf(p, one).path.size(), p.steps.size() - 1);  // no return trip

  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", bare, "--bare"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = testing::ReadFile(bare);
  EXPECT_EQ(text.rfind("movej([", 0), 0u) << "the report's format starts with a movej";
  EXPECT_EQ(text.find('#'), std::string::npos);
  EXPECT_EQ(text.find("def "), std::string::npos);
  EXPECT_THAT(text, HasSubstr("], a=1, v=1, t=0, r=0)\nsleep(2.0)\nmovej(["));
  EXPECT_EQ(text.substr(text.size() - 11), "sleep(2.0)\n");
  // A bare program carries no stamp: send refuses it.
  r = RunCli({"send", bare, "--host", "127.0.0.1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not a def ... end program"));
}

TEST_F(Export, RefusesWhatItCannotVerifyAndWritesNothing) {
  const std::string straight = dir_.Write(
      "straight.json",
      R"({"format": "urplan-trajectory", "version": 1, "points": [)"
      R"({"positions": [-2.6179938779914944, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802, -1.5707963267948966, 0]},)"
      R"({"positions": [-4.7996554429844061, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802, -1.5707963267948966, 0]}]})");
  const std::string out = Out("never.script");
  auto r = RunCli({"export", "--scene", kSeedScene, straight, "--out", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("obs_post"));
  EXPECT_THAT(r.err, HasSubstr("not verified; nothing written"));
  // More clearance than the path has, a speed above the limit, a blend too large: refused.
  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out, "--clearance", "0.05"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("required"));
  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out, "--a", "20"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("above the limit"));
  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out, "--r", "1.5"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("r = 0"));
  r = RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out, "--name", "9lives"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--name '9lives'"));
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
    EXPECT_EQ(entry.path().extension(), ".json") << "left behind: " << entry.path();
  }
}

TEST_F(Export, BlendsAreExportedOnlyWhenCertified) {
  const std::string out = Out("blend.script");
  const auto r =
      RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out, "--r", "0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  const ScriptMotion m = MotionOf(LoadUrScript(out), out);
  int blended = 0;
  for (double b : m.blend) blended += b > 0;
  EXPECT_EQ(doc["blends_certified"].get<int>(), blended);
  EXPECT_EQ(m.blend.front(), 0.0);  // stops at the start, the goal and back at the start
  EXPECT_EQ(m.blend[(m.path.size() - 1) / 2], 0.0);
  EXPECT_EQ(m.blend.back(), 0.0);
}

// A loopback TCP listener standing in for the controller's secondary interface.
class Listener {
 public:
  Listener() {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    EXPECT_EQ(bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    EXPECT_EQ(listen(fd_, 1), 0);
    socklen_t len = sizeof addr;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
  }
  ~Listener() { close(fd_); }
  int port() const { return port_; }
  // Accepts one connection and returns every byte received until the peer closes.
  std::future<std::string> Receive() {
    return std::async(std::launch::async, [fd = fd_] {
      const int c = accept(fd, nullptr, nullptr);
      std::string bytes;
      char buf[4096];
      ssize_t n;
      while ((n = read(c, buf, sizeof buf)) > 0) bytes.append(buf, n);
      close(c);
      return bytes;
    });
  }

 private:
  int fd_ = -1;
  int port_ = 0;
};

TEST_F(Export, SendDeliversTheExactBytesAndRefusesAnEditedProgram) {
  const std::string out = Out("p.script");
  ASSERT_EQ(RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out}).exit_code, 0);
  const std::string text = testing::ReadFile(out);
  {
    Listener controller;
    auto received = controller.Receive();
    const auto r = RunCli({"send", out, "--host", "127.0.0.1", "--port",
                           std::to_string(controller.port()), "--scene", kSeedScene});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(received.get(), text);
    EXPECT_EQ(nlohmann::json::parse(r.out)["bytes"].get<std::size_t>(), text.size());
  }
  // One joint value changed by hand: the stamp no longer matches, nothing is sent.
  std::string edited = text;
  const std::size_t at = edited.find("movej([") + 7;
  ASSERT_EQ(edited.substr(at, 6), "-2.617");
  edited[at + 5] = '8';
  const std::string tampered = dir_.Write("tampered.script", edited);
  {
    Listener controller;
    const auto r = RunCli({"send", tampered, "--host", "127.0.0.1", "--port",
                           std::to_string(controller.port()), "--timeout", "1"});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_THAT(r.err, HasSubstr("stamp does not match"));
    EXPECT_THAT(r.err, HasSubstr("nothing sent"));
  }
  // Another scene than the one the program was verified in.
  const auto other =
      RunCli({"send", out, "--host", "127.0.0.1", "--scene", SourcePath("mjcf/scenes/shelf.xml")});
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_THAT(other.err, HasSubstr("the scene changed"));
}

TEST_F(Export, SendSaysWhenTheControllerCannotBeReached) {
  const std::string out = Out("p.script");
  ASSERT_EQ(RunCli({"export", "--scene", kSeedScene, trajectory_, "--out", out}).exit_code, 0);
  int port;
  {
    Listener closed;  // a port that was free a moment ago, now with nobody listening
    port = closed.port();
  }
  auto r = RunCli({"send", out, "--host", "127.0.0.1", "--port", std::to_string(port)});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("cannot connect to 127.0.0.1:" + std::to_string(port)));
  r = RunCli({"send", out, "--host", "no-such-host.invalid"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("cannot resolve host 'no-such-host.invalid'"));
}

}  // namespace
}  // namespace urplan
