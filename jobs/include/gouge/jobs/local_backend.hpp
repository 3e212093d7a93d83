#pragma once
// The local backend: runs a sweep's unfinished runs as `gouge run` child
// processes, `jobs` at a time with `threads` threads each.
//
// Each run is `gouge run runs/NAME/config.toml -o runs/NAME --resume`, its
// output appended to runs/NAME/log.txt, so a run interrupted earlier continues
// from its checkpoint and a finished run is never started again. A run that
// fails is started once more; if it fails again it is reported (state failed,
// with the tail of its log) and the others go on. SIGINT or SIGTERM to the
// sweep is passed to the running children, which checkpoint and stop; they
// are left pending for the next invocation.

#include <filesystem>

#include "gouge/jobs/manifest.hpp"

namespace gouge::jobs {

struct LocalSettings {
  int jobs = 0;                 // 0: as many as cores (at most the number of runs)
  int threads = 0;              // per run; 0: cores / jobs
  std::filesystem::path gouge;  // the gouge executable
};

// jobs × threads for `runs` runs on `cores` cores (DESIGN §7): on two cores two runs at a
// time with one thread each, unless a single run is left, which gets both.
std::pair<int, int> local_sizing(int runs, int cores, int jobs, int threads);

// Runs what is unfinished, updating the manifest as runs start and end. Returns the signal
// number that interrupted it, or 0.
int run_local(const std::filesystem::path& sweep_directory, Manifest& manifest,
              const LocalSettings& settings);

}  // namespace gouge::jobs
