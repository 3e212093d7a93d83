// `gouge sweep` as a user runs it, in child processes (the pattern of tests/analysis), on a tiny
// sweep: 300 grains in a 1.5 mm period, 1.5 ms of shear with breakage from 0.3 ms on, q_crit
// 25 MPa and inf (about 10 s a run on 2 cores). One sweep, made once for the whole executable,
// is checked for its manifest, table and status; a sweep killed with SIGTERM is run again and
// must finish with its done run untouched and its interrupted run bitwise identical to the
// uninterrupted one; a run that fails at run time is retried once while the others finish; bad
// sweeps are refused with exit code 2 before any run starts.

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "output/run_file.hpp"
#include "temporary_directory.hpp"

namespace gouge::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string gouge_executable = GOUGE_EXECUTABLE;

// The header of aggregate.csv (jobs/README.md, Aggregate) for a sweep over q_crit alone: the run,
// its axis value, q_crit in Pa, then the columns of the runs' summaries.
const std::string aggregate_header =
    "run,breakage.critical_strength,critical_strength,slips,slips_with_breakage,"
    "percent_with_breakage,major_slips,friction_mean,thickness_mean,recurrence_mean,"
    "recurrence_deviation,mean_drop,grains_broken,fractal_dimension";

// The tiny sweep's base, in [base.*] sections.
const std::string tiny_base =
    "[base.run]\n"
    "duration = \"0.0015 s\"\n"
    "\n"
    "[base.sample]\n"
    "grains = 300\n"
    "length = \"1.5 mm\"\n"
    "\n"
    "[base.breakage]\n"
    "enabled = true\n"
    "start_time = \"0.0003 s\"\n"
    "check_every = 1000\n"
    "\n"
    "[base.analysis]\n"
    "window_start = \"0.0003 s\"\n"
    "window_end = \"0.0015 s\"\n";

// A sweep file: [sweep] name, the tiny base and the given [axes] lines.
std::string sweep_text(const std::string& name, const std::string& axes,
                       const std::string& base = tiny_base) {
  return "[sweep]\nname = \"" + name + "\"\n\n" + base + "\n[axes]\n" + axes;
}

const std::string strength_names[2] = {"000-criticalstrength=25MPa", "001-criticalstrength=inf"};

// ---------------------------------------------------------------------------------------------
// Child processes.

// `gouge` in a process group of its own, so that the `gouge run` grandchildren of a sweep that a
// test leaves running are killed with it.
const ChildOptions own_group{.own_process_group = true};

// `gouge arguments...` with stdout and stderr to logs/NAME.stdout and logs/NAME.stderr.
CommandResult gouge(const std::vector<std::string>& arguments, const fs::path& logs,
                    const std::string& name) {
  return run_child(gouge_executable, arguments, ChildLogs::separate(logs, name), own_group);
}

// ---------------------------------------------------------------------------------------------
// Files.

json read_json(const fs::path& file) {
  return json::parse(read_bytes(file));
}

// The manifest, or nothing while it cannot be read.
std::optional<json> try_read_manifest(const fs::path& sweep_directory) {
  try {
    const std::string text = read_bytes(sweep_directory / "manifest.json");
    if (text.empty()) return std::nullopt;
    return json::parse(text);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

// The manifest's record of the run `name`; a failure when there is none.
json run_record(const json& manifest, const std::string& name) {
  for (const json& run : manifest.at("runs"))
    if (run.at("name") == name) return run;
  ADD_FAILURE() << "no run " << name << " in the manifest\n" << manifest.dump(2);
  return json::object();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');)
    fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// Every file under `directory` by relative path: its bytes and modification time.
struct FileState {
  std::string bytes;
  fs::file_time_type modified;
  bool operator==(const FileState&) const = default;
};
std::map<std::string, FileState> file_states(const fs::path& directory) {
  std::map<std::string, FileState> files;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(directory))
    if (entry.is_regular_file())
      files[fs::relative(entry.path(), directory).string()] = {read_bytes(entry.path()),
                                                               entry.last_write_time()};
  return files;
}

// Files of these names anywhere under `directory` (none when it does not exist).
std::vector<std::string> files_named(const fs::path& directory,
                                     const std::vector<std::string>& names) {
  std::vector<std::string> found;
  if (!fs::exists(directory)) return found;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(directory))
    if (std::find(names.begin(), names.end(), entry.path().filename().string()) != names.end())
      found.push_back(entry.path().string());
  return found;
}

bool same_bits(const std::vector<double>& first, const std::vector<double>& second) {
  if (first.size() != second.size()) return false;
  for (std::size_t index = 0; index < first.size(); ++index)
    if (std::bit_cast<std::uint64_t>(first[index]) != std::bit_cast<std::uint64_t>(second[index]))
      return false;
  return true;
}

// Two run directories hold the same run, bit for bit: every series column, the breakage events
// and the last snapshot's particles.
void expect_same_run(const fs::path& first_directory, const fs::path& second_directory) {
  const output::RunFile first = output::RunFile::open(first_directory, output::Access::read_only);
  const output::RunFile second = output::RunFile::open(second_directory, output::Access::read_only);
  ASSERT_EQ(first.series_columns(), second.series_columns());
  ASSERT_EQ(first.series_rows(), second.series_rows());
  ASSERT_GT(first.series_rows(), 100u);
  const std::vector<double> friction = first.read_series("friction");
  EXPECT_TRUE(same_bits(friction, second.read_series("friction"))) << "the friction series differ";
  for (const std::string& column : first.series_columns())
    EXPECT_TRUE(same_bits(first.read_series(column), second.read_series(column))) << column;

  const std::vector<output::BreakageEvent> first_events = first.read_breakage_events();
  const std::vector<output::BreakageEvent> second_events = second.read_breakage_events();
  ASSERT_EQ(first_events.size(), second_events.size());
  for (std::size_t event = 0; event < first_events.size(); ++event) {
    EXPECT_EQ(first_events[event].step, second_events[event].step) << event;
    EXPECT_EQ(first_events[event].parent_id, second_events[event].parent_id) << event;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(first_events[event].q),
              std::bit_cast<std::uint64_t>(second_events[event].q))
        << event;
  }

  ASSERT_EQ(first.snapshots().size(), second.snapshots().size());
  ASSERT_FALSE(first.snapshots().empty());
  const output::Snapshot x = first.read_snapshot(first.snapshots().back().index);
  const output::Snapshot y = second.read_snapshot(second.snapshots().back().index);
  EXPECT_EQ(x.step, y.step);
  EXPECT_EQ(x.id, y.id);
  EXPECT_TRUE(same_bits(x.position, y.position));
  EXPECT_TRUE(same_bits(x.velocity, y.velocity));
  EXPECT_TRUE(same_bits(x.radius, y.radius));
}

// ---------------------------------------------------------------------------------------------
// The shared sweep: q_crit 25 MPa and inf, two runs at a time with one thread each.

class SharedSweep {
 public:
  SharedSweep()
      : root_(fs::temp_directory_path() / ("gouge-sweep-shared-" + std::to_string(getpid()))) {
    fs::remove_all(root_);
    fs::create_directories(root_);
    file_ = root_ / "tiny.toml";
    std::ofstream(file_) << sweep_text("tiny",
                                       "\"breakage.critical_strength\" = [\"25 MPa\", \"inf\"]\n");
    directory_ = root_ / "sweep";
    result_ = gouge({"sweep", file_.string(), "-o", directory_.string()}, root_ / "logs", "sweep");
    std::cout << "[  shared  ] gouge sweep of 2 runs took " << result_.seconds << " s (exit code "
              << result_.exit_code << ")\n";
  }
  SharedSweep(const SharedSweep&) = delete;
  SharedSweep& operator=(const SharedSweep&) = delete;
  ~SharedSweep() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  const fs::path& file() const { return file_; }
  const fs::path& directory() const { return directory_; }
  const fs::path& logs() const { return root_; }
  const CommandResult& result() const { return result_; }

 private:
  fs::path root_, file_, directory_;
  CommandResult result_;
};

const SharedSweep& shared_sweep() {
  static const SharedSweep sweep;
  return sweep;
}

// Tests that need the shared sweep; they fail at once when it did not finish.
class FinishedSweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { shared_sweep(); }
  void SetUp() override {
    ASSERT_EQ(shared_sweep().result().exit_code, 0) << describe(shared_sweep().result());
  }
  static const fs::path& sweep_directory() { return shared_sweep().directory(); }
  fs::path logs() const { return scratch_.path() / "logs"; }
  TemporaryDirectory scratch_{"gouge-sweep-"};
};

// `gouge sweep SWEEP.toml -o DIR` exits 0, says how it sizes the runs (two at a time, one thread
// each, on two cores), and manifest.json lists every run done, exit code 0, one attempt, with
// its axis value, times and log; each run directory holds its config, log and the run's files.
TEST_F(FinishedSweep, ManifestListsEveryRunDone) {
  const CommandResult& result = shared_sweep().result();
  if (std::thread::hardware_concurrency() == 2) {
    EXPECT_NE(result.standard_output.find("2 of 2 runs to do, 2 at a time with 1 thread each"),
              std::string::npos)
        << describe(result);
  }
  const json manifest = read_json(sweep_directory() / "manifest.json");
  EXPECT_EQ(manifest.at("format"), "gouge-sweep-manifest");
  EXPECT_EQ(manifest.at("backend"), "local");
  EXPECT_EQ(manifest.at("sweep_file").get<std::string>(), shared_sweep().file().string());
  ASSERT_EQ(manifest.at("runs").size(), 2u);
  const std::string values[2] = {"25 MPa", "inf"};
  for (std::size_t index = 0; index < 2; ++index) {
    SCOPED_TRACE(index);
    const json& run = manifest.at("runs").at(index);
    EXPECT_EQ(run.at("name"), strength_names[index]);
    EXPECT_EQ(run.at("state"), "done");
    EXPECT_EQ(run.at("exit_code"), 0);
    EXPECT_EQ(run.at("attempts"), 1);
    EXPECT_EQ(run.at("values").at("breakage.critical_strength"), values[index]);
    EXPECT_GT(run.at("seconds").get<double>(), 0.0);
    EXPECT_FALSE(run.at("started").get<std::string>().empty());
    EXPECT_FALSE(run.at("finished").get<std::string>().empty());
    EXPECT_EQ(run.at("log_tail"), "");
    const fs::path directory = sweep_directory() / "runs" / strength_names[index];
    EXPECT_EQ(fs::path(run.at("log").get<std::string>()), directory / "log.txt");
    for (const std::string file :
         {"config.toml", "log.txt", "run.h5", "checkpoint.h5", "analysis.h5", "summary.json"})
      EXPECT_TRUE(fs::exists(directory / file)) << directory / file;
  }
}

// aggregate.csv has the README's header and one row per run, in the manifest's order, its
// values those of the run's summary.json (q_crit in Pa, inf for inf); aggregate.md a row per run.
TEST_F(FinishedSweep, AggregateHasARowPerRun) {
  const std::vector<std::string> lines = lines_of(read_bytes(sweep_directory() / "aggregate.csv"));
  ASSERT_EQ(lines.size(), 3u) << read_bytes(sweep_directory() / "aggregate.csv");
  EXPECT_EQ(lines[0], aggregate_header);
  const std::vector<std::string> header = fields_of(lines[0]);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::string strengths[2] = {"25000000", "inf"};
  const std::string values[2] = {"25 MPa", "inf"};
  for (std::size_t index = 0; index < 2; ++index) {
    SCOPED_TRACE(index);
    const std::vector<std::string> row = fields_of(lines[index + 1]);
    ASSERT_EQ(row.size(), header.size()) << lines[index + 1];
    EXPECT_EQ(row[0], strength_names[index]);
    EXPECT_EQ(row[1], values[index]);
    EXPECT_EQ(row[column("critical_strength")], strengths[index]);
    const json summary =
        read_json(sweep_directory() / "runs" / strength_names[index] / "summary.json");
    EXPECT_EQ(row[column("slips")], std::to_string(summary["slips"]["count"].get<int>()));
    EXPECT_EQ(row[column("major_slips")],
              std::to_string(summary["major_slips"]["count"].get<int>()));
    EXPECT_EQ(row[column("grains_broken")],
              std::to_string(summary["breakage"]["broken_total"].get<int>()));
    EXPECT_NEAR(std::stod(row[column("friction_mean")]), summary["friction"]["mean"].get<double>(),
                1e-9);
  }
  // q_crit = inf breaks nothing.
  EXPECT_EQ(fields_of(lines[2])[column("grains_broken")], "0");
  const std::string markdown = read_bytes(sweep_directory() / "aggregate.md");
  for (const std::string& name : strength_names)
    EXPECT_NE(markdown.find("| " + name + " |"), std::string::npos) << markdown;
}

// `gouge sweep status DIR` exits 0 and prints every run's name with "done" on its line.
TEST_F(FinishedSweep, StatusPrintsEveryRunDone) {
  const CommandResult result =
      gouge({"sweep", "status", sweep_directory().string()}, logs(), "status");
  ASSERT_EQ(result.exit_code, 0) << describe(result);
  for (const std::string& name : strength_names) {
    const std::size_t start = result.standard_output.find(name);
    ASSERT_NE(start, std::string::npos) << name << "\n" << describe(result);
    const std::string line =
        result.standard_output.substr(start, result.standard_output.find('\n', start) - start);
    EXPECT_NE(line.find("done"), std::string::npos) << line;
  }
  EXPECT_NE(result.standard_output.find("2 of 2 runs done"), std::string::npos) << describe(result);
}

// `gouge sweep status` of a directory without a manifest: exit 2, naming the directory.
TEST(SweepStatus, ADirectoryWithoutAManifest) {
  const TemporaryDirectory scratch("gouge-sweep-");
  const CommandResult result =
      gouge({"sweep", "status", scratch.path().string()}, scratch.path() / "logs", "status");
  EXPECT_EQ(result.exit_code, 2) << describe(result);
  EXPECT_NE(result.standard_error.find(scratch.path().string()), std::string::npos)
      << describe(result);
}

// The same command on the finished sweep starts nothing: exit 0, every run still done with one
// attempt, and the run directories byte for byte (and modification time) as they were.
TEST_F(FinishedSweep, RunningAFinishedSweepAgainTouchesNoRun) {
  const std::map<std::string, FileState> before = file_states(sweep_directory() / "runs");
  const CommandResult result = gouge(
      {"sweep", shared_sweep().file().string(), "-o", sweep_directory().string()}, logs(), "again");
  ASSERT_EQ(result.exit_code, 0) << describe(result);
  EXPECT_NE(result.standard_output.find("0 of 2 runs to do"), std::string::npos)
      << describe(result);
  EXPECT_TRUE(file_states(sweep_directory() / "runs") == before);
  const json manifest = read_json(sweep_directory() / "manifest.json");
  for (const json& run : manifest.at("runs")) {
    EXPECT_EQ(run.at("state"), "done") << run.dump();
    EXPECT_EQ(run.at("attempts"), 1) << run.dump();
  }
  EXPECT_EQ(lines_of(read_bytes(sweep_directory() / "aggregate.csv")).size(), 3u);
}

// ---------------------------------------------------------------------------------------------
// Resume.

// A sweep of q_crit inf then 25 MPa, one run at a time (--jobs 1, so both cores go to the run),
// is sent SIGTERM while its second run is shearing with a checkpoint written: it exits 143 and
// its manifest shows no run running (the first done, the second pending). The same command again
// exits 0 with both done; the first run's directory is byte for byte (and modification time) as
// it was, and the interrupted run, resumed from its checkpoint, is bit for bit the shared sweep's
// uninterrupted 25 MPa run (the same configuration in another directory).
TEST(SweepResume, AKilledSweepFinishesAndTheResumedRunIsBitwiseTheUninterruptedOne) {
  ASSERT_EQ(shared_sweep().result().exit_code, 0) << describe(shared_sweep().result());
  const TemporaryDirectory scratch("gouge-sweep-");
  const fs::path file = scratch.write(
      "resume.toml",
      sweep_text("resume", "\"breakage.critical_strength\" = [\"inf\", \"25 MPa\"]\n"));
  const fs::path directory = scratch.path() / "sweep";
  const std::string first = "000-criticalstrength=inf", second = "001-criticalstrength=25MPa";
  const fs::path first_directory = directory / "runs" / first;
  const fs::path second_directory = directory / "runs" / second;
  const std::vector<std::string> command = {
      "sweep", file.string(), "-o", directory.string(), "--jobs", "1"};
  {
    ChildProcess sweep(gouge_executable, command,
                       ChildLogs::separate(scratch.path() / "logs", "killed"), own_group);
    // Until the second run is running, has a checkpoint and is shearing; then a moment more, so
    // that the kill falls after breakage has switched on (0.3 ms of shear, about a second).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(180);
    bool ready = false;
    while (!ready && sweep.running() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const std::optional<json> manifest = try_read_manifest(directory);
      ready = manifest && manifest->at("runs").size() == 2 &&
              manifest->at("runs").at(1).at("state") == "running" &&
              fs::exists(second_directory / "checkpoint.h5") &&
              read_bytes(second_directory / "log.txt").find("shearing begins") != std::string::npos;
    }
    ASSERT_TRUE(ready) << "the second run never got to shear\n" << describe(sweep.wait());
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    ASSERT_TRUE(sweep.running()) << describe(sweep.wait());
    sweep.signal(SIGTERM);
    const CommandResult& killed = sweep.wait();
    std::cout << "[  resume  ] the killed sweep ran " << killed.seconds << " s\n";
    EXPECT_EQ(killed.exit_code, 128 + SIGTERM) << describe(killed);
    if (std::thread::hardware_concurrency() == 2) {
      EXPECT_NE(killed.standard_output.find("2 of 2 runs to do, 1 at a time with 2 threads each"),
                std::string::npos)
          << describe(killed);
    }
    EXPECT_NE(killed.standard_output.find("interrupted"), std::string::npos) << describe(killed);
  }
  const json stopped = read_json(directory / "manifest.json");
  for (const json& run : stopped.at("runs"))
    EXPECT_NE(run.at("state"), "running") << run.dump();
  EXPECT_EQ(run_record(stopped, first).at("state"), "done");
  EXPECT_EQ(run_record(stopped, second).at("state"), "pending");
  EXPECT_EQ(run_record(stopped, second).at("exit_code"), 128 + SIGTERM);
  const std::string interrupted_log = read_bytes(second_directory / "log.txt");
  const std::size_t interruption = interrupted_log.find("interrupted by signal");
  ASSERT_NE(interruption, std::string::npos) << interrupted_log;
  std::cout << "[  resume  ] the run: "
            << interrupted_log.substr(interruption,
                                      interrupted_log.find('\n', interruption) - interruption)
            << "\n";
  EXPECT_NE(interrupted_log.find("checkpoint written"), std::string::npos) << interrupted_log;
  if (std::thread::hardware_concurrency() == 2) {
    EXPECT_NE(interrupted_log.find("2 threads"), std::string::npos) << interrupted_log;
  }
  EXPECT_FALSE(fs::exists(second_directory / "summary.json"));  // it did not finish

  const std::map<std::string, FileState> first_before = file_states(first_directory);
  ASSERT_TRUE(first_before.contains("run.h5"));
  const CommandResult again = gouge(command, scratch.path() / "logs", "again");
  std::cout << "[  resume  ] the second invocation took " << again.seconds << " s\n";
  ASSERT_EQ(again.exit_code, 0) << describe(again);
  EXPECT_NE(again.standard_output.find("1 of 2 runs to do"), std::string::npos) << describe(again);

  const json finished = read_json(directory / "manifest.json");
  for (const json& run : finished.at("runs")) {
    EXPECT_EQ(run.at("state"), "done") << run.dump();
    EXPECT_EQ(run.at("exit_code"), 0) << run.dump();
  }
  EXPECT_EQ(run_record(finished, first).at("attempts"), 1);
  EXPECT_EQ(run_record(finished, second).at("attempts"), 2);

  // The done run was not touched: run.h5 byte for byte with its modification time, and the
  // rest of its directory too.
  const std::map<std::string, FileState> first_after = file_states(first_directory);
  EXPECT_TRUE(first_after.at("run.h5") == first_before.at("run.h5"));
  EXPECT_TRUE(first_after == first_before);

  // The interrupted run continued from its checkpoint ...
  const std::string resumed_log = read_bytes(second_directory / "log.txt");
  EXPECT_NE(resumed_log.find("resuming"), std::string::npos) << resumed_log;
  // ... and is the uninterrupted run, bit for bit.
  expect_same_run(shared_sweep().directory() / "runs" / strength_names[0], second_directory);
  {
    const output::RunFile resumed =
        output::RunFile::open(second_directory, output::Access::read_only);
    EXPECT_GT(resumed.breakage_events(), 0u) << "the 25 MPa run broke no grain";
  }
  // Its analysis too.
  json resumed_summary = read_json(second_directory / "summary.json");
  json reference_summary =
      read_json(shared_sweep().directory() / "runs" / strength_names[0] / "summary.json");
  resumed_summary.erase("run_directory");
  reference_summary.erase("run_directory");
  EXPECT_EQ(resumed_summary, reference_summary);
}

// ---------------------------------------------------------------------------------------------
// A failing run.

// A sweep of two runs, one of which cannot compact (loading.compaction_max_steps = 1 passes
// validation, and `gouge run` gives up with exit code 4): the sweep exits 1; the good run is done;
// the bad one is started twice and then failed, exit code 4, with the end of its log in the
// manifest; the sweep's output names it; the table has the good run alone.
TEST(SweepFailure, AFailingRunIsRetriedOnceAndTheOthersFinish) {
  const TemporaryDirectory scratch("gouge-sweep-");
  const fs::path file = scratch.write(
      "failing.toml", sweep_text("failing",
                                 "\"breakage.critical_strength\" = [\"inf\"]\n"
                                 "\"loading.compaction_max_steps\" = [2000000, 1]\n"));
  const fs::path directory = scratch.path() / "sweep";
  const std::string good = "000-criticalstrength=inf-compactionmaxsteps=2000000";
  const std::string bad = "001-criticalstrength=inf-compactionmaxsteps=1";
  const std::vector<std::string> command = {"sweep", file.string(), "-o", directory.string()};
  const CommandResult result = gouge(command, scratch.path() / "logs", "failing");
  std::cout << "[  failure ] the sweep took " << result.seconds << " s\n";
  EXPECT_EQ(result.exit_code, 1) << describe(result);

  const json manifest = read_json(directory / "manifest.json");
  const json good_run = run_record(manifest, good);
  EXPECT_EQ(good_run.at("state"), "done");
  EXPECT_EQ(good_run.at("exit_code"), 0);
  EXPECT_EQ(good_run.at("attempts"), 1);
  const json bad_run = run_record(manifest, bad);
  EXPECT_EQ(bad_run.at("state"), "failed");
  EXPECT_EQ(bad_run.at("exit_code"), 4);
  EXPECT_EQ(bad_run.at("attempts"), 2);
  const std::string tail = bad_run.at("log_tail").get<std::string>();
  EXPECT_FALSE(tail.empty());
  EXPECT_NE(tail.find("loading.compaction_max_steps"), std::string::npos) << tail;

  // The output says it failed, and which.
  const std::string output = result.standard_output + result.standard_error;
  std::size_t mention = output.find("FAILED");
  if (mention == std::string::npos) mention = output.find("failed   " + bad);
  ASSERT_NE(mention, std::string::npos) << describe(result);
  EXPECT_NE(output.find(bad, mention), std::string::npos) << describe(result);

  const std::vector<std::string> rows = lines_of(read_bytes(directory / "aggregate.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[1].starts_with(good + ",")) << rows[1];

  const CommandResult status =
      gouge({"sweep", "status", directory.string()}, scratch.path() / "logs", "status");
  EXPECT_EQ(status.exit_code, 0) << describe(status);
  EXPECT_NE(status.standard_output.find("failed"), std::string::npos) << describe(status);
  EXPECT_NE(status.standard_output.find("1 of 2 runs done"), std::string::npos) << describe(status);

  // Run again, the failed run is started again and fails again (exit 1); the done run is not
  // touched.
  const std::map<std::string, FileState> good_before = file_states(directory / "runs" / good);
  const CommandResult again = gouge(command, scratch.path() / "logs", "again");
  EXPECT_EQ(again.exit_code, 1) << describe(again);
  EXPECT_TRUE(file_states(directory / "runs" / good) == good_before);
  const json after = read_json(directory / "manifest.json");
  EXPECT_EQ(run_record(after, good).at("attempts"), 1);
  EXPECT_EQ(run_record(after, bad).at("state"), "failed");
  EXPECT_GT(run_record(after, bad).at("attempts").get<int>(), 2);
  std::cout << "[  failure ] attempts of the failing run after a second invocation: "
            << run_record(after, bad).at("attempts") << "\n";
}

// A sweep directory belongs to one sweep: the same -o with a sweep file that now gives another
// configuration for a run is refused with exit code 2, naming the run's config.toml, and the
// manifest is left as it was.
TEST(SweepFailure, AChangedSweepFileIsRefusedOnAnExistingDirectory) {
  const TemporaryDirectory scratch("gouge-sweep-");
  const std::string axes =
      "\"breakage.critical_strength\" = [\"inf\"]\n\"loading.compaction_max_steps\" = [1]\n";
  const fs::path file = scratch.write("sweep.toml", sweep_text("changed", axes));
  const fs::path directory = scratch.path() / "sweep";
  const CommandResult first =
      gouge({"sweep", file.string(), "-o", directory.string()}, scratch.path() / "logs", "first");
  EXPECT_EQ(first.exit_code, 1) << describe(first);
  const std::string manifest = read_bytes(directory / "manifest.json");
  std::string base = tiny_base;
  base.replace(base.find("grains = 300"), 12, "grains = 301");
  scratch.write("sweep.toml", sweep_text("changed", axes, base));
  const CommandResult changed =
      gouge({"sweep", file.string(), "-o", directory.string()}, scratch.path() / "logs", "changed");
  EXPECT_EQ(changed.exit_code, 2) << describe(changed);
  EXPECT_NE(changed.standard_error.find("config.toml"), std::string::npos) << describe(changed);
  EXPECT_EQ(read_bytes(directory / "manifest.json"), manifest);
}

// ---------------------------------------------------------------------------------------------
// Refusals: exit code 2 before any run starts, the key named on stderr.

// Runs `gouge sweep` on a sweep file with these [axes] (and base) and expects a refusal: exit
// code 2, the message on stderr holding every one of `words`, and no run started: no run.h5, no
// log.txt, no manifest.json anywhere under the sweep directory.
void expect_refused(const std::string& axes, const std::string& base,
                    const std::vector<std::string>& words) {
  const TemporaryDirectory scratch("gouge-sweep-");
  const fs::path file = scratch.write("bad.toml", sweep_text("bad", axes, base));
  const fs::path directory = scratch.path() / "sweep";
  const CommandResult result =
      gouge({"sweep", file.string(), "-o", directory.string()}, scratch.path() / "logs", "bad");
  EXPECT_EQ(result.exit_code, 2) << describe(result);
  EXPECT_TRUE(result.standard_error.starts_with("gouge sweep: ")) << describe(result);
  for (const std::string& word : words)
    EXPECT_NE(result.standard_error.find(word), std::string::npos) << "'" << word << "' in\n"
                                                                   << describe(result);
  EXPECT_EQ(files_named(directory, {"run.h5", "log.txt", "manifest.json", "checkpoint.h5"}),
            std::vector<std::string>{});
  if (fs::exists(directory)) {
    std::cout << "[  refusal ] " << directory << " was created\n";
  }
}

// An axis over a key the configuration does not have.
TEST(SweepRefusals, AnUnknownAxisKey) {
  expect_refused("\"breakage.critical_strength\" = [\"25 MPa\"]\n\"run.sede\" = [1, 2]\n",
                 tiny_base, {"run.sede", "unknown key"});
}

// An axis without values.
TEST(SweepRefusals, AnEmptyAxis) {
  expect_refused("\"breakage.critical_strength\" = []\n", tiny_base,
                 {"breakage.critical_strength", "empty"});
}

// A q_crit below zero, after a good one.
TEST(SweepRefusals, AStrengthBelowZero) {
  expect_refused("\"breakage.critical_strength\" = [\"25 MPa\", \"-5 MPa\"]\n", tiny_base,
                 {"breakage.critical_strength", "-5 MPa"});
}

// A base configuration that does not validate: more grains than fit into the box.
TEST(SweepRefusals, ABaseThatDoesNotValidate) {
  std::string base = tiny_base;
  base.replace(base.find("grains = 300"), 12, "grains = 100000");
  expect_refused("\"breakage.critical_strength\" = [\"25 MPa\"]\n", base, {"sample.grains"});
}

// Breakage switched off in the base.
TEST(SweepRefusals, BreakageSwitchedOff) {
  std::string base = tiny_base;
  base.replace(base.find("enabled = true"), 14, "enabled = false");
  expect_refused("\"breakage.critical_strength\" = [\"25 MPa\"]\n", base, {"breakage.enabled"});
}

// No sweep file given, or one that does not exist.
TEST(SweepRefusals, NoSweepFile) {
  const TemporaryDirectory scratch("gouge-sweep-");
  const CommandResult none = gouge({"sweep"}, scratch.path() / "logs", "none");
  EXPECT_EQ(none.exit_code, 2) << describe(none);
  const fs::path missing = scratch.path() / "missing.toml";
  const CommandResult absent =
      gouge({"sweep", missing.string(), "-o", (scratch.path() / "sweep").string()},
            scratch.path() / "logs", "missing");
  EXPECT_EQ(absent.exit_code, 2) << describe(absent);
  EXPECT_NE(absent.standard_error.find(missing.string()), std::string::npos) << describe(absent);
  EXPECT_FALSE(fs::exists(scratch.path() / "sweep" / "manifest.json"));
}

}  // namespace
}  // namespace gouge::test
