#pragma once
// The analysis of one run (DESIGN §6): reads RUN_DIR/run.h5, computes slip
// events, breakage–slip types, size distributions and contact-force
// distributions, and writes RUN_DIR/analysis.h5 (linked into run.h5 as
// /analysis) and RUN_DIR/summary.json. tools/analysis/README.md gives the
// layout of both.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "gouge/analysis/breakage_slip.hpp"
#include "gouge/analysis/slip_events.hpp"

namespace gouge::analysis {

struct AnalysisSettings {
  double window_start = 0.2;  // s of shearing
  double window_end = 0.75;   // s of shearing
  SlipSettings slips;         // threshold 0.01, merge 50 000 steps
  double major_threshold = 0.06;
  double microslip_min = 0.002;
  TypeWindows types;
  double psd_fit_min = 0.0;  // m; 0: the smallest diameter present
  double psd_fit_max = 0.0;  // m; 0: the smallest diameter of the original grains
  // Clip window_end to the end of the run instead of refusing a run that
  // stopped before it (what `gouge run` does when it analyses its own run).
  bool clip_to_run = false;
};

// Reads the analysis keys of a run's configuration ([analysis] section).
AnalysisSettings settings_from_config(const std::string& config_toml);

// What the analysis found, for the caller's message; the files hold it all.
struct AnalysisReport {
  double window_start = 0.0, window_end = 0.0;  // s, as analysed
  std::size_t slips = 0, slips_with_breakage = 0, major_slips = 0;
  std::size_t fragmentation_events = 0;
  double friction_mean = 0.0, thickness_mean = 0.0;
  double recurrence_mean = 0.0, recurrence_deviation = 0.0;
  double fractal_dimension = 0.0;  // NaN when no fit
  std::filesystem::path analysis_file, summary_file;
};

// Throws AnalysisInputError for a run that cannot be analysed (no run.h5, a
// damaged or foreign file, a run too short for the window), before writing
// anything.
AnalysisReport analyze_run(const std::filesystem::path& run_directory,
                           const AnalysisSettings& settings);

class AnalysisInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gouge::analysis
