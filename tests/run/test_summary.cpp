// The summary's arithmetic on series whose answers are known by construction.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "run/summary.hpp"

namespace gouge::run {
namespace {

TEST(Summary, SteadyValuesComeFromTheShearRowsOnly) {
  // 10 rows of preparation (phase 0/1) with absurd values, then 100 shear rows.
  std::vector<double> phase, friction, thickness, stress;
  for (int k = 0; k < 10; ++k) {
    phase.push_back(k < 5 ? 0.0 : 1.0);
    friction.push_back(5.0);
    thickness.push_back(9.0);
    stress.push_back(1.0);
  }
  for (int k = 0; k < 100; ++k) {
    phase.push_back(2.0);
    friction.push_back(k < 50 ? 0.1 : (k % 2 == 0 ? 0.3 : 0.5));  // second half: mean 0.4, sd 0.1
    thickness.push_back(1e-3 + 1e-6 * k);
    stress.push_back(k >= 90 ? 10e6 : 8e6);
  }
  const ShearSummary s = summarise_shear(phase, friction, thickness, stress);
  EXPECT_EQ(s.rows, 100u);
  EXPECT_NEAR(s.steady_friction, 0.4, 1e-12);
  EXPECT_NEAR(s.friction_deviation, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(s.start_thickness, 1e-3);
  EXPECT_DOUBLE_EQ(s.peak_thickness, 1e-3 + 99e-6);
  EXPECT_NEAR(s.steady_thickness, 1e-3 + 74.5e-6, 1e-15);
  EXPECT_DOUBLE_EQ(s.late_stress, 10e6);
}

TEST(Summary, CountsTheDropsOfASawtooth) {
  // Five stick-slip cycles: μ climbs linearly from 0.30 to 0.40, then falls back in one row.
  std::vector<double> phase, friction, thickness(60, 1e-3), stress(60, 1e7);
  for (int cycle = 0; cycle < 5; ++cycle)
    for (int k = 0; k < 12; ++k)
      friction.push_back(0.30 + 0.1 * (k % 12 == 11 ? 0.0 : k / 10.0));
  phase.assign(friction.size(), 2.0);
  const ShearSummary s = summarise_shear(phase, friction, thickness, stress);
  EXPECT_EQ(s.friction_drops, 5);
  EXPECT_NEAR(s.largest_drop, 0.1, 1e-12);
}

TEST(Summary, SmallNoiseIsNotStickSlip) {
  std::vector<double> phase(400, 2.0), friction, thickness(400, 1e-3), stress(400, 1e7);
  for (int k = 0; k < 400; ++k)
    friction.push_back(0.4 + 0.004 * std::sin(0.7 * k));
  const ShearSummary s = summarise_shear(phase, friction, thickness, stress);
  EXPECT_EQ(s.friction_drops, 0);
}

}  // namespace
}  // namespace gouge::run
