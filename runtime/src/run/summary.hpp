#pragma once
// What `gouge run` prints at the end: the layer's steady friction, its
// thickness and dilation, how well the stress was held, the stick-slip drops,
// the speed with its phase split and where the files are. Computed from the
// run file's series, so a resumed run summarises all of it.

#include <cstdint>
#include <cstdio>
#include <filesystem>

#include "config/config.hpp"
#include "gouge/simulation.hpp"

namespace gouge::run {

struct RunTimes {
  double kernel_seconds = 0.0;    // wall time in Simulation::run/step, this session
  double output_seconds = 0.0;    // wall time in series, snapshots and checkpoints
  double breakage_seconds = 0.0;  // wall time in breakage passes
  std::int64_t steps = 0;         // steps taken in this session
  std::int64_t grains = 0;
  PhaseTimes
      phases;  // the kernel's split of kernel_seconds: this session's steps, in every Simulation
};

// The steady-state figures of a finished run's series.
struct ShearSummary {
  std::size_t rows = 0;             // series rows while shearing
  double steady_friction = 0.0;     // mean μ over the second half of the shear
  double friction_deviation = 0.0;  // its standard deviation
  double start_thickness = 0.0;     // m, when shearing began
  double steady_thickness = 0.0;    // m, mean over the second half
  double peak_thickness = 0.0;      // m, largest while shearing
  double late_stress = 0.0;         // Pa, mean normal stress over the last 10% of the shear
  std::int64_t friction_drops = 0;  // drops of μ by more than drop_threshold (stick-slip)
  double largest_drop = 0.0;        // the largest drop of μ, peak to following trough
};
// A friction drop counts when μ falls by more than this from a peak before rising again.
inline constexpr double drop_threshold = 0.01;

// From the series columns time-ordered; phase 2 rows are the shear.
ShearSummary summarise_shear(const std::vector<double>& phase, const std::vector<double>& friction,
                             const std::vector<double>& thickness,
                             const std::vector<double>& normal_stress);

void print_summary(std::FILE* log, const std::filesystem::path& directory,
                   const config::Config& config, const RunTimes& times);

}  // namespace gouge::run
