// Bad input is refused before anything runs (exit 2, one message naming the
// key, the value and what is allowed), and a run that blows up stops with a
// message naming the particle, the step and the likely cause (exit 3),
// keeping the last good checkpoint.

#include <gtest/gtest.h>

#include <fstream>

#include "run/run_state.hpp"
#include "run_case.hpp"

namespace gouge::test {
namespace {

CommandResult gouge(const std::vector<std::string>& arguments, const std::string& name) {
  return run_child(gouge_executable, arguments,
                   ChildLogs::combined(fresh_directory("gouge-errors-log-" + name) / "output.log"));
}

void expect_refused(const CommandResult& result, const std::vector<std::string>& words) {
  EXPECT_EQ(result.exit_code, 2) << result.output();
  for (const std::string& word : words)
    EXPECT_NE(result.output().find(word), std::string::npos) << "'" << word << "' in\n"
                                                             << result.output();
}

TEST(RunErrors, AnExistingOutputDirectoryNeedsResume) {
  const std::filesystem::path directory = fresh_directory("gouge-errors-existing");
  std::ofstream(directory / "something") << "data";
  expect_refused(gouge({"run", "-o", directory.string()}, "existing"),
                 {"run.output_directory", directory.string(), "resume"});
}

TEST(RunErrors, AnUnreadableParticleFileIsRefusedBeforeAnythingIsWritten) {
  const std::filesystem::path directory = fresh_directory("gouge-errors-particles") / "run";
  expect_refused(gouge({"run", "--set", "sample.particle_file=/nonexistent/packing.csv", "-o",
                        directory.string()},
                       "particles"),
                 {"sample.particle_file", "/nonexistent/packing.csv"});
  EXPECT_FALSE(std::filesystem::exists(directory));
}

TEST(RunErrors, AParticleFileWithABadNumberNamesLineAndColumn) {
  const std::filesystem::path directory = fresh_directory("gouge-errors-csv");
  std::ofstream(directory / "bad.csv")
      << "x,y,z,diameter\n1e-4,2e-4,3e-4,1e-4\n1e-4,abc,3e-4,1e-4\n";
  expect_refused(gouge({"run", "--set", "sample.particle_file=" + (directory / "bad.csv").string(),
                        "-o", (directory / "run").string()},
                       "csv"),
                 {"sample.particle_file", "line 3", "abc"});
}

TEST(RunErrors, TooManyGrainsForTheBox) {
  expect_refused(gouge({"run", "--set", "sample.grains=100000", "-o",
                        (fresh_directory("gouge-errors-grains") / "run").string()},
                       "grains"),
                 {"sample.grains", "100000"});
}

TEST(RunErrors, ATimeStepAboveTheRayleighLimit) {
  expect_refused(gouge({"run", "--set", "integration.time_step=1e-6 s", "-o",
                        (fresh_directory("gouge-errors-dt") / "run").string()},
                       "dt"),
                 {"integration.time_step", "Rayleigh"});
}

TEST(RunErrors, UnknownKeysAndWrongTypes) {
  const std::string directory = (fresh_directory("gouge-errors-keys") / "run").string();
  expect_refused(gouge({"run", "--set", "sample.grain=5", "-o", directory}, "key"),
                 {"sample.grain", "sample.grains"});
  expect_refused(gouge({"run", "--set", "sample.grains=many", "-o", directory}, "type"),
                 {"sample.grains", "many"});
  expect_refused(gouge({"run", "--set", "sample.diameter_min=200 um", "-o", directory}, "range"),
                 {"sample.diameter_min", "sample.diameter_max"});
}

TEST(RunErrors, ResumingWithAnotherConfigurationIsRefused) {
  const std::filesystem::path directory = fresh_directory("gouge-errors-resume") / "run";
  std::vector<std::string> arguments = small_run(directory, 200, 2);
  const CommandResult first = gouge(arguments, "resume-first");
  ASSERT_EQ(first.exit_code, 0) << first.output();
  arguments.insert(arguments.end() - 2, {"--set", "material.grain_friction=0.3", "--resume"});
  expect_refused(gouge(arguments, "resume-second"), {"material.grain_friction", "0.3", "0.5"});
}

TEST(RunErrors, OverlappingGrainsInAParticleFileStopTheRunNamingThem) {
  const std::filesystem::path directory = fresh_directory("gouge-errors-overlap");
  // Two grains of 100 µm whose centres are 50 µm apart: half a radius of overlap.
  std::ofstream(directory / "overlap.csv")
      << "id,x,y,z,diameter\n7,5e-4,3e-4,4e-4,1e-4\n8,5.5e-4,3e-4,4e-4,1e-4\n"
      << "9,1e-3,3e-4,4e-4,1e-4\n";
  const CommandResult result =
      gouge({"run", "--set", "sample.particle_file=" + (directory / "overlap.csv").string(), "-o",
             (directory / "run").string()},
            "overlap");
  EXPECT_EQ(result.exit_code, 3) << result.output();
  for (const std::string word : {"id 7", "id 8", "step 0", "overlap", "likely cause"})
    EXPECT_NE(result.output().find(word), std::string::npos) << word << " in\n" << result.output();
  EXPECT_FALSE(std::filesystem::exists(directory / "run"));
}

TEST(RunErrors, ABlowUpDuringTheRunKeepsTheLastGoodCheckpoint) {
  // A bottom plate sheared at 2000 m/s moves 20 µm a step: the grains in its
  // corrugation are overrun within a few steps of the shear's start.
  const std::filesystem::path directory = fresh_directory("gouge-errors-blowup") / "run";
  std::vector<std::string> arguments = small_run(directory, 2000, 2);
  arguments.insert(arguments.end() - 2, {"--set", "loading.shear_velocity=2000 m/s"});
  const CommandResult result = gouge(arguments, "blowup");
  EXPECT_EQ(result.exit_code, 3) << result.output();
  for (const std::string word :
       {"step", "particles id", "overlap", "likely cause", "shear_velocity"})
    EXPECT_NE(result.output().find(word), std::string::npos) << word << " in\n" << result.output();
  ASSERT_TRUE(std::filesystem::exists(directory / "checkpoint.h5"));
  const run::RunCheckpoint checkpoint = run::read_run_checkpoint(directory / "checkpoint.h5");
  // The checkpoint kept is from before the blow-up and holds a sane state.
  EXPECT_LT(checkpoint.run.phase, run::Phase::finished);
  for (std::size_t p = 0; p < checkpoint.kernel.particles.size(); ++p)
    ASSERT_TRUE(std::isfinite(checkpoint.kernel.particles.velocity_y[p]));
}

}  // namespace
}  // namespace gouge::test
