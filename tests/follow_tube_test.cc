// The follow tube (src/certify/follow_tube.h): what the arm may sweep once `send --follow` has
// decided to stop it, computed from the program's speeds and the stop's numbers, certified
// around every segment (CertifyTube) and recorded in the stamped header. Hunted where it could
// be wrong: configurations at the tube's surface along the whole segment, a tube that reaches
// an obstacle, a header that was edited or malformed.
#include "src/certify/follow_tube.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "src/certify/certifier.h"
#include "src/collision/collision_checker.h"
#include "src/io/urscript.h"
#include "src/model/problem.h"
#include "src/platform/atomic_file.h"
#include "tests/test_util.h"

namespace urplan {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
using testing::SourcePath;

TEST(FollowTube, TheStopTravelIsTheReactionAndTheDeceleration) {
  FollowTube t;
  t.tube = 0.01;
  t.silence = 0.1;
  t.stop_deadline = 0.05;
  t.decel = 4.0;
  EXPECT_DOUBLE_EQ(t.Reaction(), 0.2);
  // At the report's v = 1 rad/s: 0.2 rad before the stop is sent, 0.125 rad decelerating.
  EXPECT_DOUBLE_EQ(t.StopTravel(1.0), 0.2 + 0.125);
  EXPECT_DOUBLE_EQ(t.StopTravel(0.0), 0.0);
  EXPECT_EQ(FollowTubeProblem(t), "");
  for (auto bad : std::vector<std::function<void(FollowTube&)>>{
           [](FollowTube& x) { x.tube = 5e-5; }, [](FollowTube& x) { x.tube = NAN; },
           [](FollowTube& x) { x.silence = 0.001; }, [](FollowTube& x) { x.silence = 11; },
           [](FollowTube& x) { x.stop_deadline = 0; }, [](FollowTube& x) { x.decel = -1; }}) {
    FollowTube b = t;
    bad(b);
    EXPECT_NE(FollowTubeProblem(b), "");
  }
}

TEST(FollowTube, RadiiComeFromEachSegmentsPeakSpeed) {
  // A long move reaches v; a short one peaks at sqrt(a d) (triangular profile).
  ProgramMotion m = ProgramMotion::Uniform(
      Path{JointVector::Zero(), JointVector::Constant(1.0), JointVector::Constant(1.01)},
      MoveParameters{1.0, 0.5, 0.0, 0.0});
  FollowTube t;
  const FollowRadii r = FollowTubeRadii(m, t);
  ASSERT_EQ(r.radius.size(), 2u);
  EXPECT_NEAR(r.speed[0], 0.5, 1e-12);
  EXPECT_NEAR(r.speed[1], std::sqrt(0.01), 1e-9);
  EXPECT_NEAR(r.radius[0], 0.01 + 0.5 * 0.2 + 0.25 / 8, 1e-12);
  EXPECT_LT(r.radius[1], r.radius[0]);
  EXPECT_EQ(r.start_radius, 0.0);  // no guard, no start box
  m.guard = StartGuard{JointVector::Zero(), 0.01};
  const FollowRadii g = FollowTubeRadii(m, t);
  EXPECT_GT(g.start_speed, 0.0);
  EXPECT_EQ(g.start_speed, r.speed[0]);  // the first segment's, faster than the approach
  EXPECT_NEAR(g.start_radius, 0.01 + t.StopTravel(g.start_speed), 1e-12);
  // A slow segment before a fast one takes the fast one's speed (the stop may land there).
  const FollowRadii up = FollowTubeRadii(
      ProgramMotion::Uniform(
          Path{JointVector::Zero(), JointVector::Constant(0.01), JointVector::Constant(1.01)},
          MoveParameters{1.0, 0.5, 0.0, 0.0}),
      t);
  EXPECT_NEAR(up.speed[0], 0.5, 1e-12);
  EXPECT_EQ(up.radius[0], up.radius[1]);
}

// Every configuration within the radius of a point of the segment keeps the clearance the
// certificate bounds it by: sampled at the tube's surface (a joint at +-radius) and inside.
TEST(FollowTube, ACertifiedTubeHoldsAtEverySample) {
  const ProblemScene seed = LoadProblemScene(SourcePath("mjcf/problems/seed.json"));
  CollisionChecker checker(seed.scene);
  const JointVector a = seed.problem.start;
  JointVector b = a;
  b[0] -= 0.3;  // the base turns away from the start
  int certified = 0;
  for (const double radius : {0.005, 0.02, 0.05}) {
    const TubeCertificate c = CertifyTube(checker, a, b, radius, 0.0);
    if (!c.certified) {
      EXPECT_LT(c.s, 1.0);
      continue;
    }
    ++certified;
    EXPECT_GE(c.clearance_bound, 0.0);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0), s01(0.0, 1.0);
    const int n = testing::CaseCount("URPLAN_TUBE_SAMPLES", 2000, 200);
    for (int k = 0; k < n; ++k) {
      JointVector q = a + s01(rng) * (b - a);
      for (int i = 0; i < kArmJoints; ++i)
        q[i] += radius * (k % 2 ? u(rng) : (u(rng) < 0 ? -1 : 1));
      const double d = checker.Clearance(q);
      ASSERT_GE(d, c.clearance_bound - 2e-5 - 1e-4 * d)
          << "radius " << radius << " at " << q.transpose();
    }
  }
  EXPECT_GE(certified, 1);
  // A tube wide enough to reach the table is refused, naming a pair.
  const TubeCertificate wide = CertifyTube(checker, a, b, 1.0, 0.0, 4096);
  EXPECT_FALSE(wide.certified);
  EXPECT_GE(wide.geom1, 0);
}

// export --follow-tube: refused where the stop's sweep would reach an obstacle (the seed path at
// v = 1: 0.2 s of reaction and stopj(4) sweep 0.325 rad), certified and recorded where there is
// room; verify re-certifies a program's recorded tube; an edited or malformed line is refused.
TEST(FollowTube, ExportCertifiesItAndVerifyReadsItBack) {
  testing::TempDir dir;
  const std::string seed_t = (dir.path() / "seed.json").string();
  ASSERT_EQ(RunCli({"plan", "--problem", SourcePath("mjcf/problems/seed.json"), "--out", seed_t})
                .exit_code,
            0);
  const std::string seed_scene = SourcePath("mjcf/scenes/seed_workspace.xml");
  const std::string refused = (dir.path() / "refused.script").string();
  auto r =
      RunCli({"export", "--scene", seed_scene, seed_t, "--out", refused, "--follow-tube", "0.01"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(": the follow tube of radius "));
  EXPECT_THAT(r.err, HasSubstr("0.2 s of reaction and stopj(4) sweep"));
  EXPECT_FALSE(std::filesystem::exists(refused));
  // The arm alone, slowly: certified and recorded.
  const std::string arm = SourcePath("mjcf/ur5.xml");
  const std::string t = (dir.path() / "t.json").string(), p = (dir.path() / "p.script").string();
  ASSERT_EQ(RunCli({"plan", "--scene", arm, "--start", "-150,-80,75,-85,-90,0", "--goal",
                    "-160,-80,75,-85,-90,0", "--deg", "--out", t})
                .exit_code,
            0);
  r = RunCli({"export", "--scene", arm, t, "--out", p, "--v", "0.2", "--follow-tube", "0.01",
              "--follow-silence", "0.05", "--stop-deadline", "0.02", "--stop-decel", "6"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["follow_tube"]["certified"], true);
  EXPECT_NEAR(doc["follow_tube"]["segments"][0]["radius"].get<double>(),
              0.01 + 0.2 * 0.09 + 0.04 / 12, 1e-12);
  const std::string text = ReadFileBytes(p);
  EXPECT_THAT(text, HasSubstr("# follow_tube: tube=0.01 silence=0.05 stop_deadline=0.02 decel=6;"));
  const std::optional<FollowTube> read = HeaderFollowTube(ParseUrScript(text, p).comments);
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->decel, 6.0);
  r = RunCli({"verify", "--scene", arm, p});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto verified = nlohmann::json::parse(r.out);
  EXPECT_EQ(verified["follow_tube"]["certified"], true);
  EXPECT_EQ(verified["program"]["follow_tube"]["stop_deadline"], 0.02);
  // Malformed lines are refused by what reads them.
  for (const std::string bad : {"follow_tube: tube=0.01 silence=x stop_deadline=0.02 decel=6",
                                "follow_tube: tube=0.01 decel=6",
                                "follow_tube: tube=0 silence=0.05 stop_deadline=0.02 decel=6"}) {
    EXPECT_THROW(HeaderFollowTube({bad}), InputError) << bad;
  }
  EXPECT_THROW(HeaderFollowTube({"follow_tube: tube=0.01 silence=0.05 stop_deadline=0.02 decel=6",
                                 "follow_tube: tube=0.01 silence=0.05 stop_deadline=0.02 decel=6"}),
               InputError);
  // Options that go with --follow-tube alone, a bare program, a blended one.
  r = RunCli({"export", "--scene", arm, t, "--out", p, "--follow-silence", "0.05"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--follow-tube"));
  r = RunCli({"export", "--scene", arm, t, "--out", p, "--bare", "--follow-tube", "0.01"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("a --bare export has none"));
  r = RunCli({"export", "--scene", arm, t, "--out", p, "--follow-tube", "0.00001"});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace urplan
