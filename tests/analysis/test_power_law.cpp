// Size distributions (power_law.hpp): log-spaced diameters, the cumulative
// count N(>= d), and the least-squares fractal dimension D of
// N(>= d) ∝ d^(−D), against
//  - hand-made sets whose counts at d = 1, 2, 4, 8, 16 are chosen so that
//    the least-squares slope and its standard error have closed forms;
//  - Pareto samples d = a·u^(−1/D) (exact law N(>= d) = n·(d/a)^(−D) for
//    d >= a), random from a fixed seed and stratified (u at the centres of
//    n equal bins, so N is within 1 of the law);
//  - sets the fit must refuse (too few points, one distinct N).

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "gouge/analysis/power_law.hpp"

namespace gouge::analysis {
namespace {

// `count` copies of each value, in order.
std::vector<double> repeated(const std::vector<std::pair<double, int>>& value_counts) {
  std::vector<double> values;
  for (const auto& [value, count] : value_counts)
    values.insert(values.end(), static_cast<std::size_t>(count), value);
  return values;
}

// The ends are lower and upper, and every ratio of neighbours is
// (upper/lower)^(1/(n−1)): 16 points over [1e-5, 8e-5] (ratio 8^(1/15)),
// decades 1, 10, 100, 1000, and two points. Fails on linear spacing, an
// off-by-one in the exponent (n instead of n − 1) or a missing end.
TEST(LogSpaced, EndsAndRatios) {
  const auto diameters = log_spaced(1e-5, 8e-5, 16);
  ASSERT_EQ(diameters.size(), 16u);
  EXPECT_NEAR(diameters.front(), 1e-5, 1e-5 * 1e-12);
  EXPECT_NEAR(diameters.back(), 8e-5, 8e-5 * 1e-12);
  const double ratio = std::pow(8.0, 1.0 / 15.0);
  for (std::size_t k = 1; k < diameters.size(); ++k)
    EXPECT_NEAR(diameters[k] / diameters[k - 1], ratio, 1e-12) << "k = " << k;

  const auto decades = log_spaced(1.0, 1000.0, 4);
  ASSERT_EQ(decades.size(), 4u);
  EXPECT_NEAR(decades[0], 1.0, 1e-12);
  EXPECT_NEAR(decades[1], 10.0, 1e-11);
  EXPECT_NEAR(decades[2], 100.0, 1e-10);
  EXPECT_NEAR(decades[3], 1000.0, 1e-9);

  const auto two = log_spaced(2.0, 3.0, 2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_NEAR(two[0], 2.0, 1e-12);
  EXPECT_NEAR(two[1], 3.0, 1e-12);
}

// values {1, 2, 2, 3, 5} (unsorted): N(>= x) at 0.5, 1, 2, 2.5, 3, 5, 6 is
// 5, 5, 4, 2, 2, 1, 0 by counting. Fails if the comparison is strict
// (N(>= 2) would be 2, N(>= 5) 0) or the count runs the wrong way.
TEST(CumulativeCount, HandMadeSet) {
  const std::vector<double> values{3.0, 2.0, 5.0, 1.0, 2.0};
  const std::vector<double> at{0.5, 1.0, 2.0, 2.5, 3.0, 5.0, 6.0};
  const auto counts = cumulative_count(values, at);
  const std::vector<double> expected{5, 5, 4, 2, 2, 1, 0};
  ASSERT_EQ(counts.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_EQ(counts[k], expected[k]) << "at " << at[k];
  EXPECT_TRUE(cumulative_count(values, std::vector<double>{}).empty());
  const auto none = cumulative_count(std::vector<double>{}, at);
  ASSERT_EQ(none.size(), at.size());
  for (const double count : none)
    EXPECT_EQ(count, 0.0);
}

// Counts that are an exact power law at the five points 1, 2, 4, 8, 16 of
// [1, 16] (values placed mid-way between points, so rounding of the points
// cannot move them): N = 16, 8, 4, 2, 1 is D = 1, and N = 256, 64, 16, 4, 1
// is D = 2, both with zero residuals, so a standard error of ~0. Fails on a
// wrong sign or base of the slope, or an error that is not the residuals'.
TEST(FitPowerLaw, ExactPowerLaws) {
  const auto d1 = repeated({{1.5, 8}, {3.0, 4}, {6.0, 2}, {12.0, 1}, {20.0, 1}});
  auto fit = fit_cumulative_power_law(d1, 1.0, 16.0, 5);
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(fit.exponent, 1.0, 1e-12);
  EXPECT_NEAR(fit.error, 0.0, 1e-12);
  EXPECT_EQ(fit.points, 5u);
  EXPECT_EQ(fit.lower, 1.0);
  EXPECT_EQ(fit.upper, 16.0);

  const auto d2 = repeated({{1.5, 192}, {3.0, 48}, {6.0, 12}, {12.0, 3}, {20.0, 1}});
  fit = fit_cumulative_power_law(d2, 1.0, 16.0, 5);
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(fit.exponent, 2.0, 1e-12);
  EXPECT_NEAR(fit.error, 0.0, 1e-12);
}

// N = 16, 8, 4, 2, 2 at d = 1, 2, 4, 8, 16. In log2 units x = 0..4,
// y = 4, 3, 2, 1, 1: x̄ = 2, ȳ = 2.2, Sxx = 10, Sxy = −8, slope −0.8, so
// D = 0.8; residuals 0.2, 0, −0.2, −0.4, 0.4, SSR = 0.4, and the standard
// error of the slope √(SSR / (n − 2) / Sxx) = √(1/75) ≈ 0.1155 (the base of
// the logarithm cancels). Fails if the error divides by n (0.0894) or
// n − 1 (0.1), or is not the slope's error.
TEST(FitPowerLaw, HandComputedSlopeAndError) {
  const auto values = repeated({{1.5, 8}, {3.0, 4}, {6.0, 2}, {20.0, 2}});
  const auto fit = fit_cumulative_power_law(values, 1.0, 16.0, 5);
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(fit.exponent, 0.8, 1e-12);
  EXPECT_NEAR(fit.error, std::sqrt(1.0 / 75.0), 1e-12);
  EXPECT_EQ(fit.points, 5u);
}

// Points with N = 0 are left out: N = 14, 6, 2, 0, 0 fits the three points
// (0, log2 14), (1, log2 6), (2, 1): slope (1 − log2 14)/2, so
// D = log2(7)/2; the middle residual e = log2 6 − (log2 14 + 1)/2 gives
// residuals (−e/3, 2e/3, −e/3), SSR = 2e²/3, n − 2 = 1, Sxx = 2, error
// |e|/√3. Fails if zeros are fitted (log 0) or counted in `points`.
TEST(FitPowerLaw, PointsWithoutGrainsAreLeftOut) {
  const auto values = repeated({{1.5, 8}, {3.0, 4}, {6.0, 2}});
  const auto fit = fit_cumulative_power_law(values, 1.0, 16.0, 5);
  ASSERT_TRUE(fit.valid);
  EXPECT_EQ(fit.points, 3u);
  EXPECT_NEAR(fit.exponent, std::log2(7.0) / 2.0, 1e-12);
  const double middle = std::log2(6.0) - (std::log2(14.0) + 1.0) / 2.0;
  EXPECT_NEAR(fit.error, std::abs(middle) / std::sqrt(3.0), 1e-12);
}

// Portable uniform in (0, 1] from the 53 high bits of the engine (the
// standard distribution classes differ between standard libraries).
double uniform_open_closed(std::mt19937_64& random) {
  return (static_cast<double>(random() >> 11) + 1.0) * 0x1.0p-53;
}

// Pareto samples by inverse transform, d = a·u^(−1/D), fitted over [a, 8a]
// with the default 16 points: D = 2, 2.5, 3 recovered within 0.05, with a
// positive standard error below 0.05, from all 16 points. 500 000 samples:
// the spread of the estimate (from the Poisson counts of the tail, ~40·n/20000
// grains above 8a for D = 3) is about 0.057·√(20000/n), so with 20 000
// samples a tolerance of 0.05 would pass or fail by the luck of the seed;
// with 500 000 it is ~0.011 for D = 3, and 0.05 is over 4 deviations.
// Fails if the exponent is the slope's sign, N(>= d) is mis-counted, or the
// fit range is not honoured.
TEST(FitPowerLaw, RecoversParetoExponent) {
  const double a = 1e-5;  // m
  for (const double exponent : {2.0, 2.5, 3.0}) {
    std::mt19937_64 random(7919 + static_cast<std::uint64_t>(exponent * 10));
    std::vector<double> values(500000);
    for (double& value : values)
      value = a * std::pow(uniform_open_closed(random), -1.0 / exponent);
    const auto fit = fit_cumulative_power_law(values, a, 8 * a);
    ASSERT_TRUE(fit.valid) << "D = " << exponent;
    EXPECT_NEAR(fit.exponent, exponent, 0.05) << "D = " << exponent;
    EXPECT_GT(fit.error, 0.0) << "D = " << exponent;
    EXPECT_LT(fit.error, 0.05) << "D = " << exponent;
    EXPECT_EQ(fit.points, 16u) << "D = " << exponent;
    EXPECT_EQ(fit.lower, a);
    EXPECT_EQ(fit.upper, 8 * a);
  }
}

// 20 000 stratified Pareto samples, u = (k + 1/2)/n: N(>= d) is the law to
// within one grain at every d, so D = 2, 2.5, 3 come out within 0.005 (a
// reference computation gives 1.99992, 2.50075, 3.00036). Fails on any
// systematic error of the fit larger than that.
TEST(FitPowerLaw, RecoversStratifiedParetoExponent) {
  const double a = 1e-5;  // m
  const std::size_t n = 20000;
  for (const double exponent : {2.0, 2.5, 3.0}) {
    std::vector<double> values;
    for (std::size_t k = 0; k < n; ++k) {
      const double u = (static_cast<double>(k) + 0.5) / static_cast<double>(n);
      values.push_back(a * std::pow(u, -1.0 / exponent));
    }
    const auto fit = fit_cumulative_power_law(values, a, 8 * a);
    ASSERT_TRUE(fit.valid) << "D = " << exponent;
    EXPECT_NEAR(fit.exponent, exponent, 0.005) << "D = " << exponent;
    EXPECT_GT(fit.error, 0.0) << "D = " << exponent;
    EXPECT_LT(fit.error, 0.01) << "D = " << exponent;
  }
}

// The fit refuses (valid = false) what it cannot fit: all values equal
// (N takes one value at every point with N > 0: no slope), all values at
// the lower end (one point with N > 0), two points with N > 0
// (N = 12, 4, 0, 0, 0), good data with fewer than three evaluation points,
// and no values. Fails if a degenerate fit (0/0) is reported as valid.
TEST(FitPowerLaw, TooFewPointsOrOneCountIsInvalid) {
  const double a = 1e-5;
  EXPECT_FALSE(fit_cumulative_power_law(std::vector<double>(1000, 2 * a), a, 8 * a).valid);
  EXPECT_FALSE(fit_cumulative_power_law(std::vector<double>(1000, a), a, 8 * a).valid);
  EXPECT_FALSE(fit_cumulative_power_law(std::vector<double>(1000, 20 * a), a, 8 * a).valid);
  EXPECT_FALSE(fit_cumulative_power_law(repeated({{1.5, 8}, {3.0, 4}}), 1.0, 16.0, 5).valid);
  const auto good = repeated({{1.5, 8}, {3.0, 4}, {6.0, 2}, {12.0, 1}, {20.0, 1}});
  EXPECT_FALSE(fit_cumulative_power_law(good, 1.0, 16.0, 2).valid);
  EXPECT_FALSE(fit_cumulative_power_law(std::vector<double>{}, a, 8 * a).valid);
}

}  // namespace
}  // namespace gouge::analysis
