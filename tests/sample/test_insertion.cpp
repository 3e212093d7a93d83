// Random sequential insertion, checked by brute force (every pair, every face) and against the
// uniform diameter law, never against its own earlier output.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "sample/insertion.hpp"
#include "sample_test_support.hpp"

namespace gouge::sample {
namespace {

using testing::bits;
using testing::contains;

// The paper's grains: 90–150 µm in an 11 mm × 0.8 mm cell.
constexpr double paper_diameter_min = 90e-6;
constexpr double paper_diameter_max = 150e-6;
constexpr double paper_length = 11e-3;
constexpr double paper_width = 0.8e-3;

InsertionRegion region_for(std::int64_t count, double fraction, double length = paper_length,
                           double width = paper_width) {
  const double height = region_height_for_fraction(count, paper_diameter_min, paper_diameter_max,
                                                   length, width, fraction);
  return {length, width, 0.0, height};
}

// Fails on the first pair closer than the sum of radii plus the gap, the periodic image along x
// included (folded with round(), not the library's two-sided shift), and on the first sphere not
// wholly inside in y and z. `tolerance` (m) allows for the last bit of rounding.
void expect_valid_packing(const std::vector<Grain>& grains, const InsertionRegion& region,
                          double gap) {
  const double tolerance = 1e-12 * paper_diameter_max;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const Grain& a = grains[i];
    const double r = 0.5 * a.diameter;
    ASSERT_GE(a.position.x(), 0.0) << i;
    ASSERT_LT(a.position.x(), region.length) << i;
    ASSERT_GE(a.position.y() - r, region.y_low - tolerance) << i;
    ASSERT_LE(a.position.y() + r, region.y_high + tolerance) << i;
    ASSERT_GE(a.position.z() - r, -tolerance) << i;
    ASSERT_LE(a.position.z() + r, region.width + tolerance) << i;
    for (std::size_t j = i + 1; j < grains.size(); ++j) {
      const Grain& b = grains[j];
      Eigen::Vector3d d = a.position - b.position;
      d.x() -= region.length * std::round(d.x() / region.length);
      const double contact = r + 0.5 * b.diameter + gap;
      ASSERT_GE(d.norm(), contact - tolerance)
          << "grains " << i << " and " << j << " overlap by " << contact - d.norm() << " m";
    }
  }
}

double solid_fraction(const std::vector<Grain>& grains, const InsertionRegion& region) {
  double volume = 0.0;
  for (const Grain& grain : grains)
    volume += std::numbers::pi / 6.0 * std::pow(grain.diameter, 3);
  return volume / (region.length * region.width * (region.y_high - region.y_low));
}

TEST(Insertion, NoOverlapsAllInsideCountAndDefaults) {
  const InsertionSettings settings{3000, paper_diameter_min, paper_diameter_max};
  const InsertionRegion region = region_for(settings.count, 0.30);
  std::mt19937_64 random(1);
  const std::vector<Grain> grains = insert_grains(settings, region, random);
  ASSERT_EQ(grains.size(), 3000u);
  for (const Grain& grain : grains) {
    ASSERT_GE(grain.diameter, paper_diameter_min);
    ASSERT_LE(grain.diameter, paper_diameter_max);
    ASSERT_EQ(grain.velocity, Eigen::Vector3d::Zero());
    ASSERT_EQ(grain.kind, "grain");
    ASSERT_EQ(grain.id, -1);
  }
  expect_valid_packing(grains, region, 0.0);
}

// A short period (12 largest diameters) and a positive gap, so many pairs meet across x = 0.
TEST(Insertion, GapAndPeriodicImageAreHonoured) {
  InsertionSettings settings{600, paper_diameter_min, paper_diameter_max};
  settings.gap = 10e-6;
  const InsertionRegion region = region_for(settings.count, 0.20, 12 * paper_diameter_max);
  std::mt19937_64 random(5);
  const std::vector<Grain> grains = insert_grains(settings, region, random);
  expect_valid_packing(grains, region, settings.gap);
  // The image check must have mattered: some pairs are closer through the period than directly.
  int across = 0;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    for (std::size_t j = i + 1; j < grains.size(); ++j) {
      const Eigen::Vector3d d = grains[i].position - grains[j].position;
      const double image_dx = region.length - std::abs(d.x());
      const double image = std::hypot(image_dx, d.y(), d.z());
      if (image < 1.5 * paper_diameter_max && image < d.norm()) ++across;
    }
  }
  EXPECT_GT(across, 20);
}

// Two spheres of diameter d fit in a period of 2.5 d (their centres d to 1.5 d apart both ways);
// a third cannot, however it is tried.
TEST(Insertion, TinyPeriodicRing) {
  constexpr double d = 100e-6;
  const InsertionRegion region{2.5 * d, d, 0.0, d};
  InsertionSettings settings{2, d, d};
  std::mt19937_64 random(11);
  const std::vector<Grain> two = insert_grains(settings, region, random);
  expect_valid_packing(two, region, 0.0);
  const double dx = std::abs(two[0].position.x() - two[1].position.x());
  EXPECT_GE(dx, d);
  EXPECT_GE(region.length - dx, d);

  settings.count = 3;
  settings.max_attempts_per_grain = 10000;
  EXPECT_THROW(insert_grains(settings, region, random), InsertionError);
}

// Kolmogorov–Smirnov against the uniform law on [90, 150] µm (critical value 1.95/√n at a
// significance of 0.001), and z-scores of the mean and the variance.
TEST(Insertion, DiametersFollowTheUniformLaw) {
  const InsertionSettings settings{5000, paper_diameter_min, paper_diameter_max};
  std::mt19937_64 random(99);
  const std::vector<Grain> grains = insert_grains(settings, region_for(5000, 0.15), random);
  const double a = paper_diameter_min;
  const double b = paper_diameter_max;
  const auto n = static_cast<double>(grains.size());

  std::vector<double> diameters;
  for (const Grain& grain : grains)
    diameters.push_back(grain.diameter);
  std::sort(diameters.begin(), diameters.end());
  double distance = 0.0;
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    const double cdf = (diameters[i] - a) / (b - a);
    distance = std::max({distance, std::abs(cdf - static_cast<double>(i) / n),
                         std::abs(static_cast<double>(i + 1) / n - cdf)});
  }
  EXPECT_LT(distance, 1.95 / std::sqrt(n));

  double sum = 0.0;
  for (const double diameter : diameters)
    sum += diameter;
  const double mean = sum / n;
  double squares = 0.0;
  for (const double diameter : diameters)
    squares += (diameter - mean) * (diameter - mean);
  const double variance = squares / (n - 1.0);
  const double sigma2 = (b - a) * (b - a) / 12.0;
  const double mu4 = std::pow(b - a, 4) / 80.0;
  EXPECT_LT(std::abs(mean - 0.5 * (a + b)) / std::sqrt(sigma2 / n), 4.0) << mean;
  EXPECT_LT(std::abs(variance - sigma2) / std::sqrt((mu4 - sigma2 * sigma2) / n), 4.0) << variance;
}

// The documented contract: element i carries the i-th diameter drawn, a + (b - a) u with u the top
// 53 bits of the i-th draw, so the result is in draw order (not largest first).
TEST(Insertion, ResultIsInDrawOrder) {
  const InsertionSettings settings{500, paper_diameter_min, paper_diameter_max};
  std::mt19937_64 random(17);
  const std::vector<Grain> grains = insert_grains(settings, region_for(500, 0.2), random);
  std::mt19937_64 replay(17);
  for (const Grain& grain : grains) {
    const double u = static_cast<double>(replay() >> 11) / 9007199254740992.0;
    ASSERT_EQ(grain.diameter, paper_diameter_min + (paper_diameter_max - paper_diameter_min) * u);
  }
  EXPECT_FALSE(std::is_sorted(grains.begin(), grains.end(), [](const Grain& x, const Grain& y) {
    return x.diameter > y.diameter;
  }));
}

TEST(Insertion, SameSeedSameBitsOtherSeedOtherPacking) {
  const InsertionSettings settings{2000, paper_diameter_min, paper_diameter_max};
  const InsertionRegion region = region_for(2000, 0.3);
  std::mt19937_64 first(42);
  std::mt19937_64 second(42);
  std::mt19937_64 other(43);
  const auto a = insert_grains(settings, region, first);
  const auto b = insert_grains(settings, region, second);
  const auto c = insert_grains(settings, region, other);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_TRUE(testing::same_bits(a[i], b[i])) << i;
  EXPECT_EQ(first(), second()) << "the generators must end in the same state";
  int same = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    same += bits(a[i].position.x()) == bits(c[i].position.x());
  EXPECT_EQ(same, 0);
}

TEST(Insertion, TooManyGrainsThrowInsertionError) {
  InsertionSettings settings{400, paper_diameter_min, paper_diameter_max};
  settings.max_attempts_per_grain = 20000;
  const InsertionRegion region = region_for(400, 0.60, 2e-3, 1e-3);
  std::mt19937_64 random(8);
  try {
    insert_grains(settings, region, random);
    FAIL() << "no InsertionError at a solid fraction of 0.6";
  } catch (const InsertionError& error) {
    const std::string message = error.what();
    EXPECT_LT(error.placed(), 400);
    EXPECT_GT(error.placed(), 100);
    EXPECT_EQ(error.requested(), 400);
    EXPECT_GT(error.solid_fraction(), 0.25);
    EXPECT_LT(error.solid_fraction(), 0.60);
    EXPECT_TRUE(contains(message, "placed " + std::to_string(error.placed()) + " of 400"))
        << message;
    EXPECT_TRUE(contains(message, "solid fraction 0.")) << message;
    EXPECT_TRUE(contains(message, "taller region")) << message;
    EXPECT_TRUE(contains(message, "fewer grains")) << message;
    EXPECT_TRUE(contains(message, "20000 attempts")) << message;
  }
}

std::string invalid_message(const InsertionSettings& settings, const InsertionRegion& region) {
  std::mt19937_64 random(1);
  try {
    insert_grains(settings, region, random);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return {};
}

TEST(Insertion, InvalidArgumentsNameTheValue) {
  const InsertionRegion region{1e-3, 1e-3, 0.0, 1e-3};
  const InsertionSettings good{10, 50e-6, 100e-6};
  auto with = [&](auto change) {
    InsertionSettings settings = good;
    change(settings);
    return invalid_message(settings, region);
  };
  EXPECT_TRUE(contains(with([](auto& s) { s.count = 0; }), "count = 0"));
  EXPECT_TRUE(contains(with([](auto& s) { s.diameter_min = 0.0; }), "diameter_min = 0"));
  EXPECT_TRUE(contains(with([](auto& s) { s.diameter_max = -1e-4; }), "diameter_max = -0.0001"));
  EXPECT_TRUE(contains(with([](auto& s) { s.diameter_min = 2e-4; }), "smaller than diameter_min"));
  EXPECT_TRUE(contains(with([](auto& s) { s.gap = -1e-6; }), "gap = -1e-06"));
  EXPECT_TRUE(
      contains(with([](auto& s) { s.max_attempts_per_grain = 0; }), "max_attempts_per_grain = 0"));

  auto in = [&](InsertionRegion changed) { return invalid_message(good, changed); };
  EXPECT_TRUE(contains(in({1e-3, 1e-3, 0.0, 0.9e-4}), "height"));
  EXPECT_TRUE(contains(in({1e-3, 1e-3, 0.0, 0.9e-4}), "9e-05"));
  EXPECT_TRUE(contains(in({1e-3, 0.9e-4, 0.0, 1e-3}), "width = 9e-05"));
  EXPECT_TRUE(contains(in({0.9e-4, 1e-3, 0.0, 1e-3}), "length = 9e-05"));
  EXPECT_TRUE(contains(in({0.0, 1e-3, 0.0, 1e-3}), "length = 0"));
  // Exactly the largest sphere's size is enough.
  InsertionSettings one = good;
  one.count = 1;
  std::mt19937_64 random(1);
  EXPECT_EQ(insert_grains(one, {100e-6, 100e-6, 0.0, 100e-6}, random).size(), 1u);
}

// E[d³] by Simpson's rule on the uniform density, independent of the closed form.
TEST(RegionHeight, MatchesNumericalMeanCube) {
  const double a = 90e-6;
  const double b = 150e-6;
  constexpr int intervals = 1000;
  const double h = (b - a) / intervals;
  double integral = 0.0;
  for (int i = 0; i <= intervals; ++i) {
    const double weight = (i == 0 || i == intervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    integral += weight * std::pow(a + i * h, 3);
  }
  const double mean_cube = integral * h / 3.0 / (b - a);
  const double expected = 8000 * std::numbers::pi / 6.0 * mean_cube / (0.3 * 11e-3 * 0.8e-3);
  EXPECT_NEAR(region_height_for_fraction(8000, a, b, 11e-3, 0.8e-3, 0.3), expected,
              1e-12 * expected);
  // Equal diameters: E[d³] = a³.
  EXPECT_NEAR(region_height_for_fraction(10, a, a, 1e-3, 1e-3, 0.5),
              10 * std::numbers::pi / 6.0 * a * a * a / (0.5 * 1e-6), 1e-15);
  EXPECT_THROW(region_height_for_fraction(0, a, b, 1e-3, 1e-3, 0.3), std::invalid_argument);
  EXPECT_THROW(region_height_for_fraction(10, b, a, 1e-3, 1e-3, 0.3), std::invalid_argument);
  EXPECT_THROW(region_height_for_fraction(10, a, b, 1e-3, 1e-3, 0.0), std::invalid_argument);
  EXPECT_THROW(region_height_for_fraction(10, a, b, 0.0, 1e-3, 0.3), std::invalid_argument);
}

// The paper's cell at a solid fraction of 0.3: it fills, and the fraction reached is the target
// within the scatter of 8000 diameters (a relative standard error of about 0.5%).
TEST(Insertion, EightThousandGrainsAtFractionPointThree) {
  const InsertionSettings settings{8000, paper_diameter_min, paper_diameter_max};
  const InsertionRegion region = region_for(8000, 0.30);
  std::mt19937_64 random(2024);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Grain> grains = insert_grains(settings, region, random);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  std::cout << "[ timing   ] 8000 grains at solid fraction 0.3 in " << elapsed.count() * 1e3
            << " ms (region height " << (region.y_high - region.y_low) * 1e3 << " mm)\n";
  ASSERT_EQ(grains.size(), 8000u);
  EXPECT_NEAR(solid_fraction(grains, region), 0.30, 0.006);
  expect_valid_packing(grains, region, 0.0);
}

}  // namespace
}  // namespace gouge::sample
