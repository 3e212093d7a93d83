#pragma once
// `gouge run [CONFIG.toml] [--set section.key=value]... [-o RUN_DIR] [--threads N] [--resume]`

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gouge::run {

struct RunCommandOptions {
  std::optional<std::string> file;  // TOML on top of the preset
  std::string preset = "default";
  std::vector<std::string> overrides;           // section.key=value
  std::optional<std::string> output_directory;  // -o, replaces run.output_directory
  int threads = 0;                              // --threads, replaces run.threads when > 0
  bool resume = false;
  // Called when the run has finished (exit 0) and analysis.after_run is set: the analysis
  // (`gouge analyze`), which lives above the runtime and so is handed in by the gouge command.
  std::function<void(const std::filesystem::path& run_directory, bool plots)> analyze;
};

// Loads and checks everything, then runs; returns the exit code (driver.hpp).
int run_command(const RunCommandOptions& options);

}  // namespace gouge::run
