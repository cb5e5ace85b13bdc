// The random draws the differential soundness harnesses share (tests/soundness_harness_test.cc,
// tests/task_soundness_harness_test.cc): one generator, seeded by the test, drawn in order.
#pragma once

#include <random>

namespace urplan::testing {

using Rng = std::mt19937_64;

inline double Uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int Pick(Rng& rng, int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }
inline bool Chance(Rng& rng, double p) { return Uniform(rng, 0, 1) < p; }

}  // namespace urplan::testing
