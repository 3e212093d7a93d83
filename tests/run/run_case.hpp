#pragma once
// A small shear-cell run for the command-level tests: 300 grains in a 1.5 mm
// period, compacted, settled and sheared for a few thousand steps (about a
// second), writing often so that kills land between many checkpoints.

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "fresh_directory.hpp"
#include "output/run_file.hpp"
#include "run/run_state.hpp"

namespace gouge::test {

inline const std::string gouge_executable = GOUGE_EXECUTABLE;

inline std::vector<std::string> small_run(const std::filesystem::path& directory,
                                          std::int64_t shear_steps, int threads) {
  return {"run",
          "--set",
          "sample.grains=300",
          "--set",
          "sample.length=1.5 mm",
          "--set",
          "sample.thickness=0.5 mm",
          "--set",
          "loading.compaction_settle_steps=2000",
          "--set",
          "run.steps=" + std::to_string(shear_steps),
          "--set",
          "run.series_every=100",
          "--set",
          "run.snapshot_every=2000",
          "--set",
          "run.checkpoint_every=500",
          "--threads",
          std::to_string(threads),
          "-o",
          directory.string()};
}

// `gouge` with these arguments in a child process, its output logged beside
// the run's directory (DIRECTORY.log).
inline CommandResult run_gouge(const std::vector<std::string>& arguments,
                               const std::filesystem::path& directory) {
  return run_child(gouge_executable, arguments, ChildLogs::combined(directory.string() + ".log"));
}

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Every series column, the last snapshot's particles and the final kernel state, bit for bit.
inline void expect_same_run(const std::filesystem::path& a, const std::filesystem::path& b) {
  const output::RunFile first = output::RunFile::open(a, output::Access::read_only);
  const output::RunFile second = output::RunFile::open(b, output::Access::read_only);
  ASSERT_EQ(first.series_columns(), second.series_columns());
  ASSERT_EQ(first.series_rows(), second.series_rows());
  ASSERT_GT(first.series_rows(), 10u);
  for (const std::string& column : first.series_columns())
    EXPECT_TRUE(same_bits(first.read_series(column), second.read_series(column))) << column;
  ASSERT_EQ(first.snapshots().size(), second.snapshots().size());
  ASSERT_FALSE(first.snapshots().empty());
  const output::Snapshot x = first.read_snapshot(first.snapshots().back().index);
  const output::Snapshot y = second.read_snapshot(second.snapshots().back().index);
  EXPECT_EQ(x.step, y.step);
  EXPECT_EQ(x.id, y.id);
  EXPECT_TRUE(same_bits(x.position, y.position));
  EXPECT_TRUE(same_bits(x.velocity, y.velocity));
  EXPECT_TRUE(same_bits(x.octahedral_stress, y.octahedral_stress));
  EXPECT_TRUE(same_bits(x.normal_force, y.normal_force));

  const run::RunCheckpoint p = run::read_run_checkpoint(a / "checkpoint.h5");
  const run::RunCheckpoint q = run::read_run_checkpoint(b / "checkpoint.h5");
  EXPECT_EQ(p.kernel.step, q.kernel.step);
  EXPECT_EQ(p.kernel.particles.id, q.kernel.particles.id);
  const auto bits = [](const AlignedVector<double>& v) {
    return std::vector<double>(v.begin(), v.end());
  };
  EXPECT_TRUE(same_bits(bits(p.kernel.particles.position_x), bits(q.kernel.particles.position_x)));
  EXPECT_TRUE(same_bits(bits(p.kernel.particles.position_y), bits(q.kernel.particles.position_y)));
  EXPECT_TRUE(same_bits(bits(p.kernel.particles.velocity_z), bits(q.kernel.particles.velocity_z)));
  EXPECT_TRUE(same_bits(bits(p.kernel.particles.angular_velocity_x),
                        bits(q.kernel.particles.angular_velocity_x)));
  EXPECT_TRUE(same_bits(bits(p.kernel.spring_x), bits(q.kernel.spring_x)));
  EXPECT_EQ(p.run.series_rows, q.run.series_rows);
  EXPECT_EQ(p.run.phase, q.run.phase);
}

// Waits until the run has replaced its checkpoint `count` times after the first.
inline bool wait_for_checkpoints(ChildProcess& child, const std::filesystem::path& checkpoint,
                                 int count) {
  std::filesystem::file_time_type last{};
  int seen = 0;
  while (child.running()) {
    std::error_code error;
    const auto time = std::filesystem::last_write_time(checkpoint, error);
    if (!error && time != last) {
      last = time;
      if (++seen > count) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

}  // namespace gouge::test
