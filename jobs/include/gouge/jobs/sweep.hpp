#pragma once
// A sweep (DESIGN §7; jobs/README.md): a base configuration and axes, whose
// product is the set of runs. SWEEP.toml:
//
//   [sweep]
//   name = "demo"                 # optional; names the Slurm job
//   base = "base.toml"            # optional: a config file, relative to SWEEP.toml
//   preset = "default"            # the preset under the base (default or paper)
//   [base.sample]                 # optional: config sections inline, on top of `base`
//   grains = 400
//   [axes]                        # key = [values]; default: q_crit 25, 40, 60, 80 MPa, inf
//   "breakage.critical_strength" = ["25 MPa", "40 MPa", "inf"]
//   "run.seed" = [1, 2]
//   [slurm]                       # for --backend slurm
//   partition = "debug"
//   time = "02:00:00"
//   memory = "2G"
//   cpus_per_task = 1
//
// Every run's configuration is built and validated when the sweep is read,
// so a bad sweep is refused (SweepError, exit code 2) before any run starts.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/config.hpp"

namespace gouge::jobs {

class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
inline constexpr int sweep_error_exit_code = 2;

struct Axis {
  std::string key;                  // "section.name"
  std::vector<std::string> values;  // as written on the command line ("25 MPa", "inf", "3")
};

struct SlurmSettings {
  std::string partition;  // empty: the cluster's default
  std::string time = "24:00:00";
  std::string memory = "4G";
  std::int64_t cpus_per_task = 1;
};

// One run of the sweep: its name (its directory under SWEEP_DIR/runs), the
// axis values that make it, and its complete configuration.
struct SweepRun {
  std::string name;
  std::vector<std::pair<std::string, std::string>> values;  // axis key, value
  config::Config config;
};

struct Sweep {
  std::filesystem::path file;
  std::string name;
  std::vector<Axis> axes;
  SlurmSettings slurm;
  std::vector<SweepRun> runs;  // the product of the axes, the last axis fastest
};

// The q_crit values of a sweep without axes (the paper's).
std::vector<std::string> default_strengths();

// Reads, expands and validates SWEEP.toml. Throws SweepError naming the key,
// the value and what is allowed.
Sweep read_sweep(const std::filesystem::path& file);

}  // namespace gouge::jobs
