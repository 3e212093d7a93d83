// The platform-independent uniform draw: a value fixed by the standard, its range and resolution,
// and its moments.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "sample/random.hpp"

namespace gouge::sample {
namespace {

// The standard fixes the 10000th output of a default-seeded mt19937_64 at 9981545732273789042
// ([rand.predef]); its top 53 bits, 4873801627086811, times 2^-53 (computed by hand, in Python).
TEST(UniformUnit, StandardTenThousandthDraw) {
  std::mt19937_64 random;
  random.discard(9999);
  EXPECT_EQ(uniform_unit(random), 0x1.150b25eb02fdbp-1);
}

TEST(UniformUnit, InHalfOpenUnitIntervalOnA53BitGrid) {
  std::mt19937_64 random(7);
  for (int i = 0; i < 100000; ++i) {
    const double u = uniform_unit(random);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double scaled = u * 0x1.0p53;
    ASSERT_EQ(scaled, std::floor(scaled)) << "not a multiple of 2^-53: " << u;
  }
}

// Mean 1/2 and variance 1/12; z-scores against the standard errors of a uniform law
// (variance of the sample variance: (mu4 - sigma^4) / n, mu4 = 1/80).
TEST(UniformUnit, MeanAndVarianceOfUniformLaw) {
  std::mt19937_64 random(2024);
  constexpr int n = 200000;
  double sum = 0.0;
  double sum_squares = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = uniform_unit(random);
    sum += u;
    sum_squares += u * u;
  }
  const double mean = sum / n;
  const double variance = sum_squares / n - mean * mean;
  EXPECT_LT(std::abs(mean - 0.5) / std::sqrt(1.0 / 12.0 / n), 4.0) << mean;
  EXPECT_LT(std::abs(variance - 1.0 / 12.0) / std::sqrt((1.0 / 80.0 - 1.0 / 144.0) / n), 4.0)
      << variance;
}

TEST(UniformBetween, StaysInRange) {
  std::mt19937_64 random(3);
  for (int i = 0; i < 100000; ++i) {
    const double value = uniform_between(random, 90e-6, 150e-6);
    ASSERT_GE(value, 90e-6);
    ASSERT_LE(value, 150e-6);
  }
}

}  // namespace
}  // namespace gouge::sample
