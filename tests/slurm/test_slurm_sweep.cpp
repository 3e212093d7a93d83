// `gouge sweep --backend slurm` against a real single-node Slurm on this machine, started by
// start_slurm.sh (installed first where it is missing) and stopped by stop_slurm.sh. One small
// q_crit sweep is run through Slurm and again through the local backend with the same seeds;
// the two must give bitwise the same series and breakage events, since the backends differ
// only in who starts `gouge run`. Where Slurm cannot be started (no root, no network for the
// packages, GOUGE_SLURM_FORCE_SKIP=1), every test is skipped with start_slurm.sh's output as
// the reason, which ctest reports as skipped, never as a pass.
//
// The sweeps are run once, in SetUpTestSuite, and the tests check what they left: each sweep
// takes a while, and every test looks at the same pair.

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "output/run_file.hpp"

namespace gouge::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string gouge_executable = GOUGE_EXECUTABLE;
const std::string start_script = GOUGE_START_SLURM_SCRIPT;
const std::string stop_script = GOUGE_STOP_SLURM_SCRIPT;

// The sweep: two runs, q_crit 25 MPa (grains break) and inf (none do), short enough for the
// whole test to stay within a few minutes on two cores. The [slurm] memory is far below the
// node's RealMemory (90% of the machine's), which sbatch checks --mem against.
constexpr std::size_t sweep_runs = 2;
const std::string sweep_file_text = R"(# tests/slurm: the Slurm backend against the local one.
[sweep]
name = "slurm-test"
preset = "default"

[base.run]
duration = "0.0015 s"
snapshot_every = 5000

[base.sample]
grains = 300
length = "1.5 mm"

[base.breakage]
enabled = true
start_time = "0.0003 s"
check_every = 1000

[base.analysis]
window_start = "0.0003 s"
window_end = "0.0015 s"

[axes]
"breakage.critical_strength" = ["25 MPa", "inf"]

[slurm]
time = "00:10:00"
memory = "512M"
cpus_per_task = 1
)";

// ---------------------------------------------------------------------------------------------
// Child processes.

// Longest a sweep may take: well under a minute on two cores when nothing is wrong.
constexpr double sweep_timeout_seconds = 300.0;
// Longest start_slurm.sh may take: apt-get (which may wait for another apt's lock) included.
constexpr double start_timeout_seconds = 600.0;

// Runs `program arguments...` with this process's environment plus `environment`, stdout and
// stderr to logs/NAME.stdout and logs/NAME.stderr (kept for a failure's report). A child that
// hangs (a sweep following a job that never ends) is stopped after timeout_seconds rather than
// by ctest's timeout, which would leave the daemons running: TearDownTestSuite must run.
CommandResult run_command(const std::string& program, const std::vector<std::string>& arguments,
                          const std::map<std::string, std::string>& environment,
                          const fs::path& logs, const std::string& name, double timeout_seconds) {
  return run_child(program, arguments, ChildLogs::separate(logs, name),
                   {.environment = environment, .timeout_seconds = timeout_seconds});
}

// The NAME=VALUE lines that start_slurm.sh prints after its line "environment:".
std::map<std::string, std::string> printed_environment(const std::string& output) {
  std::map<std::string, std::string> environment;
  std::istringstream lines(output);
  std::string line;
  bool inside = false;
  while (std::getline(lines, line)) {
    if (line == "environment:") {
      inside = true;
      continue;
    }
    const std::size_t equals = line.find('=');
    if (inside && equals != std::string::npos && equals > 0)
      environment[line.substr(0, equals)] = line.substr(equals + 1);
  }
  return environment;
}

json read_json(const fs::path& file) {
  return json::parse(read_bytes(file));
}

// What a failed sweep left that explains it: the array script, the Slurm task outputs, the
// runs' logs and the daemons' logs.
std::string sweep_report(const fs::path& sweep_directory, const fs::path& slurm_directory) {
  std::string report;
  const auto add = [&report](const fs::path& file) {
    if (fs::is_regular_file(file)) report += "--- " + file.string() + ":\n" + read_bytes(file);
  };
  add(sweep_directory / "manifest.json");
  add(sweep_directory / "slurm" / "array.sh");
  for (const fs::path& directory : {sweep_directory / "slurm", sweep_directory / "runs"}) {
    if (!fs::is_directory(directory)) continue;
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(directory)) {
      const std::string name = entry.path().filename().string();
      if (name.ends_with(".out") || name == "log.txt" || name == "exit_status") add(entry.path());
    }
  }
  add(slurm_directory / "log" / "slurmctld.log");
  add(slurm_directory / "log" / "slurmd.log");
  return report;
}

// ---------------------------------------------------------------------------------------------
// The suite: Slurm started, the sweep run through it, again through it, and through the local
// backend.

class SlurmSweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("gouge-slurm-" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    const auto suite_start = std::chrono::steady_clock::now();

    const CommandResult started =
        run_command("/bin/bash", {start_script, slurm_directory().string()}, {}, logs(), "start",
                    start_timeout_seconds);
    std::cout << "[  timing  ] start_slurm.sh took " << started.seconds << " s (exit code "
              << started.exit_code << ")\n"
              << started.standard_output;
    const std::map<std::string, std::string> printed = printed_environment(started.standard_output);
    if (started.exit_code != 0 || !printed.contains("SLURM_CONF")) {
      skip_reason_ =
          "Slurm could not be started here, so the Slurm backend is not tested: " + start_script +
          " exited " + std::to_string(started.exit_code) + ":\n" + started.standard_output +
          started.standard_error;
      // The line ctest's SKIP_REGULAR_EXPRESSION looks for (CMakeLists.txt): a line of its
      // own, printed only here, so that no failing run is ever reported as skipped.
      std::cout << "gouge-slurm-tests: every test skipped: Slurm could not be started\n";
      return;
    }
    environment_ = {{"SLURM_CONF", printed.at("SLURM_CONF")}};

    std::ofstream(sweep_file()) << sweep_file_text;
    slurm_first_ = sweep({"--backend", "slurm"}, slurm_sweep(), "slurm-first");
    slurm_job_after_first_ = manifest_slurm_job();
    slurm_again_ = sweep({"--backend", "slurm"}, slurm_sweep(), "slurm-again");
    // The local backend with the threads of the Slurm tasks (cpus_per_task = 1), so that a
    // difference can come from the backend alone.
    local_ = sweep({"--backend", "local", "--jobs", "2", "--threads-per-job", "1"}, local_sweep(),
                   "local");
    std::cout
        << "[  timing  ] the suite's set-up took "
        << std::chrono::duration<double>(std::chrono::steady_clock::now() - suite_start).count()
        << " s\n";
  }

  static void TearDownTestSuite() {
    const CommandResult stopped =
        run_command("/bin/bash", {stop_script, slurm_directory().string()}, {}, logs(), "stop",
                    sweep_timeout_seconds);
    std::cout << "[  timing  ] stop_slurm.sh took " << stopped.seconds << " s\n"
              << stopped.standard_output;
    if (stopped.exit_code != 0) std::cout << "stop_slurm.sh failed: " << describe(stopped) << "\n";
    // Kept for a look after a failure, with GOUGE_KEEP_TEST_FILES=1.
    const char* keep = std::getenv("GOUGE_KEEP_TEST_FILES");
    if (keep != nullptr && std::string(keep) == "1") {
      std::cout << "files kept in " << root_.string() << "\n";
      return;
    }
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }

  void SetUp() override {
    if (!skip_reason_.empty()) GTEST_SKIP() << skip_reason_;
  }

  static CommandResult sweep(std::vector<std::string> options, const fs::path& directory,
                             const std::string& name) {
    std::vector<std::string> arguments = {"sweep", sweep_file().string(), "-o", directory.string()};
    arguments.insert(arguments.end(), options.begin(), options.end());
    CommandResult result =
        run_command(gouge_executable, arguments, environment_, logs(), name, sweep_timeout_seconds);
    std::cout << "[  timing  ] gouge sweep (" << name << ") took " << result.seconds
              << " s (exit code " << result.exit_code << ")\n";
    return result;
  }

  static std::string manifest_slurm_job() {
    const fs::path manifest = slurm_sweep() / "manifest.json";
    if (!fs::exists(manifest)) return {};
    return read_json(manifest).value("slurm_job", "");
  }

  static fs::path slurm_directory() { return root_ / "slurm"; }
  static fs::path logs() { return root_ / "logs"; }
  static fs::path sweep_file() { return root_ / "sweep.toml"; }
  static fs::path slurm_sweep() { return root_ / "slurm-sweep"; }
  static fs::path local_sweep() { return root_ / "local-sweep"; }
  static std::string report() { return sweep_report(slurm_sweep(), slurm_directory()); }

  static inline fs::path root_;
  static inline std::string skip_reason_;
  static inline std::map<std::string, std::string> environment_;
  static inline CommandResult slurm_first_, slurm_again_, local_;
  static inline std::string slurm_job_after_first_;
};

TEST_F(SlurmSweep, BothBackendsFinishTheSweep) {
  EXPECT_EQ(slurm_first_.exit_code, 0) << describe(slurm_first_) << report();
  EXPECT_NE(slurm_first_.standard_output.find("gouge sweep: submitted array job"),
            std::string::npos)
      << describe(slurm_first_);
  EXPECT_EQ(local_.exit_code, 0) << describe(local_);
}

// manifest.json: every run done with exit code 0 and one attempt, the backend named, and the
// array job's id, a number (sbatch --parsable prints "id" or "id;cluster").
TEST_F(SlurmSweep, TheManifestHasEveryRunDoneAndTheArrayJob) {
  ASSERT_TRUE(fs::exists(slurm_sweep() / "manifest.json")) << describe(slurm_first_);
  const json manifest = read_json(slurm_sweep() / "manifest.json");
  EXPECT_EQ(manifest.at("backend"), "slurm");
  // (No std::regex: GCC 12 warns inside <regex> in the sanitizer build.)
  const std::string job = manifest.value("slurm_job", "");
  EXPECT_TRUE(!job.empty() && job.find_first_not_of("0123456789") == std::string::npos)
      << manifest.dump(2);
  ASSERT_EQ(manifest.at("runs").size(), sweep_runs) << manifest.dump(2);
  for (const json& run : manifest.at("runs")) {
    EXPECT_EQ(run.at("state"), "done") << run.dump(2) << report();
    EXPECT_EQ(run.at("exit_code"), 0) << run.dump(2);
    EXPECT_EQ(run.at("attempts"), 1) << run.dump(2);
  }
}

// SWEEP_DIR/slurm/array.sh: an sbatch script with one array task per run (0 and 1, the
// manifest's order) and the sweep's [slurm] resources; runs.txt names the runs in that order.
TEST_F(SlurmSweep, TheArrayScriptHasOneTaskPerRun) {
  const fs::path script = slurm_sweep() / "slurm" / "array.sh";
  ASSERT_TRUE(fs::exists(script)) << describe(slurm_first_);
  const std::string text = read_bytes(script);
  EXPECT_TRUE(text.starts_with("#!/bin/bash\n")) << text;
  EXPECT_NE(text.find("#SBATCH --array=0,1\n"), std::string::npos) << text;
  for (const std::string line :
       {"#SBATCH --cpus-per-task=1\n", "#SBATCH --time=00:10:00\n", "#SBATCH --mem=512M\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line << " in\n" << text;

  const json manifest = read_json(slurm_sweep() / "manifest.json");
  std::string names;
  for (const json& run : manifest.at("runs"))
    names += run.at("name").get<std::string>() + "\n";
  EXPECT_EQ(read_bytes(slurm_sweep() / "slurm" / "runs.txt"), names);
}

// Every task wrote runs/NAME/exit_status (exit code 0 and its wall seconds, which the manifest
// records), and its Slurm output file.
TEST_F(SlurmSweep, EveryTaskWroteExitStatusZero) {
  const json manifest = read_json(slurm_sweep() / "manifest.json");
  ASSERT_EQ(manifest.at("runs").size(), sweep_runs);
  for (std::size_t task = 0; task < sweep_runs; ++task) {
    const std::string name = manifest.at("runs").at(task).at("name");
    const fs::path status = slurm_sweep() / "runs" / name / "exit_status";
    ASSERT_TRUE(fs::exists(status)) << status << "\n" << report();
    // "exit_code seconds": 0, and the task's wall time, which the manifest adds up.
    std::istringstream line(read_bytes(status));
    int code = -1;
    double seconds = -1.0;
    line >> code >> seconds;
    EXPECT_EQ(code, 0) << status;
    EXPECT_GE(seconds, 0.0) << status;
    EXPECT_EQ(manifest.at("runs").at(task).at("seconds").get<double>(), seconds) << name;
    EXPECT_FALSE(fs::exists(slurm_sweep() / "runs" / name / "exit_status.tmp"));
    EXPECT_TRUE(fs::exists(slurm_sweep() / "slurm" / ("task-" + std::to_string(task) + ".out")))
        << report();
  }
}

std::uint64_t bits(double value) {
  return std::bit_cast<std::uint64_t>(value);
}

// Bitwise: the same doubles, compared as bit patterns (so -0 is not +0 and a NaN equals only
// itself).
::testing::AssertionResult bitwise_equal(const std::vector<double>& slurm,
                                         const std::vector<double>& local) {
  if (slurm.size() != local.size())
    return ::testing::AssertionFailure()
           << slurm.size() << " values from Slurm, " << local.size() << " from the local backend";
  for (std::size_t k = 0; k < slurm.size(); ++k)
    if (bits(slurm[k]) != bits(local[k]))
      return ::testing::AssertionFailure() << "row " << k << ": " << slurm[k] << " from Slurm, "
                                           << local[k] << " from the local backend";
  return ::testing::AssertionSuccess();
}

// The heart of it: for every run, every series column (time, friction and thickness among
// them) and every breakage event are bitwise the same from both backends.
TEST_F(SlurmSweep, SeriesAndBreakageEventsAreBitwiseTheSameAsTheLocalBackends) {
  const json manifest = read_json(slurm_sweep() / "manifest.json");
  ASSERT_EQ(manifest.at("runs").size(), sweep_runs);
  std::size_t events_seen = 0;
  for (const json& run : manifest.at("runs")) {
    const std::string name = run.at("name");
    SCOPED_TRACE(name);
    const output::RunFile slurm =
        output::RunFile::open(slurm_sweep() / "runs" / name, output::Access::read_only);
    const output::RunFile local =
        output::RunFile::open(local_sweep() / "runs" / name, output::Access::read_only);
    ASSERT_EQ(slurm.series_columns(), local.series_columns());
    for (const std::string column : {"time", "friction", "thickness"})
      EXPECT_NE(std::find(slurm.series_columns().begin(), slurm.series_columns().end(), column),
                slurm.series_columns().end())
          << column;
    ASSERT_GT(slurm.series_rows(), 10u);
    for (const std::string& column : slurm.series_columns())
      EXPECT_TRUE(bitwise_equal(slurm.read_series(column), local.read_series(column))) << column;

    const std::vector<output::BreakageEvent> slurm_events = slurm.read_breakage_events();
    const std::vector<output::BreakageEvent> local_events = local.read_breakage_events();
    ASSERT_EQ(slurm_events.size(), local_events.size());
    events_seen += slurm_events.size();
    for (std::size_t k = 0; k < slurm_events.size(); ++k) {
      const output::BreakageEvent& a = slurm_events[k];
      const output::BreakageEvent& b = local_events[k];
      SCOPED_TRACE("breakage event " + std::to_string(k));
      EXPECT_EQ(bits(a.time), bits(b.time));
      EXPECT_EQ(a.step, b.step);
      EXPECT_EQ(a.parent_id, b.parent_id);
      EXPECT_EQ(bits(a.parent_diameter), bits(b.parent_diameter));
      EXPECT_EQ(bits(a.q), bits(b.q));
      EXPECT_EQ(bits(a.strength), bits(b.strength));
      EXPECT_EQ(a.fragment_ids, b.fragment_ids);
      for (std::size_t axis = 0; axis < 3; ++axis)
        EXPECT_EQ(bits(a.position[axis]), bits(b.position[axis]));
    }
  }
  // The 25 MPa run breaks grains: otherwise the events were compared vacuously.
  EXPECT_GT(events_seen, 0u);
}

// The same command once more: every run is done, so nothing is submitted (the manifest keeps
// its array job, no "submitted" line), the runs are untouched, and it exits 0.
TEST_F(SlurmSweep, RunningTheSweepAgainSubmitsNothing) {
  EXPECT_EQ(slurm_again_.exit_code, 0) << describe(slurm_again_);
  EXPECT_EQ(slurm_again_.standard_output.find("submitted"), std::string::npos)
      << describe(slurm_again_);
  EXPECT_FALSE(slurm_job_after_first_.empty());
  EXPECT_EQ(manifest_slurm_job(), slurm_job_after_first_);
  const json manifest = read_json(slurm_sweep() / "manifest.json");
  for (const json& run : manifest.at("runs")) {
    EXPECT_EQ(run.at("state"), "done") << run.dump(2);
    EXPECT_EQ(run.at("attempts"), 1) << run.dump(2);
  }
}

}  // namespace
}  // namespace gouge::test
