#pragma once
// `gouge run`: prepare, confine and shear a gouge layer (DESIGN §4), writing
// RUN_DIR/run.h5 (+ run.xmf for ParaView), RUN_DIR/config.toml (the resolved
// configuration) and RUN_DIR/checkpoint.h5.
//
// The run is a sequence of phases (phase.hpp). Between chunks of steps the
// driver writes series rows (every run.series_every steps), snapshots (every
// run.snapshot_every), checkpoints (every run.checkpoint_every and when
// SIGINT/SIGTERM arrive), checks for blow-ups and updates the progress line.
// None of it changes the trajectory, and every decision is taken at a step
// number fixed by the configuration, so a resumed run continues bit for bit.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "config/config.hpp"

namespace gouge::run {

// Exit codes besides 0 (done) and config::config_error_exit_code (2).
inline constexpr int run_error_exit_code = 1;   // an error the run cannot go on from
inline constexpr int blow_up_exit_code = 3;     // the simulation blew up (message says why)
inline constexpr int compaction_exit_code = 4;  // the target stress was not reached
// Interrupted by signal s: 128 + s (130 for SIGINT, 143 for SIGTERM), after a checkpoint.

// Where the wall time of a run went (this process only), for benchmarks.
struct RunReport {
  double loop_seconds = 0.0;      // the step loop: steps and every output inside it
  double kernel_seconds = 0.0;    // of which stepping the simulation
  double output_seconds = 0.0;    // of which series, snapshots and checkpoints
  double breakage_seconds = 0.0;  // of which breakage passes
  std::int64_t steps = 0;         // steps taken
  std::int64_t broken = 0;        // grains broken, in the whole run
  std::int64_t grains = 0;
};

struct RunRequest {
  config::Config config;  // resolved and validated
  std::filesystem::path directory;
  int threads = 0;      // replaces run.threads when > 0
  bool resume = false;  // continue from RUN_DIR/checkpoint.h5
  std::FILE* log = stdout;
  bool terminal = false;        // a live progress line instead of plain ones
  RunReport* report = nullptr;  // filled at the end when given
};

// Runs to the end (or until interrupted) and returns the exit code.
int run_shear_cell(const RunRequest& request);

// The files of a run directory.
std::filesystem::path config_path(const std::filesystem::path& directory);
std::filesystem::path checkpoint_path(const std::filesystem::path& directory);

}  // namespace gouge::run
