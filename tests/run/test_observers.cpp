// The observers of a run read the contacts of the last force pass: with a
// series row due at every step, a run passes the compaction → settling →
// shearing changes, the last of which rebuilds the simulation with the
// shearing friction (Run::enter), and every row of the settling and sheared
// layer sees its contacts, the row of the change itself included.

#include <gtest/gtest.h>

#include <algorithm>

#include "run_case.hpp"

namespace gouge::test {
namespace {

TEST(Observers, ARowAtEveryStepSeesTheContactsAcrossPhaseChanges) {
  const auto directory = fresh_directory("gouge-observers");
  std::vector<std::string> arguments = small_run(directory, 300, 2);
  std::replace(arguments.begin(), arguments.end(), std::string("run.series_every=100"),
               std::string("run.series_every=1"));
  const CommandResult result = run_gouge(arguments, directory);
  ASSERT_EQ(result.exit_code, 0) << result.output();

  const output::RunFile file = output::RunFile::open(directory, output::Access::read_only);
  const std::vector<double> phase = file.read_series("phase");
  const std::vector<double> coordination = file.read_series("coordination");
  ASSERT_EQ(phase.size(), coordination.size());
  // Phases 0 (compaction), 1 (settling), 2 (shearing) all present, one row per step.
  EXPECT_GE(std::count(phase.begin(), phase.end(), 2.0), 300);
  std::size_t shearing_rows = 0;
  for (std::size_t row = 0; row < phase.size(); ++row) {
    if (phase[row] < 1.0) continue;  // the compaction starts from a loose packing
    EXPECT_GT(coordination[row], 1.0) << "row " << row << ", phase " << phase[row];
    shearing_rows += phase[row] == 2.0 ? 1 : 0;
  }
  EXPECT_GT(shearing_rows, 0u);
}

}  // namespace
}  // namespace gouge::test
