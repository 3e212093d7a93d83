#pragma once
// Particle-size distribution: the cumulative number N(>= d) and its fractal
// dimension D, N(>= d) ∝ d^(−D) (paper Eq. 4; Turcotte 1986).

#include <cstddef>
#include <span>
#include <vector>

namespace gouge::analysis {

// n points from lower to upper, equally spaced in log (lower, upper > 0).
std::vector<double> log_spaced(double lower, double upper, std::size_t n);

// N(>= x) for each x of `at`: how many values are at least x.
std::vector<double> cumulative_count(std::span<const double> values, std::span<const double> at);

struct PowerLawFit {
  bool valid = false;               // false: too few distinct points in the range
  double exponent = 0.0;            // D: minus the slope of log N against log d
  double error = 0.0;               // standard error of D from the least-squares fit
  double lower = 0.0, upper = 0.0;  // the fit range
  std::size_t points = 0;           // evaluation points used (those with N > 0)
};

// Least squares of log N(>= d) against log d at `points` log-spaced diameters
// in [lower, upper]. Needs at least three points with N > 0 and two distinct
// values of N.
PowerLawFit fit_cumulative_power_law(std::span<const double> values, double lower, double upper,
                                     std::size_t points = 16);

}  // namespace gouge::analysis
