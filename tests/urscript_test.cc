// URScript: writing, reading back (the subset and its neighbours), line-numbered errors, the
// motion a program encodes, and the verification stamp.
#include "src/io/urscript.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "src/core/types.h"
#include "src/io/script_stamp.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;

UrProgram Sample(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-2 * kPi, 2 * kPi), param(0.01, 3.0);
  UrProgram p;
  p.name = "urplan_program";
  p.comments = {"scene: x.xml", "a comment with = and (parentheses)"};
  for (int i = 0; i < 12; ++i) {
    ScriptStep s;
    for (int j = 0; j < kArmJoints; ++j) s.q[j] = angle(rng);
    s.move = {param(rng), param(rng), i % 3 == 0 ? param(rng) : 0.0, i % 2 ? 0.01 * i : 0.0};
    p.steps.push_back(s);
    if (i % 5 == 4) {
      ScriptStep sleep;
      sleep.kind = ScriptStep::Kind::kSleep;
      sleep.seconds = param(rng);
      p.steps.push_back(sleep);
    }
  }
  return p;
}

TEST(UrScript, RoundTripGivesTheSameNumbersExactly) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const UrProgram p = Sample(seed);
    const std::string text = WriteUrScript(p);
    const UrProgram back = ParseUrScript(text, "t.script");
    EXPECT_EQ(back.name, p.name);
    EXPECT_EQ(back.comments, p.comments);
    ASSERT_EQ(back.steps.size(), p.steps.size());
    for (std::size_t i = 0; i < p.steps.size(); ++i) {
      const ScriptStep &a = p.steps[i], &b = back.steps[i];
      ASSERT_EQ(a.kind, b.kind);
      EXPECT_EQ(a.q, b.q) << "step " << i;  // bit for bit, not merely to 1e-12
      EXPECT_EQ(a.move.a, b.move.a);
      EXPECT_EQ(a.move.v, b.move.v);
      EXPECT_EQ(a.move.t, b.move.t);
      EXPECT_EQ(a.move.r, b.move.r);
      EXPECT_EQ(a.seconds, b.seconds);
    }
    // Writing what was read gives the same text.
    EXPECT_EQ(WriteUrScript(back), text);
  }
}

TEST(UrScript, WritesWhatTheControllerAccepts) {
  const std::string text = WriteUrScript(Sample(3));
  EXPECT_EQ(text.rfind("def urplan_program():\n", 0), 0u);
  EXPECT_EQ(text.substr(text.size() - 4), "end\n");
  std::size_t begin = text.find('\n') + 1;
  while (begin < text.size() - 4) {
    const std::size_t end = text.find('\n', begin);
    EXPECT_EQ(text.substr(begin, 2), "  ") << "body line not indented";
    begin = end + 1;
  }
  for (const char c : text) {
    EXPECT_TRUE(c == '\n' || (c >= 0x20 && c <= 0x7e)) << "not plain ASCII: " << int(c);
  }
  EXPECT_EQ(text.find('\r'), std::string::npos);
  for (std::size_t at = text.find("movej("); at != std::string::npos;
       at = text.find("movej(", at + 1)) {
    const std::string call = text.substr(at + 6, text.find(')', at) - at - 6);
    EXPECT_EQ(call.find_first_of("eE"), std::string::npos) << "an exponent in " << call;
  }
  EXPECT_THAT(text, HasSubstr("sleep("));
}

TEST(UrScript, NumbersHaveNoExponentAndReadBackExactly) {
  for (const double x : {1e-17, -3.0e-9, 2.0 * kPi, -kPi, 1.0, 0.0, 123456.789}) {
    const std::string s = ScriptNumber(x);
    EXPECT_EQ(s.find_first_of("eE"), std::string::npos) << s;
    EXPECT_EQ(std::stod(s), x) << s;
  }
  EXPECT_EQ(ScriptNumber(1.0), "1");
  EXPECT_THROW(ScriptNumber(std::nan("")), InputError);
}

TEST(UrScript, ReadsTheReportsFormatAndItsNeighbours) {
  const UrProgram p = ParseUrScript(
      "movej([0.1, -0.2, 0.3, -0.4, 0.5, -0.6], a=1, v=1, t=0, r=0)\n"
      "movej([1,2,3,4,5,6], 0.5, 0.25)   # positional a and v\n"
      "\n"
      "movej([1,2,3,4,5,6], r=0.02, v=2)\r\n"
      "  textmsg(\"hello \", 3)\n"
      "movej([+1e-3,2,3,4,5,6])\n"
      "sleep(2.0)\n",
      "bare.script");
  EXPECT_TRUE(p.name.empty());
  ASSERT_EQ(p.steps.size(), 6u);
  EXPECT_EQ(p.steps[0].q[5], -0.6);
  EXPECT_EQ(p.steps[0].move.a, 1.0);
  EXPECT_EQ(p.steps[1].move.a, 0.5);
  EXPECT_EQ(p.steps[1].move.v, 0.25);
  EXPECT_EQ(p.steps[1].line, 2);
  EXPECT_EQ(p.steps[2].move.a, kUrScriptDefaultA);  // URScript's default, not the report's
  EXPECT_EQ(p.steps[2].move.v, 2.0);
  EXPECT_EQ(p.steps[2].move.r, 0.02);
  EXPECT_EQ(p.steps[3].text, "hello 3");
  EXPECT_EQ(p.steps[4].q[0], 1e-3);
  EXPECT_EQ(p.steps[4].move.v, kUrScriptDefaultV);
  EXPECT_EQ(p.steps[5].seconds, 2.0);
}

struct BadScript {
  const char* text;
  const char* message;
};

class UrScriptErrors : public ::testing::TestWithParam<BadScript> {};

TEST_P(UrScriptErrors, NameTheLine) {
  try {
    ParseUrScript(GetParam().text, "p.script");
    FAIL() << "accepted: " << GetParam().text;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(GetParam().message));
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, UrScriptErrors,
    ::testing::Values(
        BadScript{"def p():\n  movel([0,0,0,0,0,0])\nend\n", "p.script:2: movel needs a pose p["},
        BadScript{"def p():\n  servoj([0,0,0,0,0,0])\nend\n",
                  "p.script:2: unknown command 'servoj'"},
        BadScript{"def p():\n  movel(p[0,0,0,0,0,0], t=1)\nend\n", "p.script:2: movel t must be 0"},
        BadScript{"def p():\n  set_tool_digital_out(2, True)\nend\n",
                  "p.script:2: set_tool_digital_out: output 2 does not exist"},
        BadScript{"def p():\n  movej([0,0,0,0,0])\nend\n", "p.script:2: expected ','"},
        BadScript{"movej([0,0,0,0,0,0,0])\n", "p.script:1: movej needs exactly 6"},
        BadScript{"movej(p[0,0,0,0,0,0])\n", "pose targets"},
        BadScript{"movej([0,0,0,0,0,nan])\n", "p.script:1: joint 6 is not a finite number"},
        BadScript{"movej([0,0,0,0,0,0], a=1, a=2)\n", "'a' is given twice"},
        BadScript{"movej([0,0,0,0,0,0], a=1, 2)\n", "positional movej argument follows"},
        BadScript{"movej([0,0,0,0,0,0], w=1)\n", "no argument 'w'"},
        BadScript{"movej([0,0,0,0,0,0], a=0)\n", "a must be > 0"},
        BadScript{"movej([0,0,0,0,0,0], r=-1)\n", "r must be >= 0"},
        BadScript{"movej([0,0,0,0,0,0]) movej([0,0,0,0,0,0])\n", "unexpected text"},
        BadScript{"sleep(-1)\n", "sleep needs seconds >= 0"},
        BadScript{"def p():\n  sleep(1)\n", "program 'p' has no 'end'"},
        BadScript{"end\n", "p.script:1: 'end' without 'def'"},
        BadScript{"def p():\nend\nsleep(1)\n", "p.script:3: text after the program's 'end'"},
        BadScript{"def 9p():\nend\n", "program name '9p' must be"},
        BadScript{"def p():\n  def q():\nend\n", "p.script:2: 'def' inside a program"},
        BadScript{"def a_name_that_is_much_too_long_for_it():\nend\n", "at most 31"},
        BadScript{"textmsg(\"open\n", "unterminated string"},
        BadScript{"sleep(1)\n\xff\n", "p.script:2: not a plain ASCII line"}));

TEST(UrScript, MotionOfAProgram) {
  UrProgram p = ParseUrScript(
      "def p():\n"
      "  movej([0,0,0,0,0,0], a=1, v=1, t=0, r=0)\n"
      "  movej([1,0,0,0,0,0], a=2, v=1, t=0, r=0.05)\n"
      "  movej([2,0,0,0,0,0], a=3, v=1, t=0, r=0.05)\n"
      "  sleep(2.0)\n"
      "  textmsg(\"back\")\n"
      "  movej([1,0,0,0,0,0], a=4, v=1, t=0, r=0.05)\n"
      "  movej([0,0,0,0,0,0], a=5, v=1, t=0, r=0.05)\n"
      "  sleep(1.5)\n"
      "end\n",
      "p.script");
  const ScriptMotion m = MotionOf(p, "p.script");
  ASSERT_EQ(m.path.size(), 5u);
  ASSERT_EQ(m.moves.size(), 4u);
  EXPECT_EQ(m.moves[0].a, 2.0);  // the movej that arrives at path[1]
  EXPECT_EQ(m.moves[3].a, 5.0);
  EXPECT_EQ(m.blend, (std::vector<double>{0, 0.05, 0, 0.05, 0}));  // sleeps and the end stop
  EXPECT_EQ(m.lines, (std::vector<int>{2, 3, 4, 7, 8}));
  EXPECT_EQ(m.sleep_s, 3.5);
  EXPECT_EQ(m.hold, (std::vector<double>{0, 0, 2.0, 0, 1.5}));
  EXPECT_THROW(MotionOf(ParseUrScript("def p():\n  sleep(1)\nend\n", "e"), "e"), InputError);
}

TEST(ScriptStamp, CoversEveryLineButItself) {
  UrProgram p = Sample(5);
  p.comments.push_back("scene_sha256: 00ff");
  p.comments.push_back("last header line");
  const std::string text = InsertStamp(WriteUrScript(p), "# last header line");
  const StampCheck ok = CheckStamp(text);
  EXPECT_EQ(ok.status, StampCheck::Status::kValid);
  EXPECT_EQ(ok.scene_sha256, "00ff");
  EXPECT_EQ(ok.stamp.size(), 64u);
  EXPECT_THAT(text, HasSubstr("  # last header line\n  # urplan-stamp: " + ok.stamp + "\n"));
  // Any single-character edit anywhere but the stamp line breaks it.
  std::mt19937 rng(1);
  const std::size_t stamp_begin = text.find("# urplan-stamp");
  const std::size_t stamp_end = text.find('\n', stamp_begin);
  for (int trial = 0; trial < 200; ++trial) {
    std::size_t at = std::uniform_int_distribution<std::size_t>(0, text.size() - 1)(rng);
    if (at >= stamp_begin - 2 && at <= stamp_end) continue;
    std::string edited = text;
    edited[at] = edited[at] == '1' ? '2' : '1';
    EXPECT_EQ(CheckStamp(edited).status, StampCheck::Status::kInvalid) << "edit at " << at;
  }
  EXPECT_EQ(CheckStamp(WriteUrScript(p)).status, StampCheck::Status::kAbsent);
  // Two stamp lines are not valid, even when both carry the right value.
  std::string twice = text;
  twice.insert(stamp_end + 1, text.substr(stamp_begin - 2, stamp_end - stamp_begin + 3));
  EXPECT_EQ(CheckStamp(twice).status, StampCheck::Status::kInvalid);
}

}  // namespace
}  // namespace urplan
