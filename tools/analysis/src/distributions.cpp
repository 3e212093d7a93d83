// Size and contact-force distributions of the snapshots (distributions.hpp).
#include "distributions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace gouge::analysis::detail {

namespace {

constexpr int plate_material = 2;  // run/shear_cell: 0 grain, 1 fragment, 2 plate sphere
constexpr std::size_t diameter_points = 40, force_points = 40, fit_points = 16;
// Forces below this fraction of the largest are left off the log axis: the
// weakest contacts are numerical grazes, and they would stretch it by decades.
constexpr double weakest_force_fraction = 1e-4;

// What one snapshot contributes: free particles' diameters and grain–grain forces.
struct SnapshotData {
  std::vector<double> diameters, normal, tangential;
  std::size_t grains = 0;
};

SnapshotData read_snapshot(const output::RunFile& file, int index) {
  const output::Snapshot snapshot = file.read_snapshot(index);
  SnapshotData data;
  std::unordered_set<std::int64_t> plates;
  for (std::size_t k = 0; k < snapshot.id.size(); ++k) {
    if (!snapshot.material.empty() && snapshot.material[k] == plate_material) {
      plates.insert(snapshot.id[k]);
      continue;
    }
    data.diameters.push_back(2.0 * snapshot.radius[k]);
  }
  data.grains = data.diameters.size();
  const int components = snapshot.tangential_components;
  for (std::size_t c = 0; c < snapshot.normal_force.size(); ++c) {
    if (plates.contains(snapshot.pair[2 * c]) || plates.contains(snapshot.pair[2 * c + 1]))
      continue;
    data.normal.push_back(snapshot.normal_force[c]);
    if (snapshot.tangential_force.empty()) continue;
    double square = 0.0;
    for (int d = 0; d < components; ++d) {
      const double f = snapshot.tangential_force[c * static_cast<std::size_t>(components) +
                                                 static_cast<std::size_t>(d)];
      square += f * f;
    }
    data.tangential.push_back(std::sqrt(square));
  }
  return data;
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (double v : values)
    sum += v;
  return sum / static_cast<double>(values.size());
}

std::vector<double> force_edges(double largest) {
  if (!(largest > 0.0)) return {};
  return log_spaced(largest * weakest_force_fraction, largest, force_points);
}

void append(std::vector<double>& to, const std::vector<double>& values) {
  to.insert(to.end(), values.begin(), values.end());
}

}  // namespace

Distributions snapshot_distributions(const RunInput& input, const AnalysisSettings& settings) {
  Distributions result;
  result.time = input.snapshot_time;
  // Two passes so that every snapshot is evaluated on the same axes: the first finds the
  // ranges, the second counts. Snapshots are read one at a time (a paper run has many).
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  double largest_normal = 0.0, largest_tangential = 0.0;
  for (int index : input.snapshot_index) {
    const SnapshotData data = read_snapshot(input.file, index);
    for (double d : data.diameters) {
      smallest = std::min(smallest, d);
      largest = std::max(largest, d);
    }
    for (double f : data.normal)
      largest_normal = std::max(largest_normal, f);
    for (double f : data.tangential)
      largest_tangential = std::max(largest_tangential, f);
  }
  if (input.snapshot_index.empty()) return result;
  result.diameter = log_spaced(smallest, largest, diameter_points);
  result.normal_edges = force_edges(largest_normal);
  result.tangential_edges = force_edges(largest_tangential);
  const double original_smallest = input.config.sample.diameter_min;
  for (int index : input.snapshot_index) {
    const SnapshotData data = read_snapshot(input.file, index);
    append(result.size_cumulative, cumulative_count(data.diameters, result.diameter));
    const double present = *std::min_element(data.diameters.begin(), data.diameters.end());
    const double lower = settings.psd_fit_min > 0.0 ? settings.psd_fit_min : present;
    const double upper = settings.psd_fit_max > 0.0 ? settings.psd_fit_max : original_smallest;
    result.fits.push_back(fit_cumulative_power_law(data.diameters, lower, upper, fit_points));
    append(result.normal_cumulative, cumulative_count(data.normal, result.normal_edges));
    append(result.tangential_cumulative,
           cumulative_count(data.tangential, result.tangential_edges));
    result.mean_normal.push_back(mean(data.normal));
    result.mean_tangential.push_back(mean(data.tangential));
    result.coordination.push_back(data.grains == 0 ? 0.0
                                                   : 2.0 * static_cast<double>(data.normal.size()) /
                                                         static_cast<double>(data.grains));
  }
  return result;
}

}  // namespace gouge::analysis::detail
