// Sweep files (jobs/include/gouge/jobs/sweep.hpp) read from a temporary directory: the product of
// the axes, its order and names, the axis values in each run's configuration, the default q_crit
// axis, the base file and the inline base sections; the refusals, each naming the key. Then the
// local backend's sizing and the manifest: its JSON round trip and the status table.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "config/config.hpp"
#include "gouge/jobs/local_backend.hpp"
#include "gouge/jobs/manifest.hpp"
#include "gouge/jobs/sweep.hpp"
#include "temporary_directory.hpp"

namespace gouge::jobs {
namespace {

using test::TemporaryDirectory;

constexpr double infinity = std::numeric_limits<double>::infinity();
constexpr double megapascal = 1e6;

// A base that validates with breakage on (the default preset otherwise).
const std::string breakage_on = "[base.breakage]\nenabled = true\n";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The message of the SweepError read_sweep throws for `file`; a failure when it throws none.
std::string sweep_error(const std::filesystem::path& file) {
  try {
    read_sweep(file);
  } catch (const SweepError& error) {
    return error.what();
  }
  ADD_FAILURE() << file << " was read without a SweepError";
  return {};
}

// ---- the product of the axes -------------------------------------------------------------------

// Two axes give their product, 2 × 3 = 6 runs, the last axis fastest; each run is named after its
// index and values, lists its values in axis order, and has them set in its configuration.
TEST(ReadSweep, TwoAxesGiveTheirProductLastAxisFastest) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("sweep.toml", breakage_on +
                                                      "[axes]\n"
                                                      "\"breakage.critical_strength\" = "
                                                      "[\"25 MPa\", \"inf\"]\n"
                                                      "\"run.seed\" = [1, 2, 3]\n");
  const Sweep sweep = read_sweep(file);
  ASSERT_EQ(sweep.axes.size(), 2u);
  EXPECT_EQ(sweep.axes[0].key, "breakage.critical_strength");
  EXPECT_EQ(sweep.axes[1].key, "run.seed");
  ASSERT_EQ(sweep.runs.size(), 6u);

  const std::vector<std::string> names = {
      "000-criticalstrength=25MPa-seed=1", "001-criticalstrength=25MPa-seed=2",
      "002-criticalstrength=25MPa-seed=3", "003-criticalstrength=inf-seed=1",
      "004-criticalstrength=inf-seed=2",   "005-criticalstrength=inf-seed=3"};
  for (std::size_t index = 0; index < sweep.runs.size(); ++index) {
    SCOPED_TRACE(index);
    const SweepRun& run = sweep.runs[index];
    EXPECT_EQ(run.name, names[index]);
    const bool strong = index >= 3;
    const std::int64_t seed = static_cast<std::int64_t>(index % 3) + 1;
    const std::vector<std::pair<std::string, std::string>> values = {
        {"breakage.critical_strength", strong ? "inf" : "25 MPa"},
        {"run.seed", std::to_string(seed)}};
    EXPECT_EQ(run.values, values);
    if (strong) {
      EXPECT_TRUE(std::isinf(run.config.breakage.critical_strength));
      EXPECT_GT(run.config.breakage.critical_strength, 0.0);
    } else {
      EXPECT_EQ(run.config.breakage.critical_strength, 25 * megapascal);
    }
    EXPECT_EQ(run.config.run.seed, seed);
    EXPECT_TRUE(run.config.breakage.enabled);
    EXPECT_TRUE(config::validation_errors(run.config).empty());
  }
}

// Apart from the axis keys every run has the base configuration: runs differing only in the seed
// are equal once the seed is put back.
TEST(ReadSweep, RunsDifferOnlyInTheirAxisValues) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("sweep.toml", breakage_on +
                                                      "[axes]\n"
                                                      "\"breakage.critical_strength\" = "
                                                      "[\"40 MPa\"]\n"
                                                      "\"run.seed\" = [7, 8]\n");
  const Sweep sweep = read_sweep(file);
  ASSERT_EQ(sweep.runs.size(), 2u);
  config::Config second = sweep.runs[1].config;
  EXPECT_EQ(second.run.seed, 8);
  second.run.seed = 7;
  EXPECT_EQ(second, sweep.runs[0].config);
  config::Config base = config::default_config();
  base.breakage.enabled = true;
  base.breakage.critical_strength = 40 * megapascal;
  base.run.seed = 7;
  EXPECT_EQ(sweep.runs[0].config, base);
}

// Without [axes], the sweep is the paper's q_crit axis: 25, 40, 60, 80 MPa and inf, five runs.
TEST(ReadSweep, NoAxesGiveTheFiveDefaultStrengths) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("sweep.toml", breakage_on);
  const Sweep sweep = read_sweep(file);
  EXPECT_EQ(default_strengths(),
            (std::vector<std::string>{"25 MPa", "40 MPa", "60 MPa", "80 MPa", "inf"}));
  ASSERT_EQ(sweep.axes.size(), 1u);
  EXPECT_EQ(sweep.axes[0].key, "breakage.critical_strength");
  ASSERT_EQ(sweep.runs.size(), 5u);
  const std::vector<double> strengths = {25 * megapascal, 40 * megapascal, 60 * megapascal,
                                         80 * megapascal, infinity};
  const std::vector<std::string> names = {
      "000-criticalstrength=25MPa", "001-criticalstrength=40MPa", "002-criticalstrength=60MPa",
      "003-criticalstrength=80MPa", "004-criticalstrength=inf"};
  for (std::size_t index = 0; index < strengths.size(); ++index) {
    EXPECT_EQ(sweep.runs[index].config.breakage.critical_strength, strengths[index]) << index;
    EXPECT_EQ(sweep.runs[index].name, names[index]);
  }
  EXPECT_EQ(sweep.name, "sweep");  // the file's stem, without [sweep] name
}

// An axis over another key only: the default q_crit axis is put first, so 5 × 2 runs.
TEST(ReadSweep, AnotherAxisAloneGetsTheDefaultStrengthsFirst) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("sweep.toml", breakage_on + "[axes]\n\"run.seed\" = [1, 2]\n");
  const Sweep sweep = read_sweep(file);
  ASSERT_EQ(sweep.axes.size(), 2u);
  EXPECT_EQ(sweep.axes[0].key, "breakage.critical_strength");
  EXPECT_EQ(sweep.axes[1].key, "run.seed");
  ASSERT_EQ(sweep.runs.size(), 10u);
  EXPECT_EQ(sweep.runs[1].config.breakage.critical_strength, 25 * megapascal);
  EXPECT_EQ(sweep.runs[1].config.run.seed, 2);
  EXPECT_EQ(sweep.runs[2].config.breakage.critical_strength, 40 * megapascal);
  EXPECT_EQ(sweep.runs[2].config.run.seed, 1);
}

// ---- the base ----------------------------------------------------------------------------------

// Inline [base.*] keys apply, on top of the preset.
TEST(ReadSweep, InlineBaseKeysApply) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("sweep.toml",
                                    "[sweep]\nname = \"inline\"\n"
                                    "[base.sample]\ngrains = 300\nlength = \"1.5 mm\"\n"
                                    "[base.breakage]\nenabled = true\nstart_time = \"0.0003 s\"\n"
                                    "[axes]\n\"breakage.critical_strength\" = [\"inf\"]\n");
  const Sweep sweep = read_sweep(file);
  EXPECT_EQ(sweep.name, "inline");
  ASSERT_EQ(sweep.runs.size(), 1u);
  const config::Config& run = sweep.runs[0].config;
  EXPECT_EQ(run.sample.grains, 300);
  EXPECT_DOUBLE_EQ(run.sample.length, 1.5e-3);
  EXPECT_DOUBLE_EQ(run.breakage.start_time, 0.0003);
  EXPECT_EQ(run.sample.width, config::default_config().sample.width);  // the preset's
}

// `base = "file.toml"` is read relative to the sweep file (not the working directory), and the
// inline keys go on top of it: a key in both takes the inline value, a key only in the file
// keeps the file's.
TEST(ReadSweep, BaseFileRelativeToTheSweepFileUnderTheInlineKeys) {
  const TemporaryDirectory directory("gouge-jobs-");
  std::filesystem::create_directories(directory.path() / "sweeps" / "configs");
  directory.write("sweeps/configs/base.toml",
                  "[sample]\ngrains = 500\nlength = \"3 mm\"\n"
                  "[run]\nseed = 9\n"
                  "[breakage]\nenabled = true\ncheck_every = 2000\n");
  const auto file = directory.write("sweeps/sweep.toml",
                                    "[sweep]\nbase = \"configs/base.toml\"\n"
                                    "[base.sample]\ngrains = 300\n"
                                    "[base.breakage]\ncheck_every = 1000\n"
                                    "[axes]\n\"breakage.critical_strength\" = [\"60 MPa\"]\n");
  const Sweep sweep = read_sweep(file);
  ASSERT_EQ(sweep.runs.size(), 1u);
  const config::Config& run = sweep.runs[0].config;
  EXPECT_EQ(run.sample.grains, 300);          // inline over the file
  EXPECT_EQ(run.breakage.check_every, 1000);  // inline over the file
  EXPECT_DOUBLE_EQ(run.sample.length, 3e-3);  // the file's
  EXPECT_EQ(run.run.seed, 9);                 // the file's
  EXPECT_TRUE(run.breakage.enabled);          // the file's
  EXPECT_EQ(run.breakage.critical_strength, 60 * megapascal);
  EXPECT_EQ(sweep.file, std::filesystem::absolute(file));
}

// The base file alone (no inline keys) is the base.
TEST(ReadSweep, BaseFileAlone) {
  const TemporaryDirectory directory("gouge-jobs-");
  directory.write("base.toml", "[sample]\ngrains = 400\n[breakage]\nenabled = true\n");
  const auto file = directory.write("sweep.toml", "[sweep]\nbase = \"base.toml\"\n");
  const Sweep sweep = read_sweep(file);
  ASSERT_EQ(sweep.runs.size(), 5u);
  for (const SweepRun& run : sweep.runs) {
    EXPECT_EQ(run.config.sample.grains, 400) << run.name;
    EXPECT_TRUE(run.config.breakage.enabled) << run.name;
  }
}

// ---- refusals, each naming the key -------------------------------------------------------------

// An axis over a key the configuration does not have.
TEST(ReadSweepRefuses, AnUnknownAxisKey) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write(
      "sweep.toml", breakage_on + "[axes]\n\"breakage.critical_strenth\" = [\"25 MPa\"]\n");
  const std::string message = sweep_error(file);
  EXPECT_TRUE(contains(message, "breakage.critical_strenth")) << message;
  EXPECT_TRUE(contains(message, "unknown key")) << message;
}

// An axis without values.
TEST(ReadSweepRefuses, AnEmptyAxis) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("sweep.toml", breakage_on +
                                                      "[axes]\n\"breakage.critical_strength\" = "
                                                      "[\"25 MPa\"]\n\"run.seed\" = []\n");
  const std::string message = sweep_error(file);
  EXPECT_TRUE(contains(message, "run.seed")) << message;
  EXPECT_TRUE(contains(message, "empty")) << message;
}

// A q_crit below zero, among good values.
TEST(ReadSweepRefuses, AStrengthBelowZero) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write(
      "sweep.toml",
      breakage_on + "[axes]\n\"breakage.critical_strength\" = [\"25 MPa\", \"-5 MPa\", \"inf\"]\n");
  const std::string message = sweep_error(file);
  EXPECT_TRUE(contains(message, "breakage.critical_strength")) << message;
  EXPECT_TRUE(contains(message, "-5")) << message;
}

// An axis value of the wrong unit.
TEST(ReadSweepRefuses, AnAxisValueOfTheWrongUnit) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write(
      "sweep.toml", breakage_on + "[axes]\n\"breakage.critical_strength\" = [\"25 mm\"]\n");
  const std::string message = sweep_error(file);
  EXPECT_TRUE(contains(message, "breakage.critical_strength")) << message;
}

// A base key whose value does not validate (no grains).
TEST(ReadSweepRefuses, ABaseKeyThatDoesNotValidate) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("sweep.toml", breakage_on + "[base.sample]\ngrains = 0\n");
  const std::string message = sweep_error(file);
  EXPECT_TRUE(contains(message, "sample.grains")) << message;
}

// A base key the configuration does not have.
TEST(ReadSweepRefuses, AnUnknownBaseKey) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("sweep.toml", breakage_on + "[base.sample]\ngrain = 300\n");
  const std::string message = sweep_error(file);
  EXPECT_TRUE(contains(message, "sample.grain")) << message;
}

// A base file that does not validate, and one that does not exist.
TEST(ReadSweepRefuses, ABaseFileThatDoesNotValidateOrExist) {
  const TemporaryDirectory directory("gouge-jobs-");
  directory.write("bad.toml",
                  "[breakage]\nenabled = true\n[loading]\nnormal_stress = \"-1 MPa\"\n");
  const std::string bad =
      sweep_error(directory.write("bad-sweep.toml", "[sweep]\nbase = \"bad.toml\"\n"));
  EXPECT_TRUE(contains(bad, "loading.normal_stress")) << bad;
  const std::string missing =
      sweep_error(directory.write("missing-sweep.toml", "[sweep]\nbase = \"missing.toml\"\n"));
  EXPECT_TRUE(contains(missing, "sweep.base")) << missing;
  EXPECT_TRUE(contains(missing, "missing.toml")) << missing;
}

// A top-level table the sweep file does not have.
TEST(ReadSweepRefuses, AnUnknownTopLevelTable) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("sweep.toml", breakage_on + "[axis]\n\"run.seed\" = [1]\n");
  const std::string message = sweep_error(file);
  EXPECT_TRUE(contains(message, "axis")) << message;
  EXPECT_TRUE(contains(message, "unknown table")) << message;
}

// A key in [sweep] it does not have.
TEST(ReadSweepRefuses, AnUnknownSweepKey) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("sweep.toml", "[sweep]\nnmae = \"x\"\n" + breakage_on);
  const std::string message = sweep_error(file);
  EXPECT_TRUE(contains(message, "sweep.nmae")) << message;
}

// Breakage switched off in the base (the preset's default, or said so): a q_crit sweep would
// break nothing.
TEST(ReadSweepRefuses, BreakageSwitchedOffInTheBase) {
  const TemporaryDirectory directory("gouge-jobs-");
  const std::string off =
      sweep_error(directory.write("off.toml", "[base.breakage]\nenabled = false\n"));
  EXPECT_TRUE(contains(off, "breakage.enabled")) << off;
  const std::string unset =
      sweep_error(directory.write("unset.toml", "[base.sample]\ngrains = 300\n"));
  EXPECT_TRUE(contains(unset, "breakage.enabled")) << unset;
}

// A file that does not exist, and one that is not TOML.
TEST(ReadSweepRefuses, AMissingOrBrokenFile) {
  const TemporaryDirectory directory("gouge-jobs-");
  const std::string missing = sweep_error(directory.path() / "missing.toml");
  EXPECT_TRUE(contains(missing, "missing.toml")) << missing;
  const std::string broken = sweep_error(directory.write("broken.toml", "[axes\n"));
  EXPECT_TRUE(contains(broken, "broken.toml")) << broken;
}

// ---- local sizing ------------------------------------------------------------------------------

// On two cores: five runs go two at a time with one thread each; a single run gets both cores;
// --jobs and --threads-per-job override either half.
TEST(LocalSizing, TwoCores) {
  EXPECT_EQ(local_sizing(5, 2, 0, 0), std::make_pair(2, 1));
  EXPECT_EQ(local_sizing(2, 2, 0, 0), std::make_pair(2, 1));
  EXPECT_EQ(local_sizing(1, 2, 0, 0), std::make_pair(1, 2));
  EXPECT_EQ(local_sizing(5, 2, 1, 0), std::make_pair(1, 2));
  EXPECT_EQ(local_sizing(5, 2, 0, 3), std::make_pair(2, 3));
  EXPECT_EQ(local_sizing(5, 2, 3, 1), std::make_pair(3, 1));
  EXPECT_EQ(local_sizing(1, 2, 0, 1), std::make_pair(1, 1));
}

// Other machines: as many runs as cores, never more runs at a time than runs, at least one.
TEST(LocalSizing, OtherCoreCounts) {
  EXPECT_EQ(local_sizing(5, 8, 0, 0), std::make_pair(5, 1));
  EXPECT_EQ(local_sizing(2, 8, 0, 0), std::make_pair(2, 4));
  EXPECT_EQ(local_sizing(10, 4, 0, 0), std::make_pair(4, 1));
  EXPECT_EQ(local_sizing(3, 1, 0, 0), std::make_pair(1, 1));
}

// ---- the manifest ------------------------------------------------------------------------------

// A manifest of four runs, one in each state, with values of two axes in a non-alphabetical order.
Manifest example_manifest() {
  Manifest manifest;
  manifest.sweep_file = "/somewhere/sweep.toml";
  manifest.backend = "local";
  manifest.slurm_job = "12345";
  const std::vector<RunState> states = {RunState::done, RunState::failed, RunState::running,
                                        RunState::pending};
  for (std::size_t index = 0; index < states.size(); ++index) {
    RunRecord record;
    record.name = "00" + std::to_string(index) + "-seed=" + std::to_string(index);
    record.values = {{"run.seed", std::to_string(index)},
                     {"breakage.critical_strength", index % 2 == 0 ? "25 MPa" : "inf"}};
    record.state = states[index];
    record.attempts = static_cast<int>(index);
    if (states[index] == RunState::done) record.exit_code = 0;
    if (states[index] == RunState::failed) {
      record.exit_code = 4;
      record.log_tail = "line one\ngouge run: compaction did not reach \"10 MPa\"\n";
    }
    record.started = "2026-01-02T03:04:05Z";
    record.finished = states[index] == RunState::running ? "" : "2026-01-02T03:05:06Z";
    record.seconds = 61.25 * static_cast<double>(index);
    manifest.runs.push_back(record);
  }
  return manifest;
}

// write_manifest then read_manifest gives back every field: states, exit codes (and none),
// attempts, timings, log tails and the axis values in their order.
TEST(Manifest, WriteReadRoundTrip) {
  const TemporaryDirectory directory("gouge-jobs-");
  EXPECT_FALSE(read_manifest(directory.path()).has_value());
  const Manifest written = example_manifest();
  write_manifest(directory.path(), written);
  ASSERT_TRUE(std::filesystem::exists(manifest_path(directory.path())));
  const std::optional<Manifest> read = read_manifest(directory.path());
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->sweep_file, written.sweep_file);
  EXPECT_EQ(read->backend, written.backend);
  EXPECT_EQ(read->slurm_job, written.slurm_job);
  ASSERT_EQ(read->runs.size(), written.runs.size());
  for (std::size_t index = 0; index < written.runs.size(); ++index) {
    SCOPED_TRACE(index);
    const RunRecord& expected = written.runs[index];
    const RunRecord& actual = read->runs[index];
    EXPECT_EQ(actual.name, expected.name);
    EXPECT_EQ(actual.values, expected.values);
    EXPECT_EQ(actual.state, expected.state);
    EXPECT_EQ(actual.exit_code, expected.exit_code);
    EXPECT_EQ(actual.attempts, expected.attempts);
    EXPECT_EQ(actual.started, expected.started);
    EXPECT_EQ(actual.finished, expected.finished);
    EXPECT_EQ(actual.seconds, expected.seconds);
    EXPECT_EQ(actual.log_tail, expected.log_tail);
  }
  // Written again over itself, it stays the same.
  write_manifest(directory.path(), *read);
  const std::optional<Manifest> again = read_manifest(directory.path());
  ASSERT_TRUE(again.has_value());
  ASSERT_EQ(again->runs.size(), written.runs.size());
  EXPECT_EQ(again->runs[1].log_tail, written.runs[1].log_tail);
}

// A new manifest has every run of the sweep pending, with no attempts, under the sweep's names.
TEST(Manifest, NewManifestIsAllPending) {
  const TemporaryDirectory directory("gouge-jobs-");
  const Sweep sweep = read_sweep(directory.write(
      "sweep.toml",
      breakage_on + "[axes]\n\"breakage.critical_strength\" = [\"25 MPa\", \"inf\"]\n"));
  const Manifest manifest = new_manifest(sweep, "local");
  EXPECT_EQ(manifest.backend, "local");
  EXPECT_EQ(manifest.sweep_file, sweep.file.string());
  ASSERT_EQ(manifest.runs.size(), 2u);
  for (std::size_t index = 0; index < 2; ++index) {
    EXPECT_EQ(manifest.runs[index].name, sweep.runs[index].name);
    EXPECT_EQ(manifest.runs[index].values, sweep.runs[index].values);
    EXPECT_EQ(manifest.runs[index].state, RunState::pending);
    EXPECT_EQ(manifest.runs[index].attempts, 0);
    EXPECT_FALSE(manifest.runs[index].exit_code.has_value());
  }
  EXPECT_EQ(run_directory(directory.path(), "000-x"), directory.path() / "runs" / "000-x");
  EXPECT_EQ(log_path(directory.path(), "000-x"), directory.path() / "runs" / "000-x" / "log.txt");
}

// A manifest.json that is not one is refused with a SweepError naming the file.
TEST(Manifest, AnUnreadableManifestIsRefused) {
  const TemporaryDirectory directory("gouge-jobs-");
  directory.write("manifest.json", "{\"format\": \"something else\"}");
  try {
    read_manifest(directory.path());
    ADD_FAILURE() << "no SweepError";
  } catch (const SweepError& error) {
    EXPECT_TRUE(contains(error.what(), "manifest.json")) << error.what();
  }
}

// The status table has a line per run with its name and state, and the count of done runs.
TEST(Manifest, StatusTableListsEveryRun) {
  const Manifest manifest = example_manifest();
  const std::string table = status_table(manifest);
  for (const RunRecord& record : manifest.runs) {
    const std::size_t line_start = table.find(record.name);
    ASSERT_NE(line_start, std::string::npos) << record.name << " in\n" << table;
    const std::string line = table.substr(line_start, table.find('\n', line_start) - line_start);
    EXPECT_TRUE(contains(line, std::string(state_name(record.state)))) << line;
  }
  EXPECT_TRUE(contains(table, "1 of 4 runs done")) << table;
  EXPECT_EQ(state_name(RunState::pending), "pending");
  EXPECT_EQ(state_name(RunState::running), "running");
  EXPECT_EQ(state_name(RunState::done), "done");
  EXPECT_EQ(state_name(RunState::failed), "failed");
}

// file_tail gives the last lines of a file, and nothing for a file that is not there.
TEST(Manifest, FileTail) {
  const TemporaryDirectory directory("gouge-jobs-");
  const auto file = directory.write("log.txt", "one\ntwo\nthree\nfour\n");
  EXPECT_EQ(file_tail(file, 2), "three\nfour\n");
  EXPECT_EQ(file_tail(file, 10), "one\ntwo\nthree\nfour\n");
  EXPECT_EQ(file_tail(directory.path() / "missing.txt", 5), "");
}

}  // namespace
}  // namespace gouge::jobs
