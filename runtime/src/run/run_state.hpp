#pragma once
// What a run carries besides the kernel state: its phase, where shearing
// started, how much it has written, and its random generator. A checkpoint
// holds this, the kernel state (kernel_checkpoint.hpp) and the configuration
// text, so `gouge run --resume` continues bit for bit.

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>

#include "gouge/state.hpp"
#include "run/phase.hpp"

namespace gouge::run {

struct RunState {
  Phase phase = Phase::compaction;
  std::int64_t phase_start_step = 0;      // step at which the phase began
  double shear_start_time = 0.0;          // s, simulated time when shearing began
  std::int64_t shear_start_step = 0;      // step at which shearing began
  double shear_start_displacement = 0.0;  // m, bottom plate's x displacement then
  double initial_thickness = 0.0;         // m, plate centre to centre at the start
  std::int64_t series_rows = 0;           // rows written to the series
  std::int64_t breakage_events = 0;       // events written
  std::int64_t broken = 0;                // grains broken so far
  std::int64_t breaks_given_up = 0;       // breaks given up so far: they would add energy
  std::int64_t breaks_unconverged = 0;    // breaks taken so far, projection not converged
  std::int64_t breaks_waiting = 0;        // grains waiting at the last pass (not cumulative)
  double breakage_dissipation = 0.0;      // J, kinetic + elastic energy the passes removed
  double reference_radius = 0.0;          // m, the smallest grain at the start (the dt scale)
  std::mt19937_64 random;                 // every draw after the sample's (breakage)
};

// The checkpoint of a run: RUN_DIR/checkpoint.h5.
struct RunCheckpoint {
  std::string config;  // the resolved configuration, TOML
  RunState run;
  KernelState kernel;
};

// Writes atomically (temporary file, fsync, rename): a crash leaves the previous one.
void write_run_checkpoint(const std::filesystem::path& path, const std::string& config,
                          const RunState& run, const KernelState& kernel);
// Throws output::OutputError naming the file and entry when it cannot be read.
RunCheckpoint read_run_checkpoint(const std::filesystem::path& path);

}  // namespace gouge::run
