// Breakage in `gouge run`: with q_crit = inf it is the run without breakage,
// bit for bit; with weak grains it breaks them, and a run killed with SIGKILL
// and resumed (on another thread count) ends bitwise identical to one that ran
// without a break, events included.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "run_case.hpp"

namespace gouge::test {
namespace {

constexpr std::int64_t shear_steps = 6000;

std::vector<std::string> with_breakage(std::vector<std::string> arguments,
                                       const std::string& critical_strength) {
  arguments.insert(
      arguments.end() - 2,
      {"--set", "breakage.enabled=true", "--set", "breakage.start_time=0 s", "--set",
       "breakage.check_every=500", "--set", "breakage.critical_strength=" + critical_strength});
  return arguments;
}

TEST(BreakageRun, InfiniteCriticalStrengthIsTheRunWithoutBreakage) {
  const std::filesystem::path off = fresh_directory("gouge-breakage-off") / "run";
  const std::filesystem::path unbreakable = fresh_directory("gouge-breakage-inf") / "run";
  ASSERT_EQ(run_child(gouge_executable, small_run(off, shear_steps, 2),
                      ChildLogs::combined(off.string() + ".log"))
                .exit_code,
            0);
  const CommandResult result =
      run_child(gouge_executable, with_breakage(small_run(unbreakable, shear_steps, 1), "inf"),
                ChildLogs::combined(unbreakable.string() + ".log"));
  ASSERT_EQ(result.exit_code, 0) << result.output();
  expect_same_run(off, unbreakable);
}

TEST(BreakageRun, KilledAndResumedWithBreakageIsBitwiseIdentical) {
  const std::filesystem::path reference = fresh_directory("gouge-breakage-reference") / "run";
  const CommandResult first =
      run_child(gouge_executable, with_breakage(small_run(reference, shear_steps, 1), "10 MPa"),
                ChildLogs::combined(reference.string() + ".log"));
  ASSERT_EQ(first.exit_code, 0) << first.output();
  const output::RunFile file = output::RunFile::open(reference, output::Access::read_only);
  ASSERT_GT(file.read_series("broken").back(), 0.0) << "no grain broke; the test needs some";
  ASSERT_GT(file.breakage_events(), 0u);
  // The pass's counters: given up and unconverged summed, waiting at the last pass.
  const std::vector<std::string>& columns = file.series_columns();
  for (const std::string column : {"breaks_given_up", "breaks_unconverged", "breaks_waiting"}) {
    ASSERT_NE(std::find(columns.begin(), columns.end(), column), columns.end()) << column;
    for (const double value : file.read_series(column))
      EXPECT_GE(value, 0.0) << column;
  }
  const std::vector<double> given_up = file.read_series("breaks_given_up");
  EXPECT_TRUE(std::is_sorted(given_up.begin(), given_up.end())) << "breaks_given_up decreased";

  const std::filesystem::path directory = fresh_directory("gouge-breakage-killed") / "run";
  const std::vector<std::string> arguments =
      with_breakage(small_run(directory, shear_steps, 2), "10 MPa");
  {
    ChildProcess child(gouge_executable, arguments,
                       ChildLogs::combined(directory.string() + ".log"));
    // Kill it in the shear, after 10 of its checkpoints (every 500 steps).
    ASSERT_TRUE(wait_for_checkpoints(child, directory / "checkpoint.h5", 10))
        << "the run ended before it could be killed";
    child.signal(SIGKILL);
    child.wait();
  }
  std::vector<std::string> resume = arguments;
  resume.push_back("--resume");
  const CommandResult resumed =
      run_child(gouge_executable, resume, ChildLogs::combined(directory.string() + ".log2"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output();
  expect_same_run(reference, directory);
  const output::RunFile a = output::RunFile::open(reference, output::Access::read_only);
  const output::RunFile b = output::RunFile::open(directory, output::Access::read_only);
  const auto x = a.read_breakage_events(), y = b.read_breakage_events();
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    EXPECT_EQ(x[k].parent_id, y[k].parent_id);
    EXPECT_EQ(x[k].step, y[k].step);
    EXPECT_EQ(x[k].fragment_ids, y[k].fragment_ids);
    EXPECT_EQ(x[k].q, y[k].q);
  }
}

}  // namespace
}  // namespace gouge::test
