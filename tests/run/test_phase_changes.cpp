// What a run carries across its phase changes, at which it may rebuild the
// simulation with another law (Run::enter).
//
// Friction dissipates: in the energy budget its total never falls. The budget
// finds it as the remainder of the contacts' work (Simulation::energy_budget),
// so anything else that changes the stored elastic energy shows as friction
// unless it is rebased. Compacting with a softer modulus than shearing is one
// such change: at compaction → settling the run rebuilds the simulation with
// material.youngs_modulus (Run::enter), and the same overlaps and springs then
// hold E*_new / E*_old times the energy (here 65/20). Without the rebase the
// friction total falls by about twice the elastic energy at that row.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "run_case.hpp"

namespace gouge::test {
namespace {

TEST(PhaseEnergy, FrictionNeverFallsWhenTheModulusChangesAfterCompaction) {
  const auto directory = fresh_directory("gouge-phase-energy");
  std::vector<std::string> arguments = small_run(directory, 1000, 2);
  arguments.insert(arguments.begin() + 1, {"--set", "loading.compaction_youngs_modulus=20 GPa"});
  const CommandResult result = run_gouge(arguments, directory);
  ASSERT_EQ(result.exit_code, 0) << result.output();

  const output::RunFile file = output::RunFile::open(directory, output::Access::read_only);
  const std::vector<double> phase = file.read_series("phase");
  const std::vector<double> friction = file.read_series("friction_dissipation");
  const std::vector<double> elastic = file.read_series("elastic_energy");
  ASSERT_EQ(phase.size(), friction.size());
  const auto settling = std::find(phase.begin(), phase.end(), 1.0);
  ASSERT_NE(settling, phase.end()) << "no settling rows: the modulus never changed";
  ASSERT_NE(settling, phase.begin());
  // Velocity Verlet's own error moves the remainder by about 1e-9 J here; the
  // missing rebase moved it by -2e-4 J, against a tolerance of a percent of
  // the largest stored energy (a few 1e-6 J).
  const double tolerance = 0.01 * *std::max_element(elastic.begin(), elastic.end());
  ASSERT_GT(tolerance, 0.0);
  for (std::size_t row = 1; row < friction.size(); ++row) {
    EXPECT_GE(friction[row] - friction[row - 1], -tolerance)
        << "row " << row << ", phase " << phase[row - 1] << " -> " << phase[row];
  }
  EXPECT_GT(friction.back(), 0.0);
}

// The summary's speed line splits the kernel's time per grain-step into its
// phases, over the whole session: the split of every simulation the run built
// (compaction, settling, shearing) adds up to the total, less the little the
// steps spend outside the kernel's phases (the servo, the groups' sums), and
// never to more: the forces computed between phases (a new law's, the start's,
// a breakage pass's) count in neither.
TEST(RunSummary, PhaseSplitAddsUpToTheKernelTimeAcrossPhaseChanges) {
  const auto directory = fresh_directory("gouge-phase-split");
  const CommandResult result = run_gouge(small_run(directory, 1000, 2), directory);
  ASSERT_EQ(result.exit_code, 0) << result.output();
  const std::string output = result.output();
  const std::size_t line = output.find(" ns per grain-step in the kernel");
  ASSERT_NE(line, std::string::npos) << output;
  const std::size_t start = output.rfind(": ", line);
  ASSERT_NE(start, std::string::npos);
  double total = 0.0, integrate = 0.0, neighbour = 0.0, force = 0.0, gather = 0.0;
  ASSERT_EQ(std::sscanf(output.c_str() + start,
                        ": %lf ns per grain-step in the kernel (integrate %lf, neighbour %lf, "
                        "force %lf, gather %lf)",
                        &total, &integrate, &neighbour, &force, &gather),
            5)
      << output.substr(start, 200);
  const double split = integrate + neighbour + force + gather;
  EXPECT_GT(split, 0.8 * total) << output.substr(start, 200);
  EXPECT_LT(split, 1.0 * total + 0.2) << output.substr(start, 200);  // printed to 0.1 each
}

}  // namespace
}  // namespace gouge::test
