// How long the output layer takes for what a run does often: one series row,
// a flush, a shear8k-sized snapshot, a checkpoint. Not a test (timings vary
// by machine and by 40% between processes here); run it by hand:
//   build/.../tests/output/gouge-output-speed [directory]

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "output/checkpoint.hpp"
#include "output/run_file.hpp"
#include "output_test_support.hpp"

namespace fs = std::filesystem;
using namespace gouge::output;

namespace {

// Median of `repeats` timings of `body`, in seconds.
double median_seconds(int repeats, const std::function<void()>& body) {
  std::vector<double> seconds;
  for (int k = 0; k < repeats; ++k) {
    const auto start = std::chrono::steady_clock::now();
    body();
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  return seconds[seconds.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path base =
      argc > 1 ? fs::path(argv[1])
               : fs::temp_directory_path() / ("gouge-output-speed-" + std::to_string(::getpid()));
  fs::remove_all(base);
  const std::vector<double> row = testing::make_row(23, 1);

  {
    RunFile run = RunFile::create(base / "rows", RunFileSettings{});
    const int rows = 1000000;
    const double total = median_seconds(1, [&] {
      for (int k = 0; k < rows; ++k)
        run.append_row(row);
      run.flush();
    });
    std::printf("series row, buffered (flush every 4096 rows): %8.1f ns per row\n",
                1e9 * total / rows);
  }
  {
    RunFile run = RunFile::create(base / "flushed", RunFileSettings{});
    const double one = median_seconds(2001, [&] {
      run.append_row(row);
      run.flush();
    });
    std::printf("series row + flush (H5Fflush, no fsync):     %8.1f us per row\n", 1e6 * one);
    const double synced = median_seconds(101, [&] {
      run.append_row(row);
      run.sync();
    });
    std::printf("series row + sync (fsync):                   %8.1f us per row\n", 1e6 * synced);
  }
  const testing::SnapshotData snapshot = testing::make_snapshot(8000, 21400, 1);
  for (int level : {4, 1, 0}) {
    RunFileSettings settings;
    settings.snapshot_compression_level = level;
    const fs::path directory = base / ("snapshots" + std::to_string(level));
    RunFile run = RunFile::create(directory, settings);
    const int repeats = 21;
    const double seconds = median_seconds(repeats, [&] { run.write_snapshot(snapshot.view()); });
    run.close();
    std::printf(
        "snapshot of 8000 particles, 21400 contacts, deflate %d: %6.1f ms, %5.2f MB each "
        "(XDMF rewrite and fsync included)\n",
        level, 1e3 * seconds,
        static_cast<double>(fs::file_size(directory / "run.h5")) / repeats / 1e6);
  }
  {
    // About shear8k's state: 8726 particles × 24 arrays, 29350 pairs × 10.
    std::vector<double> particle_array(8726, 1.0 / 3.0), pair_array(29350, 2.0 / 3.0);
    const fs::path path = base / "checkpoint.h5";
    const double seconds = median_seconds(11, [&] {
      Checkpoint::write_atomically(path, [&](Checkpoint& checkpoint) {
        for (int a = 0; a < 24; ++a) {
          checkpoint.put("particles/a" + std::to_string(a),
                         std::span<const double>(particle_array));
        }
        for (int a = 0; a < 10; ++a) {
          checkpoint.put("pairs/a" + std::to_string(a), std::span<const double>(pair_array));
        }
        checkpoint.put_scalar("step", std::int64_t{1});
      });
    });
    std::printf("checkpoint of %.1f MB (atomic: fsync, rename, fsync dir): %6.1f ms\n",
                static_cast<double>(fs::file_size(path)) / 1e6, 1e3 * seconds);
  }
  fs::remove_all(base);
}
