#pragma once
// Internal: size and contact-force distributions of the run's snapshots.

#include <vector>

#include "gouge/analysis/power_law.hpp"
#include "run_input.hpp"

namespace gouge::analysis::detail {

struct Distributions {
  std::vector<double> time;                                        // s of shearing, per snapshot
  std::vector<double> diameter;                                    // m, where N(>= d) is evaluated
  std::vector<double> size_cumulative;                             // [snapshots × diameters]
  std::vector<PowerLawFit> fits;                                   // per snapshot
  std::vector<double> normal_edges, tangential_edges;              // N
  std::vector<double> normal_cumulative, tangential_cumulative;    // [snapshots × edges]
  std::vector<double> mean_normal, mean_tangential, coordination;  // per snapshot
};

Distributions snapshot_distributions(const RunInput& input, const AnalysisSettings& settings);

}  // namespace gouge::analysis::detail
