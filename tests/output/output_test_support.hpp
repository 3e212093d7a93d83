#pragma once
// Shared pieces of the output tests: a scratch directory per test, made-up
// snapshots, and finding a Python that can check files independently.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "output/run_file.hpp"

namespace gouge::output::testing {

// A fresh directory under the system's temporary directory, removed after
// the test. The process id keeps parallel ctest processes apart.
class ScratchDirectory {
 public:
  ScratchDirectory() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("gouge-output-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Owning arrays for a made-up snapshot of n particles and m contacts.
struct SnapshotData {
  double time = 0.0;
  std::int64_t step = 0;
  std::vector<std::int64_t> id;
  std::vector<double> position, radius, velocity;
  std::vector<std::int32_t> generation;
  std::vector<double> strength, octahedral_stress, potential_energy;
  std::vector<std::int32_t> material;
  std::vector<std::int64_t> pair;
  std::vector<double> normal_force, tangential_force;

  SnapshotView view() const {
    SnapshotView view;
    view.time = time;
    view.step = step;
    view.id = id;
    view.position.interleaved = position;
    view.radius = radius;
    view.velocity.interleaved = velocity;
    view.generation = generation;
    view.strength = strength;
    view.octahedral_stress = octahedral_stress;
    view.potential_energy = potential_energy;
    view.material = material;
    view.pair = pair;
    view.normal_force = normal_force;
    view.tangential_force = tangential_force;
    view.tangential_components = 3;
    return view;
  }
};

inline SnapshotData make_snapshot(std::size_t particles, std::size_t contacts, unsigned seed,
                                  double time = 0.001, std::int64_t step = 100000) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  SnapshotData data;
  data.time = time;
  data.step = step;
  for (std::size_t k = 0; k < particles; ++k) {
    data.id.push_back(static_cast<std::int64_t>(1000 + 3 * k));
    for (int axis = 0; axis < 3; ++axis)
      data.position.push_back(1e-3 * uniform(random));
    data.radius.push_back(45e-6 + 30e-6 * uniform(random));
    for (int axis = 0; axis < 3; ++axis)
      data.velocity.push_back(0.01 * (uniform(random) - 0.5));
    data.generation.push_back(static_cast<std::int32_t>(k % 3));
    data.strength.push_back(k % 5 == 0 ? std::numeric_limits<double>::infinity()
                                       : 1e8 * uniform(random));
    data.octahedral_stress.push_back(5e7 * uniform(random));
    data.potential_energy.push_back(1e-9 * uniform(random));
    data.material.push_back(static_cast<std::int32_t>(k % 2));
  }
  for (std::size_t c = 0; c < contacts; ++c) {
    data.pair.push_back(data.id[c % particles]);
    data.pair.push_back(data.id[(c * 7 + 1) % particles]);
    data.normal_force.push_back(10.0 * uniform(random));
    for (int axis = 0; axis < 3; ++axis)
      data.tangential_force.push_back(uniform(random) - 0.5);
  }
  return data;
}

inline std::vector<double> make_row(std::size_t columns, std::size_t row) {
  std::vector<double> values(columns);
  for (std::size_t c = 0; c < columns; ++c) {
    values[c] = static_cast<double>(row) + 0.001 * static_cast<double>(c);
  }
  return values;
}

// Runs a shell command, returning its exit status and what it printed
// (stdout and stderr together).
struct CommandResult {
  int status = -1;
  std::string output;
};
inline CommandResult run_command(const std::string& command,
                                 const std::filesystem::path& output_file) {
  CommandResult result;
  const int raw = std::system((command + " >" + output_file.string() + " 2>&1").c_str());
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(output_file);
  std::stringstream text;
  text << in.rdbuf();
  result.output = text.str();
  return result;
}

// A Python 3 interpreter that can import `modules` (e.g. "h5py, numpy"), or
// nothing. The one on PATH comes first; Debian's /usr/bin/python3 is where
// python3-h5py lives when PATH points at another Python (pyenv).
inline std::optional<std::string> find_python(const std::string& modules) {
  for (const char* candidate : {"python3", "/usr/bin/python3"}) {
    const std::string command =
        std::string(candidate) + " -c 'import " + modules + "' >/dev/null 2>&1";
    const int raw = std::system(command.c_str());
    if (WIFEXITED(raw) && WEXITSTATUS(raw) == 0) return std::string(candidate);
  }
  return std::nullopt;
}

}  // namespace gouge::output::testing
