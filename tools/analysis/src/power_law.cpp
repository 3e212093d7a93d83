// Cumulative counts and the least-squares power-law fit of a size
// distribution (power_law.hpp).
#include "gouge/analysis/power_law.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::analysis {

std::vector<double> log_spaced(double lower, double upper, std::size_t n) {
  std::vector<double> points(n);
  if (n == 1) points[0] = lower;
  const double ratio = n > 1 ? std::log(upper / lower) / static_cast<double>(n - 1) : 0.0;
  for (std::size_t k = 0; k < n; ++k)
    points[k] = lower * std::exp(ratio * static_cast<double>(k));
  if (n > 1) points.back() = upper;
  return points;
}

std::vector<double> cumulative_count(std::span<const double> values, std::span<const double> at) {
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> counts;
  counts.reserve(at.size());
  for (double x : at) {
    auto first = std::lower_bound(sorted.begin(), sorted.end(), x);
    counts.push_back(static_cast<double>(sorted.end() - first));
  }
  return counts;
}

PowerLawFit fit_cumulative_power_law(std::span<const double> values, double lower, double upper,
                                     std::size_t points) {
  PowerLawFit fit;
  fit.lower = lower;
  fit.upper = upper;
  if (!(lower > 0.0) || !(upper > lower) || points < 3) return fit;
  const std::vector<double> diameters = log_spaced(lower, upper, points);
  const std::vector<double> counts = cumulative_count(values, diameters);
  // Ordinary least squares of y = log N on x = log d: slope = Sxy / Sxx,
  // standard error = sqrt(residual / (n − 2) / Sxx).
  std::vector<double> x, y;
  for (std::size_t k = 0; k < points; ++k)
    if (counts[k] > 0.0) {
      x.push_back(std::log(diameters[k]));
      y.push_back(std::log(counts[k]));
    }
  const std::size_t n = x.size();
  fit.points = n;
  if (n < 3 || counts.front() == counts[n - 1]) return fit;
  double mean_x = 0.0, mean_y = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    mean_x += x[k];
    mean_y += y[k];
  }
  mean_x /= static_cast<double>(n);
  mean_y /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mean_x) * (x[k] - mean_x);
    sxy += (x[k] - mean_x) * (y[k] - mean_y);
  }
  const double slope = sxy / sxx;
  double residual = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = y[k] - (mean_y + slope * (x[k] - mean_x));
    residual += r * r;
  }
  fit.valid = true;
  fit.exponent = -slope;
  fit.error = std::sqrt(residual / static_cast<double>(n - 2) / sxx);
  return fit;
}

}  // namespace gouge::analysis
