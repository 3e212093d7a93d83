#pragma once
// `gouge analyze RUN_DIR`: the command-line front of analyze_run, and the
// plots (tools/plot_analysis.py, run with Python).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gouge/analysis/run_analysis.hpp"

namespace CLI {
class App;
}

namespace gouge::analysis {

struct AnalyzeOptions {
  std::string run_directory;
  std::optional<double> threshold, major_threshold, reversal;
  std::optional<std::int64_t> merge_steps;
  std::vector<double> window;  // start, end (s of shearing)
  bool plots = false;
};

// Adds the `analyze` subcommand to the gouge command.
CLI::App* add_analyze_command(CLI::App& app, AnalyzeOptions& options);

// Exit code: 0 done, 2 bad input (nothing written), 1 any other failure.
int run_analyze_command(const AnalyzeOptions& options);

// Analyses a run that `gouge run` has just finished, with its config's settings, the window
// clipped to what the run reached; with plots when `plots`. Prints what it did; returns false
// (after saying why) when the run could not be analysed.
bool analyze_after_run(const std::filesystem::path& run_directory, bool plots);

// Runs tools/plot_analysis.py on the run directory; false when Python or the script fails.
bool draw_plots(const std::filesystem::path& run_directory);

}  // namespace gouge::analysis
