// The Weibull strength law (paper Eq. 1): draws follow the survival law
// P_s = exp(−(d/d0)³ (q0/q_crit)^m) for each diameter (Kolmogorov–Smirnov),
// and the median strength scales as d^(−3/m).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "gouge/breakage/weibull.hpp"

namespace gouge::breakage {
namespace {

constexpr std::size_t draws = 100000;

std::vector<double> sorted_draws(const WeibullLaw& law, double diameter, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::vector<double> strengths(draws);
  for (double& q : strengths)
    q = draw_strength(law, diameter, random);
  std::sort(strengths.begin(), strengths.end());
  return strengths;
}

TEST(Weibull, DrawsFollowTheSurvivalLawForTwoDiameters) {
  const WeibullLaw law{40e6, 2.17, 250e-6};
  for (const double diameter : {100e-6, 150e-6}) {
    SCOPED_TRACE(diameter);
    const std::vector<double> q = sorted_draws(law, diameter, 7);
    // KS statistic against the failure CDF F(q) = 1 − P_s(d, q).
    double statistic = 0.0;
    for (std::size_t k = 0; k < q.size(); ++k) {
      const double model = 1.0 - survival_probability(law, diameter, q[k]);
      const double below = static_cast<double>(k) / draws,
                   above = static_cast<double>(k + 1) / draws;
      statistic = std::max({statistic, std::abs(model - below), std::abs(above - model)});
    }
    // p > 0.01 ⇔ D < 1.628 / √n (the asymptotic Kolmogorov distribution).
    EXPECT_LT(statistic, 1.628 / std::sqrt(static_cast<double>(draws)));
  }
}

TEST(Weibull, AWrongModulusIsDetected) {
  // The test above can fail: draws with m = 2.17 against a law with m = 2.5.
  const WeibullLaw drawn{40e6, 2.17, 250e-6}, other{40e6, 2.5, 250e-6};
  const std::vector<double> q = sorted_draws(drawn, 120e-6, 11);
  double statistic = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double model = 1.0 - survival_probability(other, 120e-6, q[k]);
    statistic = std::max(statistic, std::abs(model - static_cast<double>(k) / draws));
  }
  EXPECT_GT(statistic, 1.628 / std::sqrt(static_cast<double>(draws)));
}

TEST(Weibull, TheMedianScalesAsDiameterToTheMinusThreeOverM) {
  const WeibullLaw law{40e6, 2.17, 250e-6};
  const std::vector<double> small = sorted_draws(law, 90e-6, 3),
                            large = sorted_draws(law, 150e-6, 5);
  const double ratio = small[draws / 2] / large[draws / 2];
  EXPECT_NEAR(ratio, std::pow(150.0 / 90.0, 3.0 / 2.17), 0.01 * ratio);
  // The median itself: P_s = 1/2 at q = q_crit (d0/d)^{3/m} (ln 2)^{1/m}.
  const double median =
      40e6 * std::pow(250.0 / 150.0, 3.0 / 2.17) * std::pow(std::log(2.0), 1.0 / 2.17);
  EXPECT_NEAR(large[draws / 2], median, 0.01 * median);
}

TEST(Weibull, InfiniteCriticalStrengthIsUnbreakableAndKeepsTheSequence) {
  const WeibullLaw unbreakable{INFINITY, 2.17, 250e-6}, finite{40e6, 2.17, 250e-6};
  std::mt19937_64 a(1), b(1);
  EXPECT_TRUE(std::isinf(draw_strength(unbreakable, 100e-6, a)));
  draw_strength(finite, 100e-6, b);
  EXPECT_EQ(a(), b());  // one number consumed either way
  EXPECT_EQ(survival_probability(unbreakable, 100e-6, 1e12), 1.0);
}

}  // namespace
}  // namespace gouge::breakage
