#pragma once
// The sweep's table: one row per finished run from its summary.json (the
// analysis `gouge run` did at its end), written as SWEEP_DIR/aggregate.csv
// (SI units, for programs) and SWEEP_DIR/aggregate.md (for people), and the
// sweep plots (tools/plot_sweep.py: paper Figs. 6, 7 and 8).

#include <filesystem>
#include <string>
#include <vector>

#include "gouge/jobs/manifest.hpp"

namespace gouge::jobs {

struct AggregateReport {
  std::size_t rows = 0, missing = 0;  // runs aggregated; done runs without a summary
  std::filesystem::path csv, markdown;
};

AggregateReport aggregate(const std::filesystem::path& sweep_directory, const Manifest& manifest);

// Runs tools/plot_sweep.py on the sweep directory; false when Python or the script fails.
bool draw_sweep_plots(const std::filesystem::path& sweep_directory);

}  // namespace gouge::jobs
