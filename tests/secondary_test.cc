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
  Be(&error, 0, 1);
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
