#pragma once
// SWEEP_DIR/manifest.json: every run of a sweep with its state, exit code,
// attempts, timings and log. Rewritten atomically at every change, so a killed
// sweep leaves a manifest that says what had happened up to the kill.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gouge/jobs/sweep.hpp"

namespace gouge::jobs {

enum class RunState { pending, running, done, failed };
std::string_view state_name(RunState state);

struct RunRecord {
  std::string name;
  std::vector<std::pair<std::string, std::string>> values;  // axis key, value
  RunState state = RunState::pending;
  std::optional<int> exit_code;
  int attempts = 0;      // starts in this and earlier invocations
  std::string started;   // UTC, ISO 8601, of the last start
  std::string finished;  // of the last end
  double seconds = 0.0;  // wall time of all attempts
  std::string log_tail;  // the end of the log of a failed run
};

struct Manifest {
  std::string sweep_file, backend;
  std::string slurm_job;  // the array job's id, Slurm backend
  std::vector<RunRecord> runs;
};

std::filesystem::path manifest_path(const std::filesystem::path& sweep_directory);
std::filesystem::path run_directory(const std::filesystem::path& sweep_directory,
                                    const std::string& run_name);
std::filesystem::path log_path(const std::filesystem::path& sweep_directory,
                               const std::string& run_name);

// A fresh manifest for the sweep's runs, all pending.
Manifest new_manifest(const Sweep& sweep, std::string_view backend);
// Reads SWEEP_DIR/manifest.json; nothing when there is none. Throws SweepError for one
// that does not parse.
std::optional<Manifest> read_manifest(const std::filesystem::path& sweep_directory);
void write_manifest(const std::filesystem::path& sweep_directory, const Manifest& manifest);

// The status table `gouge sweep status` prints.
std::string status_table(const Manifest& manifest);

// Now, UTC, ISO 8601 to the second.
std::string utc_now();
// The last `lines` lines of a file (empty when it cannot be read).
std::string file_tail(const std::filesystem::path& file, std::size_t lines);

}  // namespace gouge::jobs
