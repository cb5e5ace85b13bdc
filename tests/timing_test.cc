// The movej timing model: trapezoid and triangle profiles, given durations, synchronisation.
#include "src/core/timing.h"

#include <gtest/gtest.h>

#include <cmath>

namespace urplan {
namespace {

JointVector Joint(int i, double value) {
  JointVector q = JointVector::Zero();
  q[i] = value;
  return q;
}

TEST(Timing, SingleJointTrapezoid) {
  const MoveParameters p;  // a = 1, v = 1
  const MoveProfile m = ProfileMove(JointVector::Zero(), Joint(0, 2.0), p);
  EXPECT_DOUBLE_EQ(m.duration, 2.0 / 1.0 + 1.0 / 1.0);  // T = d/v + v/a
  EXPECT_DOUBLE_EQ(m.lead_speed, 1.0);
  EXPECT_DOUBLE_EQ(m.accel_time, 1.0);
  MoveParameters q;
  q.a = 1.4;
  q.v = 1.05;
  const MoveProfile n = ProfileMove(JointVector::Zero(), Joint(3, -3.0), q);
  EXPECT_NEAR(n.duration, 3.0 / 1.05 + 1.05 / 1.4, 1e-15);
  EXPECT_NEAR(MoveFraction(n, n.duration / 2), 0.5, 1e-12);  // symmetric profile
  EXPECT_EQ(MoveFraction(n, 0), 0.0);
  EXPECT_EQ(MoveFraction(n, n.duration), 1.0);
}

TEST(Timing, TriangleWhenSpeedIsNotReached) {
  const MoveParameters p;  // v^2/a = 1 rad
  const MoveProfile m = ProfileMove(JointVector::Zero(), Joint(1, 0.25), p);
  EXPECT_DOUBLE_EQ(m.duration, 2.0 * std::sqrt(0.25 / 1.0));
  EXPECT_DOUBLE_EQ(m.lead_speed, std::sqrt(0.25));
  EXPECT_LT(m.lead_speed, p.v);
  EXPECT_NEAR(MoveFraction(m, m.accel_time), 0.5, 1e-12);
}

TEST(Timing, JointsAreSynchronisedToTheLeadingAxis) {
  const MoveParameters p;
  JointVector b;
  b << 2.0, -1.0, 0.5, 0.0, 0.25, -2.0;
  const MoveProfile m = ProfileMove(JointVector::Zero(), b, p);
  EXPECT_DOUBLE_EQ(m.lead_distance, 2.0);
  for (int i = 0; i < kArmJoints; ++i) {
    EXPECT_NEAR(m.peak_speed[i], std::abs(b[i]) / 2.0 * p.v, 1e-15) << i;
    EXPECT_NEAR(m.peak_accel[i], std::abs(b[i]) / 2.0 * p.a, 1e-15) << i;
  }
  // Every joint is at the same fraction of its move at any time: one straight joint-space line.
  const double half = MoveFraction(m, 1.0);
  EXPECT_NEAR(half, 0.25, 1e-12);  // 0.5 a t^2 / d at t = 1 s
}

TEST(Timing, GivenDurationOverridesSpeed) {
  MoveParameters p;
  p.t = 4.0;
  const MoveProfile m = ProfileMove(JointVector::Zero(), Joint(0, 2.0), p);
  EXPECT_DOUBLE_EQ(m.duration, 4.0);
  // The area under the profile is the distance: v (T - v/a) = d.
  EXPECT_NEAR(m.lead_speed * (m.duration - m.lead_speed / m.lead_accel), 2.0, 1e-12);
  p.t = 1.0;  // too short for a = 1: a triangle with the acceleration it needs
  const MoveProfile fast = ProfileMove(JointVector::Zero(), Joint(0, 2.0), p);
  EXPECT_DOUBLE_EQ(fast.lead_accel, 8.0);
  EXPECT_DOUBLE_EQ(fast.duration, 1.0);
}

TEST(Timing, PathTimesAccumulate) {
  const Path path = {JointVector::Zero(), Joint(0, 2.0), Joint(0, 2.0), Joint(0, 1.75)};
  const Timing t = TimePath(path, MoveParameters{});
  ASSERT_EQ(t.time_from_start.size(), 4u);
  EXPECT_DOUBLE_EQ(t.time_from_start[1], 3.0);
  EXPECT_DOUBLE_EQ(t.time_from_start[2], 3.0);  // a zero move takes no time
  EXPECT_DOUBLE_EQ(t.time_from_start[3], 4.0);  // triangle of 0.25 rad: 1 s
  EXPECT_DOUBLE_EQ(t.duration, 4.0);
  EXPECT_DOUBLE_EQ(t.peak_speed[0], 1.0);
}

TEST(Timing, BadParametersAreRefused) {
  MoveParameters p;
  p.v = 0;
  EXPECT_THROW(ProfileMove(JointVector::Zero(), Joint(0, 1), p), InputError);
  p.v = 1;
  p.a = std::nan("");
  EXPECT_THROW(ProfileMove(JointVector::Zero(), Joint(0, 1), p), InputError);
}

}  // namespace
}  // namespace urplan
