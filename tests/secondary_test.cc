// The secondary interface's reader (src/io/secondary.h) against packages encoded here, after the
// layouts of UR's client library.
#include "src/io/secondary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/fake_controller.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;

using testing::Be;
using testing::SecondaryPackage;
std::string Message(std::uint8_t type, const std::string& body) {
  std::string p;
  Be(&p, 987654321, 8);
  p.push_back(static_cast<char>(-2));
  p.push_back(static_cast<char>(type));
  return SecondaryPackage(20, p + body);
}

TEST(Secondary, ReadsEveryMessageKindSplitAnywhere) {
  std::string exception, error, key, version;
  Be(&exception, 12, 4);
  Be(&exception, 7, 4);
  exception += "syntax_error_on_line:12:movej";
  Be(&error, 209, 4);
  Be(&error, 1, 4);
  Be(&error, 4, 4);  // fault
  Be(&error, 0, 4);  // data type: uint32
  Be(&error, 0, 4);
  error += "protective stop";
  Be(&key, 2, 4);
  Be(&key, 3, 4);
  key.push_back(5);
  key += "TITLEbody\x01";
  version.push_back(4);
  version += "URCo";
  version.push_back(5);
  version.push_back(11);
  Be(&version, 3, 4);
  Be(&version, 1234, 4);
  version += "date";
  const std::string stream = SecondaryPackage(16, std::string(30, 'x')) + Message(10, exception) +
                             Message(6, error) + Message(7, key) + Message(3, version);
  for (std::size_t cut = 0; cut <= stream.size(); cut += 7) {
    std::string buffer = stream.substr(0, cut);
    std::vector<secondary::RobotMessage> got;
    auto take = [&] {
      while (auto p = secondary::TakePackage(&buffer)) {
        if (auto m = secondary::ParseRobotMessage(*p)) got.push_back(*m);
      }
    };
    take();
    buffer += stream.substr(cut);
    take();
    ASSERT_EQ(got.size(), 4u) << cut;
    EXPECT_TRUE(got[0].IsRuntimeException());
    EXPECT_TRUE(got[0].IsCompileError());
    EXPECT_EQ(got[0].line, 12);
    EXPECT_EQ(got[0].column, 7);
    EXPECT_EQ(got[0].timestamp, 987654321u);
    EXPECT_EQ(got[0].source, -2);
    EXPECT_EQ(got[0].Describe(),
              "compile error at line 12, column 7: syntax_error_on_line:12:movej");
    EXPECT_TRUE(got[1].IsFault());
    EXPECT_EQ(got[1].Describe(), "error C209A1 (fault): protective stop");
    EXPECT_EQ(got[2].title, "TITLE");
    EXPECT_EQ(got[2].text, "body?");  // only printable text reaches a user
    EXPECT_EQ(got[3].Describe(), "version URCo 5.11.3.1234");
    EXPECT_TRUE(buffer.empty());
  }
}

// An error-code message as bytes in UR's documented layout (robot message, type 6): int32
// package size, uint8 package type 20, uint64 timestamp, int8 source, uint8 message type 6, int32
// code, int32 argument, int32 report level, uint32 data type, uint32 data, then the text. Typed
// here byte by byte, not made by an encoder.
TEST(Secondary, AnErrorCodeReadsAsUrWritesIt) {
  const unsigned char bytes[] = {
      0x00, 0x00, 0x00, 0x32,                          // size 50
      0x14,                                            // robot message
      0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0xe2, 0x40,  // timestamp 123456
      0xfe,                                            // source -2
      0x06,                                            // error code
      0x00, 0x00, 0x00, 0xd1,                          // code 209
      0x00, 0x00, 0x00, 0x01,                          // argument 1
      0x00, 0x00, 0x00, 0x04,                          // report level 4: fault
      0x00, 0x00, 0x00, 0x03,                          // data type 3
      0x00, 0x00, 0x00, 0x07,                          // data 7
      'P',  'r',  'o',  't',  'e',  'c',  't',  'i',
      'v',  'e',  ' ',  'S',  't',  'o',  'p',  // 15 bytes of text
  };
  std::string buffer(reinterpret_cast<const char*>(bytes), sizeof bytes);
  ASSERT_EQ(buffer.size(), 50u);
  const auto p = secondary::TakePackage(&buffer);
  ASSERT_TRUE(p.has_value());
  const auto m = secondary::ParseRobotMessage(*p);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->timestamp, 123456u);
  EXPECT_EQ(m->code, 209);
  EXPECT_EQ(m->argument, 1);
  EXPECT_EQ(m->level, 4);
  EXPECT_EQ(m->data_type, 3u);
  EXPECT_EQ(m->data, 7u);
  EXPECT_EQ(m->text, "Protective Stop");  // no bytes of the data fields in the text
  EXPECT_TRUE(m->IsFault());
  EXPECT_EQ(m->Describe(), "error C209A1 (fault): Protective Stop");
  // The report levels: violation and fault are faults; UR's developer levels (128-132) and the
  // lower ones are not.
  for (const int level : {0, 1, 2, 3, 4, 128, 129, 130, 131, 132}) {
    std::string changed(reinterpret_cast<const char*>(bytes), sizeof bytes);
    changed[26] = static_cast<char>(level);
    const auto got = secondary::ParseRobotMessage(*secondary::TakePackage(&changed));
    EXPECT_EQ(got->IsFault(), level == 3 || level == 4) << level;
    if (level == 131) {
      EXPECT_THAT(got->Describe(), HasSubstr("(developer violation)"));
    }
  }
}

// The other robot messages as bytes in UR's documented layouts (UR's client library,
// include/ur_client_library/primary/robot_message/: each parseWith), typed byte by byte after
// the robot message header (uint64 timestamp, int8 source, uint8 message type).
std::string Typed(std::initializer_list<unsigned char> body, const std::string& text) {
  std::string b(body.begin(), body.end());
  b += text;
  std::string header = {0, 0, 0, 0, 0, 0, 0, 9, static_cast<char>(0xfe)};
  const std::string payload = header + b;
  std::string out;
  const std::size_t size = payload.size() + 5;
  out += {0, 0, static_cast<char>(size >> 8), static_cast<char>(size & 0xff), 20};
  return out + payload;
}

TEST(Secondary, EveryMessageKindReadsAsUrDocumentsIt) {
  struct Case {
    const char* name;
    std::string bytes;
    int type;
    std::string describe;
  };
  const std::vector<Case> cases = {
      // Runtime exception (10): int32 line, int32 column, text.
      {"runtime exception",
       Typed({10, 0, 0, 0, 12, 0, 0, 0, 5}, "socket_read_binary_integer: timeout"), 10,
       "runtime exception at line 12, column 5: socket_read_binary_integer: timeout"},
      // Key message (7): int32 code, int32 argument, uint8 title size, title, text.
      {"key message", Typed({7, 0, 0, 0, 2, 0, 0, 0, 3, 5}, "TITLEthe body"), 7,
       "key message C2A3 TITLE: the body"},
      // Safety mode (5): int32 code, int32 argument, uint8 safety mode, uint32 report data type,
      // uint32 report data.
      {"safety mode", Typed({5, 0, 0, 0, 4, 0, 0, 0, 1, 3, 0, 0, 0, 2, 0, 0, 0, 7}, ""), 5,
       "safety mode message C4A1, safety mode 3"},
      // Version (3): int8 project name length, name, uint8 major, uint8 minor, int32 bugfix,
      // int32 build, build date.
      {"version",
       Typed({3, 9}, "URControl" + std::string{5, 11, 0, 0, 0, 3, 0, 0, 4, static_cast<char>(210)}),
       3, "version URControl 5.11.3.1234"},
      // Text (0): text.
      {"text", Typed({0}, "hello"), 0, "message (type 0): hello"},
  };
  for (const Case& k : cases) {
    std::string buffer = k.bytes;
    const auto p = secondary::TakePackage(&buffer);
    ASSERT_TRUE(p.has_value()) << k.name;
    EXPECT_TRUE(buffer.empty()) << k.name;
    const auto m = secondary::ParseRobotMessage(*p);
    ASSERT_TRUE(m.has_value()) << k.name;
    EXPECT_EQ(m->type, k.type) << k.name;
    EXPECT_EQ(m->timestamp, 9u) << k.name;
    EXPECT_EQ(m->source, -2) << k.name;
    EXPECT_EQ(m->Describe(), k.describe) << k.name;
  }
}

TEST(Secondary, MalformedPackagesAreErrorsNotCrashes) {
  std::string small;
  Be(&small, 4, 4);
  small.push_back(20);
  EXPECT_THROW(secondary::TakePackage(&small), secondary::SecondaryError);
  std::string huge;
  Be(&huge, 1u << 30, 4);
  huge.push_back(16);
  EXPECT_THROW(secondary::TakePackage(&huge), secondary::SecondaryError);
  std::string negative;
  Be(&negative, 0xfffffff0u, 4);
  negative.push_back(16);
  EXPECT_THROW(secondary::TakePackage(&negative), secondary::SecondaryError);
  // A runtime exception shorter than its line and column.
  std::string buffer = Message(10, std::string(3, '\0'));
  const auto p = secondary::TakePackage(&buffer);
  ASSERT_TRUE(p.has_value());
  try {
    secondary::ParseRobotMessage(*p);
    ADD_FAILURE() << "a short message parsed";
  } catch (const secondary::SecondaryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("malformed robot message: it ends"));
  }
  // Another package type is not a message.
  std::string state = SecondaryPackage(16, "abc");
  EXPECT_FALSE(secondary::ParseRobotMessage(*secondary::TakePackage(&state)).has_value());
}

}  // namespace
}  // namespace urplan
