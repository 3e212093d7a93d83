#pragma once
// Internal: what the analysis reads of a run, checked, on the shear clock.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "config/config.hpp"
#include "gouge/analysis/run_analysis.hpp"
#include "output/run_file.hpp"

namespace gouge::analysis::detail {

struct RunInput {
  output::RunFile file;
  config::Config config{};
  double shear_start_time = 0.0;                // s on the run's clock when shearing began
  double run_end = 0.0;                         // s of shearing the run reached
  double window_start = 0.0, window_end = 0.0;  // s of shearing, as analysed
  // Series rows inside the window (time in s of shearing).
  std::vector<double> time{}, friction{}, thickness{}, elastic_energy{}, kinetic_energy{};
  std::vector<double> mean_normal_force{}, mean_tangential_force{}, coordination{};
  std::vector<std::int64_t> step{};
  // Broken grains inside the window, in time order.
  std::vector<double> breakage_time{};
  std::vector<std::int64_t> breakage_step{};
  std::int64_t broken_total = 0;
  // Snapshots taken while shearing: their index in run.h5 and shear time.
  std::vector<int> snapshot_index{};
  std::vector<double> snapshot_time{};

  SeriesView series() const {
    return {time, step, friction, thickness, elastic_energy, kinetic_energy};
  }
};

// Throws AnalysisInputError naming the file and the problem.
RunInput read_run(const std::filesystem::path& run_directory, const AnalysisSettings& settings);

}  // namespace gouge::analysis::detail
