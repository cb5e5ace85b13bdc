// urplan send and urplan status against a fake controller on 127.0.0.1: an RTDE server (its own
// encoding of the protocol, not urplan's) and a secondary-interface listener. The program is sent
// byte for byte when the arm is at its start and nothing reaches the secondary interface
// otherwise; every fault of the RTDE session is exit 1 with a message.
#include "src/app/send.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <thread>

#include "src/io/rtde.h"
#include "src/io/urscript.h"
#include "src/platform/socket.h"
#include "tests/fake_controller.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::RunCli;
using testing::SourcePath;

const std::string kSeedScene = SourcePath("mjcf/scenes/seed_workspace.xml");
const std::string kSeedProblem = SourcePath("mjcf/problems/seed.json");

// Bytes as the controller encodes them (tests/fake_controller.h: independent of src/io/rtde).
using testing::Be;
using testing::BeDouble;
std::string TextMessage(const std::string& text) {
  std::string p;
  p.push_back(static_cast<char>(text.size()));
  p += text;
  const std::string source = "fake controller";
  p.push_back(static_cast<char>(source.size()));
  p += source;
  p.push_back(1);  // level
  return testing::RtdePackage('M', p);
}

struct FakeOptions {
  JointVector q = JointVector::Zero();
  std::array<double, 6> tcp{0.1, -0.2, 0.3, 0.0, 3.14, 0.0};
  bool accept_version = true;
  bool only_version_1 = false;     // refuses 2, accepts 1 (no recipe ids, no frequency)
  bool data_before_start = false;  // a data package before the reply to start
  bool text_messages = false;      // an M before every reply and between data packages
  // The reply to the output setup; the default answers the outputs urplan asks for.
  std::string types = "VECTOR6D,VECTOR6D,UINT32,INT32,INT32";
  std::uint32_t runtime_state = 1;
  std::int32_t robot_mode = 7, safety_mode = 1;
  enum class Fault { kNone, kTruncatedData, kSilentAfterStart, kCloseAfterVersion, kBadSize };
  Fault fault = Fault::kNone;
};

// One RTDE session, served on a thread: it answers V, v, O, S (then streams U packages), P.
class FakeRtde {
 public:
  explicit FakeRtde(FakeOptions o) : o_(std::move(o)) {
    done_ = std::async(std::launch::async, [this] { return Serve(); });
  }
  ~FakeRtde() { Finish(); }
  int port() const { return listener_.port(); }
  // The request types the client sent, in order, and the output setup's payload.
  std::string Finish() {
    if (done_.valid()) requests_ = done_.get();
    return requests_;
  }
  const std::string& setup() const { return setup_; }

 private:
  std::string Serve() {
    std::string requests;
    const int c = testing::AcceptWithin(listener_.fd(), 20000);
    if (c < 0) return "<no connection>";
    auto send = [&](const std::string& bytes) {
      if (::send(c, bytes.data(), bytes.size(), MSG_NOSIGNAL) < 0) return;
    };
    auto message = [&](const std::string& text) {
      if (o_.text_messages) send(TextMessage(text));
    };
    std::string in;
    char buf[4096];
    while (true) {
      // A whole request from the client.
      while (in.size() < 3 ||
             in.size() < static_cast<std::size_t>((static_cast<unsigned char>(in[0]) << 8) |
                                                  static_cast<unsigned char>(in[1]))) {
        const ssize_t n = read(c, buf, sizeof buf);
        if (n <= 0) {
          close(c);
          return requests;
        }
        in.append(buf, static_cast<std::size_t>(n));
      }
      const std::size_t size =
          (static_cast<unsigned char>(in[0]) << 8) | static_cast<unsigned char>(in[1]);
      const char type = in[2];
      const std::string payload = in.substr(3, size - 3);
      in.erase(0, size);
      requests.push_back(type);
      message(std::string("before the reply to ") + type);
      if (type == 'V') {
        if (o_.fault == FakeOptions::Fault::kBadSize) {
          send(std::string("\x00\x01V", 3));
          continue;
        }
        const bool v2 = payload == std::string("\x00\x02", 2);
        const bool v1 = payload == std::string("\x00\x01", 2);
        version_ = v2 ? 2 : 1;
        const bool accept = o_.accept_version && (o_.only_version_1 ? v1 : v2);
        send(testing::RtdePackage('V', std::string(1, accept ? 1 : 0)));
        if (o_.fault == FakeOptions::Fault::kCloseAfterVersion) {
          close(c);
          return requests;
        }
      } else if (type == 'v') {
        std::string p;
        for (std::uint32_t x : {5u, 11u, 3u, 1234u}) Be(&p, x, 4);
        send(testing::RtdePackage('v', p));
      } else if (type == 'O') {
        setup_ = payload;
        send(testing::RtdePackage('O',
                                  (version_ == 2 ? std::string(1, 1) : std::string()) + o_.types));
      } else if (type == 'S') {
        std::string u = version_ == 2 ? std::string(1, 1) : std::string();
        for (int i = 0; i < 6; ++i) BeDouble(&u, o_.q[i]);
        for (double x : o_.tcp) BeDouble(&u, x);
        Be(&u, o_.runtime_state, 4);
        Be(&u, static_cast<std::uint32_t>(o_.robot_mode), 4);
        Be(&u, static_cast<std::uint32_t>(o_.safety_mode), 4);
        if (o_.data_before_start) send(testing::RtdePackage('U', u));
        send(testing::RtdePackage('S', std::string(1, 1)));
        if (o_.fault == FakeOptions::Fault::kSilentAfterStart) continue;
        u = version_ == 2 ? std::string(1, 1) : std::string();
        for (int i = 0; i < 6; ++i) BeDouble(&u, o_.q[i]);
        for (double x : o_.tcp) BeDouble(&u, x);
        Be(&u, o_.runtime_state, 4);
        Be(&u, static_cast<std::uint32_t>(o_.robot_mode), 4);
        Be(&u, static_cast<std::uint32_t>(o_.safety_mode), 4);
        if (o_.fault == FakeOptions::Fault::kTruncatedData) {
          const std::string whole = testing::RtdePackage('U', u);
          send(whole.substr(0, whole.size() / 2));
          shutdown(c, SHUT_WR);
          continue;
        }
        for (int k = 0; k < 3; ++k) {
          send(testing::RtdePackage('U', u));
          message("between data packages");
        }
      } else if (type == 'P') {
        send(testing::RtdePackage('P', std::string(1, 1)));
      }
    }
  }

  FakeOptions o_;
  testing::LoopbackListener listener_;
  std::future<std::string> done_;
  std::string requests_, setup_;
  int version_ = 2;
};

class Send : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string t = (dir_.path() / "t.json").string();
    auto r = RunCli({"plan", "--problem", kSeedProblem, "--seed", "3", "--out", t});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    program_ = (dir_.path() / "p.script").string();
    r = RunCli({"export", "--scene", kSeedScene, t, "--out", program_});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    text_ = testing::ReadFile(program_);
    start_ = MotionOf(ParseUrScript(text_, program_), program_).path.front();
  }
  // send against a fake RTDE server with `o` and a secondary listener; what reached the listener
  // (nullopt: no connection). send has finished writing and closed when RunCli returns, and the
  // bytes wait in the listener's queue, so they are taken afterwards.
  testing::CliResult SendTo(FakeOptions o, std::optional<std::string>* received,
                            std::vector<std::string> extra = {}, std::string* requests = nullptr) {
    FakeRtde rtde(std::move(o));
    testing::LoopbackListener secondary;
    // The fake serves one RTDE session (the pose check): these tests do not follow the run
    // (tests/send_follow_test.cc does, against a fake that plays the program).
    std::vector<std::string> args = {"send",        program_,
                                     "--host",      "127.0.0.1",
                                     "--port",      std::to_string(secondary.port()),
                                     "--rtde-port", std::to_string(rtde.port()),
                                     "--no-wait"};
    args.insert(args.end(), extra.begin(), extra.end());
    const testing::CliResult r = RunCli(args);
    *received = secondary.Receive(0).get();
    const std::string req = rtde.Finish();
    if (requests) *requests = req;
    return r;
  }

  testing::TempDir dir_;
  std::string program_, text_;
  JointVector start_;
};

TEST_F(Send, APausedProgramIsReplacedOnlyWithReplace) {
  FakeOptions o;
  o.q = start_;
  o.runtime_state = 4;  // paused
  std::optional<std::string> received;
  const auto r = SendTo(o, &received, {"--replace"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("a program was paused on the controller: replaced (--replace)"));
  ASSERT_TRUE(received.has_value());
  EXPECT_EQ(*received, text_);
}

// A host in brackets, "[::1]", is the IPv6 address inside them (as URLs write it).
TEST(Socket, ABracketedIpv6HostConnects) {
  const int server = socket(AF_INET6, SOCK_STREAM, 0);
  ASSERT_GE(server, 0);
  sockaddr_in6 at{};
  at.sin6_family = AF_INET6;
  at.sin6_addr = in6addr_loopback;
  if (bind(server, reinterpret_cast<sockaddr*>(&at), sizeof at) != 0 || listen(server, 1) != 0) {
    close(server);
    GTEST_SKIP() << "this machine has no IPv6 loopback (::1) to listen on";
  }
  socklen_t length = sizeof at;
  ASSERT_EQ(getsockname(server, reinterpret_cast<sockaddr*>(&at), &length), 0);
  const int port = ntohs(at.sin6_port);
  for (const std::string host : {"[::1]", "::1"}) {
    TcpConnection conn(host, port, DeadlineIn(5));
    conn.SendAll("x", DeadlineIn(5));
    const int accepted = accept(server, nullptr, nullptr);
    ASSERT_GE(accepted, 0) << host;
    char c = 0;
    EXPECT_EQ(read(accepted, &c, 1), 1) << host;
    EXPECT_EQ(c, 'x') << host;
    close(accepted);
  }
  EXPECT_THROW(TcpConnection("[::1", port, DeadlineIn(5)), NetworkError);
  close(server);
}

TEST_F(Send, ArmAtTheStartGetsTheProgramByteForByte) {
  FakeOptions o;
  o.q = start_;
  o.q[2] += 0.009;  // within the guard's 0.01 rad
  std::optional<std::string> received;
  std::string requests;
  const auto r = SendTo(o, &received, {}, &requests);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(received.has_value());
  EXPECT_EQ(*received, text_);
  EXPECT_EQ(requests, "VvOSP");  // version, controller version, outputs, start, pause
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["bytes"].get<std::size_t>(), text_.size());
  EXPECT_DOUBLE_EQ(doc["start_guard"].get<double>(), 0.01);
  EXPECT_EQ(doc["pose_check"]["controller_version"], "5.11.3.1234");
  EXPECT_NEAR(doc["pose_check"]["max_joint_offset"].get<double>(), 0.009, 1e-12);
  for (int i = 0; i < kArmJoints; ++i) {
    EXPECT_EQ(doc["pose_check"]["actual_q"][i].get<double>(), o.q[i]);  // bit for bit
  }
}

TEST_F(Send, OneJointTwoHundredthsOffIsRefusedAndNothingIsSent) {
  FakeOptions o;
  o.q = start_;
  o.q[1] += 0.02;
  std::optional<std::string> received;
  const auto r = SendTo(o, &received);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(received.has_value()) << "something reached port 30002";
  EXPECT_THAT(r.err, HasSubstr("the arm is not at the program's start (tolerance 0.01 rad): "
                               "joint 2 (shoulder) is 0.0200 rad (1.15 deg) away"));
  EXPECT_THAT(r.err, Not(HasSubstr("joint 1")));
  EXPECT_THAT(r.err, HasSubstr("nothing sent"));
  EXPECT_EQ(r.out, "");
  // --tolerance widens it; a joint a full turn away is far, not the same angle.
  FakeOptions turned;
  turned.q = start_;
  turned.q[5] += 2 * kPi;
  const auto t = SendTo(turned, &received, {"--tolerance", "0.03"});
  EXPECT_EQ(t.exit_code, 1);
  EXPECT_THAT(t.err, HasSubstr("joint 6 (wrist 3) is 6.2832 rad"));
  const auto w = SendTo(o, &received, {"--tolerance", "0.03"});
  EXPECT_EQ(w.exit_code, 0) << w.err;
  EXPECT_EQ(received.value_or(""), text_);
}

// The decisions through the application layer (src/app/send.h), without the command line.
TEST_F(Send, TheApplicationLayerDecidesAndReturnsData) {
  FakeOptions at;
  at.q = start_;
  SendRequest request;
  request.program = program_;
  request.host = "127.0.0.1";
  request.wait = false;
  {
    FakeRtde rtde(at);
    testing::LoopbackListener secondary;
    request.port = secondary.port();
    request.rtde_port = rtde.port();
    const SendOutcome sent = SendProgram(request);
    EXPECT_TRUE(sent.sent) << sent.refusal;
    EXPECT_TRUE(sent.refusal.empty());
    EXPECT_EQ(sent.report["bytes"].get<std::size_t>(), text_.size());
    EXPECT_EQ(sent.report["pose_check"]["max_joint_offset"].get<double>(), 0.0);
    EXPECT_EQ(secondary.Receive(0).get().value_or(""), text_);
  }
  FakeOptions off = at;
  off.q[3] += 0.05;
  {
    FakeRtde rtde(off);
    testing::LoopbackListener secondary;
    request.port = secondary.port();
    request.rtde_port = rtde.port();
    const SendOutcome refused = SendProgram(request);
    EXPECT_FALSE(refused.sent);
    EXPECT_THAT(refused.refusal, HasSubstr("joint 4 (wrist 1) is 0.0500 rad"));
    EXPECT_TRUE(refused.report.is_null());
    EXPECT_FALSE(secondary.Receive(0).get().has_value());
  }
  // An edited program is refused before the arm is read.
  const std::string edited = (dir_.path() / "edited.script").string();
  std::string text = text_;
  text.replace(text.find("sleep(2.0)"), 10, "sleep(2.5)");
  { std::ofstream(edited) << text; }
  request.program = edited;
  const SendOutcome stale = SendProgram(request);
  EXPECT_FALSE(stale.sent);
  EXPECT_THAT(stale.refusal, HasSubstr("was edited after urplan export verified it"));
}

TEST_F(Send, TextMessagesInterleavedAreToleratedAndShown) {
  FakeOptions o;
  o.q = start_;
  o.text_messages = true;
  std::optional<std::string> received;
  const auto r = SendTo(o, &received);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(received.value_or(""), text_);
  EXPECT_THAT(r.err, HasSubstr("controller: [fake controller, level 1] before the reply to V"));
  EXPECT_THAT(r.err, HasSubstr("controller: [fake controller, level 1] between data packages"));
}

// As UR's own clients do: protocol version 1 where a controller refuses 2 (no recipe id, no
// frequency), and a data package that comes before the reply to start is taken, not an error.
TEST_F(Send, ProtocolOneAndADataPackageBeforeTheStartReplyAreAccepted) {
  for (const bool v1 : {false, true}) {
    FakeOptions o;
    o.q = start_;
    o.only_version_1 = v1;
    o.data_before_start = true;
    std::optional<std::string> received;
    std::string requests;
    const auto r = SendTo(o, &received, {}, &requests);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(received.value_or(""), text_);
    EXPECT_EQ(requests, v1 ? "VVvOSP" : "VvOSP");
    const auto doc = nlohmann::json::parse(r.out);
    EXPECT_EQ(doc["pose_check"]["rtde_protocol"], v1 ? 1 : 2);
  }
}

TEST_F(Send, EveryFaultOfTheSessionIsExitOneWithNothingSent) {
  struct Case {
    const char* name;
    FakeOptions o;
    std::vector<std::string> extra;
    const char* message;
  };
  std::vector<Case> cases;
  auto add = [&](const char* name, auto set, const char* message,
                 std::vector<std::string> extra = {}) {
    FakeOptions o;
    o.q = start_;
    set(o);
    cases.push_back({name, o, extra, message});
  };
  add(
      "version refused", [](FakeOptions& o) { o.accept_version = false; },
      "the controller refused RTDE protocol versions 2 and 1");
  add(
      "NOT_FOUND", [](FakeOptions& o) { o.types = "VECTOR6D,NOT_FOUND"; },
      "the controller has no output 'actual_TCP_pose' (NOT_FOUND)");
  add(
      "wrong type", [](FakeOptions& o) { o.types = "VECTOR6D,DOUBLE,UINT32,INT32,INT32"; },
      "gives output 'actual_TCP_pose' as 'DOUBLE', not VECTOR6D");
  add(
      "protective stop", [](FakeOptions& o) { o.safety_mode = 3; },
      "the robot is in protective stop (robot mode running)");
  add(
      "a program running", [](FakeOptions& o) { o.runtime_state = 2; },
      "a program is running on the controller");
  for (const int state : {3, 4, 5}) {
    // Pausing, paused, resuming: refused unless --replace.
    add(
        "a program paused", [state](FakeOptions& o) { o.runtime_state = state; },
        state == 4 ? "a program is paused on the controller, and a program sent now would replace "
                     "it; nothing sent (--replace to replace it)"
                   : "would replace it; nothing sent (--replace");
  }
  add(
      "truncated", [](FakeOptions& o) { o.fault = FakeOptions::Fault::kTruncatedData; },
      "closed the connection inside a package (truncated: 56 bytes of it arrived), waiting for "
      "a data package (U)");
  add(
      "closes early", [](FakeOptions& o) { o.fault = FakeOptions::Fault::kCloseAfterVersion; },
      "the controller closed the connection, waiting for the reply to the controller version "
      "request (v)");
  add(
      "size below the header", [](FakeOptions& o) { o.fault = FakeOptions::Fault::kBadSize; },
      "malformed package: its size field says 1 bytes");
  add(
      "non-finite joint", [](FakeOptions& o) { o.q[3] = std::nan(""); }, "not a finite number");
  add("silent", [](FakeOptions& o) { o.fault = FakeOptions::Fault::kSilentAfterStart; },
      "within 0.5 s (--timeout), waiting for a data package (U)", {"--timeout", "0.5"});
  for (const Case& c : cases) {
    std::optional<std::string> received;
    const auto r = SendTo(c.o, &received, c.extra);
    EXPECT_EQ(r.exit_code, 1) << c.name << ": " << r.err;
    EXPECT_FALSE(received.has_value()) << c.name << ": something reached port 30002";
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.name;
    EXPECT_THAT(r.err, HasSubstr("nothing sent")) << c.name;
    EXPECT_EQ(r.out, "") << c.name;
  }
  // Nobody at the RTDE port.
  int port;
  {
    testing::LoopbackListener closed;
    port = closed.port();
  }
  const auto r =
      RunCli({"send", program_, "--host", "127.0.0.1", "--rtde-port", std::to_string(port)});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("cannot connect to 127.0.0.1:" + std::to_string(port)));
}

TEST_F(Send, AProgramWithoutAGuardOrAWiderToleranceIsSaidOnStderr) {
  FakeOptions o;
  o.q = start_;
  o.q[0] += 0.015;
  std::optional<std::string> received;
  auto r = SendTo(o, &received, {"--tolerance", "0.02"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--tolerance 0.02 rad is wider than the program's start guard "
                               "(0.01 rad): the guard will still halt the program"));
  const std::string t = (dir_.path() / "t.json").string();
  const std::string bare_start = (dir_.path() / "no_guard.script").string();
  ASSERT_EQ(RunCli({"export", "--scene", kSeedScene, t, "--out", bare_start, "--no-start-guard"})
                .exit_code,
            0);
  program_ = bare_start;
  o.q = start_;
  r = SendTo(o, &received);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(received.value_or(""), testing::ReadFile(bare_start));
  EXPECT_THAT(r.err, HasSubstr("the program has no start guard: its first movej, from where the "
                               "arm is now (within 0.01 rad of the start), was not certified"));
  EXPECT_TRUE(nlohmann::json::parse(r.out)["start_guard"].is_null());
}

TEST_F(Send, NoPoseCheckSaysSoOnStderr) {
  testing::LoopbackListener secondary;
  auto got = secondary.Receive();
  const auto r = RunCli({"send", program_, "--host", "127.0.0.1", "--port",
                         std::to_string(secondary.port()), "--no-pose-check", "--no-wait"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(got.get().value_or(""), text_);
  EXPECT_THAT(r.err, HasSubstr("--no-pose-check: the arm's pose, the controller's version and "
                               "its TCP were not read"));
  EXPECT_THAT(r.err, HasSubstr("--no-wait: what the controller did with the program was not "
                               "followed"));
  EXPECT_TRUE(nlohmann::json::parse(r.out)["pose_check"].is_null());
}

TEST_F(Send, StatusPrintsTheJointsInRadiansAndDegreesAndTheTcpPose) {
  FakeOptions o;
  o.q = start_;
  o.text_messages = true;
  FakeRtde rtde(o);
  const auto r = RunCli({"status", "--host", "127.0.0.1", "--port", std::to_string(rtde.port())});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(rtde.Finish(), "VvOSP");
  std::string setup = rtde.setup();
  ASSERT_GE(setup.size(), 8u);
  EXPECT_EQ(setup.substr(8), "actual_q,actual_TCP_pose,runtime_state,robot_mode,safety_mode");
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["controller_version"], "5.11.3.1234");
  for (int i = 0; i < kArmJoints; ++i) {
    EXPECT_EQ(doc["actual_q"][i].get<double>(), start_[i]);
    EXPECT_NEAR(doc["actual_q_deg"][i].get<double>(), start_[i] * 180 / kPi, 1e-12);
    EXPECT_EQ(doc["actual_TCP_pose"][i].get<double>(), o.tcp[i]);
  }
  EXPECT_GE(doc["messages"].size(), 5u);
  EXPECT_EQ(doc["runtime_state"], "stopped");
  EXPECT_EQ(doc["robot_mode"], "running");
  EXPECT_EQ(doc["safety_mode"], "normal");
  EXPECT_EQ(doc["program_running"], false);
  EXPECT_FALSE(doc.contains("tcp_check"));
  // A refused version: exit 1, nothing on stdout.
  FakeOptions refused;
  refused.accept_version = false;
  FakeRtde r2(refused);
  const auto bad = RunCli({"status", "--host", "127.0.0.1", "--port", std::to_string(r2.port())});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.err, HasSubstr("refused RTDE protocol versions 2 and 1"));
  EXPECT_EQ(bad.out, "");
}

// The reader's package framing, against bytes written by hand.
TEST(Rtde, PackagesSplitAnywhereAndEncodeBigEndian) {
  EXPECT_EQ(rtde::Encode('V', std::string("\x00\x02", 2)), std::string("\x00\x05V\x00\x02", 5));
  std::string stream = testing::RtdePackage('v', std::string(16, '\x01')) + TextMessage("hi");
  std::string buffer;
  std::vector<rtde::Package> got;
  for (const char c : stream) {  // one byte at a time
    buffer.push_back(c);
    while (auto p = rtde::TakePackage(&buffer)) got.push_back(*p);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].type, 'v');
  EXPECT_EQ(got[0].payload, std::string(16, '\x01'));
  EXPECT_EQ(rtde::DescribeTextMessage(got[1].payload), "[fake controller, level 1] hi");
  EXPECT_EQ(rtde::DescribeTextMessage("\x05"
                                      "ab"),
            "(a text message of another layout) ?ab");
  std::string bad("\x00\x02X", 3);
  EXPECT_THROW(rtde::TakePackage(&bad), rtde::RtdeError);
  std::string d;
  rtde::PutF64(&d, -2.5);
  rtde::PayloadReader reader(d, "test");
  EXPECT_EQ(reader.F64(), -2.5);
  EXPECT_THROW(reader.U8(), rtde::RtdeError);
}

}  // namespace
}  // namespace urplan
