#pragma once
// `gouge sweep SWEEP.toml [-o SWEEP_DIR] [--jobs N] [--threads-per-job T] [--backend local|slurm]`
// and `gouge sweep status SWEEP_DIR` (jobs/README.md).

#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace gouge::jobs {

struct SweepOptions {
  std::string sweep_file;
  std::optional<std::string> output_directory;  // default: sweeps/<sweep name>
  int jobs = 0, threads_per_job = 0;            // 0: sized for the machine
  std::string backend = "local";
  std::string status_directory;  // `gouge sweep status`
};

struct SweepCommands {
  CLI::App* sweep = nullptr;
  CLI::App* status = nullptr;
};
SweepCommands add_sweep_command(CLI::App& app, SweepOptions& options);

// Exit code: 0 every run done, 1 a run failed (the others finished), 2 a bad sweep (nothing
// started), 128 + signal when interrupted.
int run_sweep_command(const SweepOptions& options);
int run_sweep_status_command(const SweepOptions& options);

}  // namespace gouge::jobs
