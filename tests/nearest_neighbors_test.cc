#include "planners/nearest_neighbors.h"

#include <gtest/gtest.h>

#include <random>

namespace urplan {
namespace {

TEST(NearestNeighbors, SameAnswerAsLinearScan) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-6.3, 6.3);
  auto random = [&] {
    JointVector q;
    for (int i = 0; i < kArmJoints; ++i) q[i] = u(rng);
    return q;
  };
  NearestNeighbors index;
  std::vector<JointVector> points;
  for (int n = 0; n < 20000; ++n) {
    points.push_back(random());
    EXPECT_EQ(index.Add(points.back()), n);
    if (n % 97 == 0 || n < 50) {
      const JointVector q = random();
      const int a = index.Nearest(q), b = NearestByScan(points, q);
      EXPECT_DOUBLE_EQ((points[a] - q).norm(), (points[b] - q).norm()) << "after " << n + 1;
    }
  }
  EXPECT_EQ(index.size(), 20000);
  // A stored point is its own nearest neighbour.
  EXPECT_EQ(index.Nearest(points[1234]), 1234);
}

}  // namespace
}  // namespace urplan
