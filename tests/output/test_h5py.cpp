// An independent reader: h5py opens what gouge wrote and finds the layout the
// run file promises (names, shapes, types, attributes). Skipped without a
// Python that has h5py (Debian: python3-h5py).

#include <gtest/gtest.h>

#include <bit>
#include <fstream>
#include <limits>

#include "output/checkpoint.hpp"
#include "output/run_file.hpp"
#include "output_test_support.hpp"

namespace gouge::output {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDirectory;

constexpr const char* check_run_script = R"(
import sys
import h5py
import numpy as np

run = h5py.File(sys.argv[1], "r")
def attribute(group, name):
    value = group.attrs[name]
    return value.decode() if isinstance(value, bytes) else value
assert attribute(run, "format") == "gouge-run", attribute(run, "format")
assert int(run.attrs["format_version"]) == 1
assert attribute(run, "config").startswith("[run]")
columns = [c.decode() if isinstance(c, bytes) else c for c in run["series"].attrs["columns"]]
assert columns[0] == "time" and columns[-1] == "phase" and len(columns) == 23, columns
for name in columns:
    column = run["series"][name]
    assert column.dtype == np.float64 and column.shape == (25,), (name, column.shape)
    assert column.maxshape == (None,), column.maxshape
assert np.array_equal(run["series/time"][:], np.arange(25.0))

snapshot = run["snapshots/000001"]
assert float(snapshot.attrs["time"]) == 0.5 and int(snapshot.attrs["step"]) == 50
n, m = 120, 200
expected = {"id": ((n,), np.int64), "position": ((n, 3), np.float64), "radius": ((n,), np.float64),
            "velocity": ((n, 3), np.float64), "generation": ((n,), np.int32),
            "strength": ((n,), np.float64), "octahedral_stress": ((n,), np.float64),
            "potential_energy": ((n,), np.float64), "material": ((n,), np.int32),
            "pair": ((m, 2), np.int64), "normal_force": ((m,), np.float64),
            "tangential_force": ((m, 3), np.float64)}
for name, (shape, dtype) in expected.items():
    dataset = snapshot[name]
    assert dataset.shape == shape and dataset.dtype == dtype, (name, dataset.shape, dataset.dtype)
assert set(snapshot.keys()) == set(expected), sorted(snapshot.keys())
assert snapshot["id"][0] == 1000 and snapshot["id"][1] == 1003
assert np.isinf(snapshot["strength"][0])

events = run["events/breakage"]
for name, shape in {"time": (3,), "step": (3,), "parent_id": (3,), "parent_diameter": (3,),
                    "q": (3,), "strength": (3,), "fragment_ids": (3, 4), "position": (3, 3)}.items():
    assert events[name].shape == shape, (name, events[name].shape)
assert list(events["fragment_ids"][2]) == [20, 21, 22, 23]

checkpoint = h5py.File(sys.argv[2], "r")
assert attribute(checkpoint, "format") == "gouge-checkpoint"
bits = checkpoint["state/x"][:].view(np.uint64)
assert [hex(b) for b in bits] == ["0xfff8dead0000beef", "0x8000000000000000", "0x1"], [hex(b) for b in bits]
assert int(checkpoint["rng"].attrs["draws"]) == 3
print("ok")
)";

TEST(H5py, ReadsTheRunFileAndCheckpointAsDocumented) {
  const std::optional<std::string> python = testing::find_python("h5py, numpy");
  if (!python) {
    GTEST_SKIP() << "no python3 with h5py and numpy (Debian: apt-get install python3-h5py)";
  }
  ScratchDirectory scratch;
  {
    RunFileSettings settings;
    settings.config = "[run]\nseed = 1\n";
    RunFile run = RunFile::create(scratch.path(), settings);
    for (size_t row = 0; row < 25; ++row)
      run.append_row(testing::make_row(23, row));
    run.write_snapshot(testing::make_snapshot(120, 200, 1, 0.5, 50).view());
    for (int k = 0; k < 3; ++k) {
      BreakageEvent event;
      event.fragment_ids = {10 * k, 10 * k + 1, 10 * k + 2, 10 * k + 3};
      run.append_breakage(event);
    }
    run.close();
  }
  const fs::path checkpoint = scratch.path() / "checkpoint.h5";
  const std::vector<double> x = {std::bit_cast<double>(std::uint64_t{0xfff8dead0000beef}), -0.0,
                                 std::numeric_limits<double>::denorm_min()};
  Checkpoint::write_atomically(checkpoint, [&](Checkpoint& c) {
    c.put("state/x", std::span<const double>(x));
    c.put_scalar("rng/draws", 3);
  });
  const fs::path script = scratch.path() / "check_run.py";
  std::ofstream(script) << check_run_script;
  const testing::CommandResult result =
      testing::run_command(*python + " " + script.string() + " " +
                               (scratch.path() / "run.h5").string() + " " + checkpoint.string(),
                           scratch.path() / "python.out");
  EXPECT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(result.output, "ok\n");
}

}  // namespace
}  // namespace gouge::output
