// ProgramMotion: the one motion type of export, the program reader, the verifier and playback.
#include "src/core/program_motion.h"

#include <gtest/gtest.h>

#include "src/io/urscript.h"

namespace urplan {
namespace {

TEST(ProgramMotion, UniformBlendsTheInteriorOnly) {
  MoveParameters move;
  move.r = 0.02;
  const Path path = {JointVector::Zero(), JointVector::Constant(0.1), JointVector::Constant(0.2)};
  const ProgramMotion m = ProgramMotion::Uniform(path, move);
  EXPECT_EQ(m.moves.size(), 2u);
  EXPECT_EQ(m.blend, (std::vector<double>{0.0, 0.02, 0.0}));
  EXPECT_EQ(m.hold, (std::vector<double>{0.0, 0.0, 0.0}));
  EXPECT_FALSE(m.guard.has_value());
  EXPECT_EQ(m.Inconsistency(), "");
  ProgramMotion broken = m;
  broken.moves.pop_back();
  EXPECT_EQ(broken.Inconsistency(), "it needs one movej per segment");
  broken = m;
  broken.blend.push_back(0.0);
  EXPECT_EQ(broken.Inconsistency(), "it needs one blend radius per waypoint");
  EXPECT_EQ(ProgramMotion::Uniform({}, move).Inconsistency(), "");
}

TEST(ProgramMotion, SameMotionSeesEveryPart) {
  const Path path = {JointVector::Zero(), JointVector::Constant(0.1)};
  const ProgramMotion m = ProgramMotion::Uniform(path, MoveParameters{});
  EXPECT_TRUE(SameMotion(m, m));
  ProgramMotion other = m;
  other.moves[0].v = 0.5;
  EXPECT_FALSE(SameMotion(m, other));
  other = m;
  other.first_move.a = 2.0;
  EXPECT_FALSE(SameMotion(m, other));
  other = m;
  other.hold[1] = 1.0;
  EXPECT_FALSE(SameMotion(m, other));
  other = m;
  other.guard = StartGuard{path.front(), 0.01};
  EXPECT_FALSE(SameMotion(m, other));
  ProgramMotion guarded = other;
  guarded.guard->tolerance = 0.02;
  EXPECT_FALSE(SameMotion(other, guarded));
}

// What the reader reads from a program is that program's motion: holds, blends, the guard.
TEST(ProgramMotion, ReadFromAProgram) {
  const std::string text =
      "def p():\n"
      "  movej([0,0,0,0,0,0], a=1, v=1, t=0, r=0)\n"
      "  movej([0.1,0,0,0,0,0], a=1, v=1, t=0, r=0.01)\n"
      "  movej([0.2,0,0,0,0,0], a=2, v=1, t=0, r=0)\n"
      "  sleep(1.5)\n"
      "end\n";
  const ScriptMotion m = MotionOf(ParseUrScript(text, "p.script"), "p.script");
  EXPECT_EQ(m.Inconsistency(), "");
  EXPECT_EQ(m.blend, (std::vector<double>{0.0, 0.01, 0.0}));
  EXPECT_EQ(m.hold, (std::vector<double>{0.0, 0.0, 1.5}));
  EXPECT_EQ(m.sleep_s, 1.5);
  EXPECT_EQ(m.moves.at(1).a, 2.0);
  EXPECT_EQ(m.lines, (std::vector<int>{2, 3, 4}));
}

}  // namespace
}  // namespace urplan
