#pragma once
// The Slurm backend: one job array, one task per unfinished run.
//
// It writes SWEEP_DIR/slurm/array.sh (partition, time, memory and CPUs from
// the sweep's [slurm] table) and slurm/runs.txt (task index → run name, the
// manifest's order), submits it with `sbatch --parsable` and follows it with
// `squeue` until no task is left. Each task runs `gouge run … --resume` like
// the local backend, retries a failure once, and writes its exit code and wall
// seconds to runs/NAME/exit_status, which is what the manifest is updated from (sacct
// needs accounting storage, which many clusters and a one-node test Slurm do
// not have). Running the sweep again follows a submitted array that is still
// queued or running, and otherwise submits only the unfinished runs.
// SIGINT/SIGTERM stop the following, not the jobs.

#include <filesystem>

#include "gouge/jobs/manifest.hpp"
#include "gouge/jobs/sweep.hpp"

namespace gouge::jobs {

struct SlurmRunSettings {
  std::filesystem::path gouge;  // the gouge executable, as the compute nodes see it
  int threads = 0;              // per task; 0: slurm.cpus_per_task
  double poll_seconds = 2.0;
};

// Returns the signal that stopped the following, or 0.
int run_slurm(const std::filesystem::path& sweep_directory, const Sweep& sweep, Manifest& manifest,
              const SlurmRunSettings& settings);

// The array script for the given manifest indices (exposed for tests).
std::string slurm_script(const std::filesystem::path& sweep_directory, const Sweep& sweep,
                         const std::vector<std::size_t>& tasks, const SlurmRunSettings& settings);

}  // namespace gouge::jobs
