// `gouge analyze` as a user runs it, in child processes (the pattern of tests/run): one short
// real run with breakage, made once for the whole executable, analysed by `gouge run` at its end
// and again by `gouge analyze`. The files it writes are checked against the layout of
// tools/analysis/README.md, against each other, against run.h5 and against a friction fall
// recomputed here from the run's series; bad input is refused with exit code 2, one message on
// stderr and nothing written.

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <string>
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

// The shared run: its length and its analysis window, seconds of shearing, as given to it.
// The window ends inside the run: a run by duration stops within half a step of it, either
// side (the step shrinks as fragments appear), and the run's own analysis clips its window to
// where the run stopped.
constexpr double run_duration = 0.003;
constexpr double window_start = 0.0005;
constexpr double window_end = 0.0029;
constexpr double critical_strength = 25e6;  // Pa
// The analysis defaults (runtime/src/config/schema.cpp, [analysis]).
constexpr double default_threshold = 0.01;
constexpr double default_major_threshold = 0.06;
constexpr std::int64_t default_merge_steps = 50000;

// ---------------------------------------------------------------------------------------------
// Child processes.

// Runs `gouge arguments...` with stdout and stderr to files of their own, logs/NAME.stdout and
// logs/NAME.stderr: never inside a run directory, where the refusal tests look for new files.
CommandResult gouge(const std::vector<std::string>& arguments, const fs::path& logs,
                    const std::string& name) {
  return run_child(gouge_executable, arguments, ChildLogs::separate(logs, name));
}

// Every file under `directory` (relative path) with its contents; empty when it does not exist.
std::map<std::string, std::string> contents(const fs::path& directory) {
  std::map<std::string, std::string> files;
  if (!fs::exists(directory)) return files;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(directory))
    files[fs::relative(entry.path(), directory).string()] =
        entry.is_regular_file() ? read_bytes(entry.path()) : std::string("(directory)");
  return files;
}

std::vector<std::string> names(const std::map<std::string, std::string>& files) {
  std::vector<std::string> list;
  for (const auto& [name, bytes] : files)
    list.push_back(name);
  return list;
}

// A refusal: exit code 2, nothing on stdout, and on stderr exactly one line, from
// `gouge analyze`, holding every one of `words`.
void expect_refused(const CommandResult& result, const std::vector<std::string>& words) {
  EXPECT_EQ(result.exit_code, 2) << describe(result);
  EXPECT_EQ(result.standard_output, "") << describe(result);
  const std::string& message = result.standard_error;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << describe(result);
  EXPECT_TRUE(message.ends_with("\n")) << describe(result);
  EXPECT_TRUE(message.starts_with("gouge analyze: ")) << describe(result);
  for (const std::string& word : words)
    EXPECT_NE(message.find(word), std::string::npos) << "'" << word << "' in\n" << message;
}

// ---------------------------------------------------------------------------------------------
// HDF5, through the C API: the analysis file is read without the code that wrote it.

class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

Handle open_hdf5(const fs::path& file) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // failures are reported by the tests
  return Handle(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
}

bool exists(hid_t location, const std::string& path) {
  return H5Lexists(location, path.c_str(), H5P_DEFAULT) > 0;
}

// The shape of the dataset at `path`; empty (and a failure) when it is missing.
std::vector<hsize_t> shape(hid_t location, const std::string& path) {
  if (!exists(location, path)) {
    ADD_FAILURE() << "no dataset " << path;
    return {};
  }
  const Handle dataset(H5Dopen2(location, path.c_str(), H5P_DEFAULT), H5Dclose);
  const Handle space(H5Dget_space(dataset.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dimensions(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.get(), dimensions.data(), nullptr);
  return dimensions;
}

template <class T>
std::vector<T> read_values(hid_t location, const std::string& path, hid_t memory_type) {
  std::size_t count = 1;
  for (hsize_t dimension : shape(location, path))
    count *= static_cast<std::size_t>(dimension);
  std::vector<T> values(count);
  if (!exists(location, path)) return {};
  const Handle dataset(H5Dopen2(location, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (count > 0) {
    EXPECT_GE(H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0)
        << path;
  }
  return values;
}

std::vector<double> read_doubles(hid_t location, const std::string& path) {
  return read_values<double>(location, path, H5T_NATIVE_DOUBLE);
}

std::vector<std::int64_t> read_integers(hid_t location, const std::string& path) {
  return read_values<std::int64_t>(location, path, H5T_NATIVE_INT64);
}

template <class T>
T read_attribute(hid_t object, const std::string& name, hid_t memory_type) {
  T value{};
  if (H5Aexists(object, name.c_str()) <= 0) {
    ADD_FAILURE() << "no attribute " << name;
    return value;
  }
  const Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  EXPECT_GE(H5Aread(attribute.get(), memory_type, &value), 0) << name;
  return value;
}

double double_attribute(hid_t object, const std::string& name) {
  return read_attribute<double>(object, name, H5T_NATIVE_DOUBLE);
}

std::int64_t integer_attribute(hid_t object, const std::string& name) {
  return read_attribute<std::int64_t>(object, name, H5T_NATIVE_INT64);
}

std::string string_attribute(hid_t object, const std::string& name) {
  if (H5Aexists(object, name.c_str()) <= 0) {
    ADD_FAILURE() << "no attribute " << name;
    return {};
  }
  const Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  const Handle stored(H5Aget_type(attribute.get()), H5Tclose);
  const Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_cset(memory.get(), H5Tget_cset(stored.get()));  // HDF5 converts no ASCII to UTF-8
  if (H5Tis_variable_str(stored.get()) > 0) {
    H5Tset_size(memory.get(), H5T_VARIABLE);
    char* text = nullptr;
    EXPECT_GE(H5Aread(attribute.get(), memory.get(), &text), 0) << name;
    const std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  const std::size_t size = H5Tget_size(stored.get());
  H5Tset_size(memory.get(), size);
  std::string value(size, '\0');
  EXPECT_GE(H5Aread(attribute.get(), memory.get(), value.data()), 0) << name;
  return value.substr(0, value.find('\0'));
}

// ---------------------------------------------------------------------------------------------
// The shared run.

json read_json(const fs::path& file) {
  return json::parse(read_bytes(file));
}

// Made on first use, once per process (a test filter that needs no run makes none), and
// removed when the process ends.
class SharedRun {
 public:
  SharedRun()
      : root_(fs::temp_directory_path() / ("gouge-analyze-run-" + std::to_string(getpid()))),
        directory_(root_ / "run") {
    fs::remove_all(root_);
    fs::create_directories(root_);
    result_ = gouge({"run",
                     "-o",
                     directory_.string(),
                     "--threads",
                     "2",
                     "--set",
                     "sample.grains=400",
                     "--set",
                     "sample.length=2 mm",
                     "--set",
                     "run.duration=0.003 s",
                     "--set",
                     "breakage.enabled=true",
                     "--set",
                     "breakage.critical_strength=25 MPa",
                     "--set",
                     "breakage.start_time=0.0005 s",
                     "--set",
                     "breakage.check_every=1000",
                     "--set",
                     "run.snapshot_every=5000",
                     "--set",
                     "analysis.window_start=0.0005 s",
                     "--set",
                     "analysis.window_end=0.0029 s"},
                    root_ / "logs", "run");
    std::cout << "[  shared  ] gouge run took " << result_.seconds << " s (exit code "
              << result_.exit_code << ")\n";
  }
  SharedRun(const SharedRun&) = delete;
  SharedRun& operator=(const SharedRun&) = delete;
  ~SharedRun() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  const fs::path& directory() const { return directory_; }
  const CommandResult& result() const { return result_; }

 private:
  fs::path root_, directory_;
  CommandResult result_;
};

const SharedRun& shared_run() {
  static const SharedRun run;
  return run;
}

// Tests that need the shared run; they fail at once when it did not finish.
class AnalyzeRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { shared_run(); }
  void SetUp() override {
    ASSERT_EQ(shared_run().result().exit_code, 0) << describe(shared_run().result());
  }
  static const fs::path& run_directory() { return shared_run().directory(); }
  // A copy of the run directory for a test that analyses it again, so that the run's own files
  // stay as `gouge run` left them.
  fs::path copy_of_run() const {
    const fs::path copy = scratch_.path() / "run";
    fs::copy(run_directory(), copy, fs::copy_options::recursive);
    return copy;
  }
  fs::path logs() const { return scratch_.path() / "logs"; }
  TemporaryDirectory scratch_{"gouge-analyze-"};
};

// The same run, for the refusals.
class AnalyzeRunRefusals : public AnalyzeRun {};

// The slip events of one group of analysis.h5, as the test needs them.
struct Slips {
  std::vector<double> start_time, end_time, friction_drop;
  std::vector<std::int64_t> start_step, end_step, broken;
};

Slips read_slips(hid_t analysis, const std::string& group) {
  return {read_doubles(analysis, group + "/start_time"),
          read_doubles(analysis, group + "/end_time"),
          read_doubles(analysis, group + "/friction_drop"),
          read_integers(analysis, group + "/start_step"),
          read_integers(analysis, group + "/end_step"),
          read_integers(analysis, group + "/broken")};
}

// ---------------------------------------------------------------------------------------------
// The run and its own analysis.

// `gouge run` analyses its run at the end: it says so on stdout, writes analysis.h5 and
// summary.json (and no leftover temporary) with the window given to the run, and links the
// analysis into run.h5.
TEST_F(AnalyzeRun, TheRunAnalysesItselfAtItsEnd) {
  const CommandResult& result = shared_run().result();
  EXPECT_NE(result.standard_output.find("gouge analyze: window"), std::string::npos)
      << describe(result);
  EXPECT_EQ(result.standard_output.find("not analysed"), std::string::npos) << describe(result);
  EXPECT_EQ(result.standard_error.find("analysis failed"), std::string::npos) << describe(result);
  ASSERT_TRUE(fs::exists(run_directory() / "analysis.h5"));
  ASSERT_TRUE(fs::exists(run_directory() / "summary.json"));
  EXPECT_GT(fs::file_size(run_directory() / "analysis.h5"), 0u);
  EXPECT_GT(fs::file_size(run_directory() / "summary.json"), 0u);
  EXPECT_FALSE(fs::exists(run_directory() / "analysis.h5.partial"));
  EXPECT_FALSE(fs::exists(run_directory() / "plots"));  // analysis.plots is off by default

  const json summary = read_json(run_directory() / "summary.json");
  ASSERT_TRUE(summary.contains("window"));
  ASSERT_EQ(summary["window"].size(), 2u);
  EXPECT_DOUBLE_EQ(summary["window"][0].get<double>(), window_start);
  EXPECT_DOUBLE_EQ(summary["window"][1].get<double>(), window_end);
  // The run stops within half a step of its duration (a step is at most 1.5e-8 s).
  const double run_end = summary["run_end"].get<double>();
  EXPECT_GE(run_end, window_end);
  EXPECT_NEAR(run_end, run_duration, 1e-8);

  const Handle file = open_hdf5(run_directory() / "analysis.h5");
  ASSERT_TRUE(file.valid());
  const Handle analysis(H5Gopen2(file.get(), "analysis", H5P_DEFAULT), H5Gclose);
  ASSERT_TRUE(analysis.valid());
  EXPECT_DOUBLE_EQ(double_attribute(analysis.get(), "window_start"), window_start);
  EXPECT_DOUBLE_EQ(double_attribute(analysis.get(), "window_end"), window_end);
  EXPECT_DOUBLE_EQ(double_attribute(analysis.get(), "run_end"), run_end);
}

// `gouge analyze DIR --plots` on a copy whose analysis was deleted: exit 0, the ten plots
// (PNG and SVG, non-empty, of their format), and an analysis identical to the run's own (same
// settings, same input) except for the directory it names.
TEST_F(AnalyzeRun, AnalyzeWithPlotsWritesTheTenPlotsAndTheSameAnalysis) {
  const fs::path copy = copy_of_run();
  fs::remove(copy / "analysis.h5");
  fs::remove(copy / "summary.json");
  const CommandResult result = gouge({"analyze", copy.string(), "--plots"}, logs(), "plots");
  ASSERT_EQ(result.exit_code, 0) << describe(result);
  std::cout << "[  timing  ] gouge analyze --plots took " << result.seconds << " s\n";
  for (const std::string name : {"friction_thickness", "psd", "slip_sizes", "forces", "slices"}) {
    const fs::path png = copy / "plots" / (name + ".png");
    const fs::path svg = copy / "plots" / (name + ".svg");
    ASSERT_TRUE(fs::exists(png)) << png;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    EXPECT_GT(fs::file_size(png), 0u) << png;
    EXPECT_GT(fs::file_size(svg), 0u) << svg;
    EXPECT_TRUE(read_bytes(png).starts_with("\x89PNG\r\n\x1a\n")) << png;
    EXPECT_NE(read_bytes(svg).find("<svg"), std::string::npos) << svg;
  }
  EXPECT_EQ(names(contents(copy / "plots")).size(), 10u);

  ASSERT_TRUE(fs::exists(copy / "analysis.h5"));
  json again = read_json(copy / "summary.json");
  json own = read_json(run_directory() / "summary.json");
  EXPECT_EQ(again["run_directory"].get<std::string>(),
            fs::absolute(copy).lexically_normal().string());
  again.erase("run_directory");
  own.erase("run_directory");
  EXPECT_EQ(again, own) << "gouge analyze:\n" << again.dump(2) << "\ngouge run:\n" << own.dump(2);
}

// summary.json holds every key of the README, and its values agree with each other, with
// analysis.h5 and with run.h5: counts against the datasets' lengths, breakage against
// /events/breakage, the fragmentation types against their histogram, the parameters against
// the defaults and the values given to the run.
TEST_F(AnalyzeRun, SummaryHasTheReadmeKeysWithConsistentValues) {
  const json summary = read_json(run_directory() / "summary.json");
  const auto expect_keys = [](const json& object, const std::vector<std::string>& keys,
                              const std::string& where) {
    ASSERT_TRUE(object.is_object()) << where;
    for (const std::string& key : keys)
      EXPECT_TRUE(object.contains(key)) << where << "." << key;
  };
  expect_keys(summary,
              {"format", "format_version", "run_directory", "window", "run_end", "parameters",
               "friction", "thickness", "slips", "major_slips", "breakage", "psd", "forces"},
              "summary");
  EXPECT_EQ(summary["format"], "gouge-analysis-summary");
  EXPECT_EQ(summary["format_version"], 1);
  EXPECT_EQ(summary["run_directory"].get<std::string>(),
            fs::absolute(run_directory()).lexically_normal().string());

  const json& parameters = summary["parameters"];
  expect_keys(parameters,
              {"threshold", "major_threshold", "merge_steps", "reversal", "microslip_min",
               "type_onset_window", "type_after_window", "critical_strength"},
              "parameters");
  EXPECT_DOUBLE_EQ(parameters["threshold"].get<double>(), default_threshold);
  EXPECT_DOUBLE_EQ(parameters["major_threshold"].get<double>(), default_major_threshold);
  EXPECT_EQ(parameters["merge_steps"].get<std::int64_t>(), default_merge_steps);
  EXPECT_DOUBLE_EQ(parameters["critical_strength"].get<double>(), critical_strength);

  expect_keys(summary["friction"], {"mean", "deviation"}, "friction");
  expect_keys(summary["thickness"], {"mean", "change"}, "thickness");
  const double friction_mean = summary["friction"]["mean"].get<double>();
  EXPECT_GT(friction_mean, 0.0);
  EXPECT_LT(friction_mean, 1.0);
  EXPECT_GT(summary["thickness"]["mean"].get<double>(), 0.0);

  const Handle file = open_hdf5(run_directory() / "analysis.h5");
  ASSERT_TRUE(file.valid());
  const Handle analysis(H5Gopen2(file.get(), "analysis", H5P_DEFAULT), H5Gclose);
  ASSERT_TRUE(analysis.valid());

  for (const std::string group : {"slips", "major_slips"}) {
    const json& slips = summary[group];
    expect_keys(slips,
                {"threshold", "count", "with_breakage", "percent_with_breakage", "mean_drop",
                 "recurrence_mean", "recurrence_deviation"},
                group);
    const std::size_t count = slips["count"].get<std::size_t>();
    const std::size_t with_breakage = slips["with_breakage"].get<std::size_t>();
    EXPECT_GE(count, with_breakage) << group;
    EXPECT_DOUBLE_EQ(slips["threshold"].get<double>(),
                     group == "slips" ? parameters["threshold"].get<double>()
                                      : parameters["major_threshold"].get<double>());
    const Slips table = read_slips(analysis.get(), group);
    EXPECT_EQ(table.friction_drop.size(), count) << group;
    EXPECT_EQ(
        static_cast<std::size_t>(std::count_if(table.broken.begin(), table.broken.end(),
                                               [](std::int64_t grains) { return grains > 0; })),
        with_breakage)
        << group;
    if (count > 0) {
      EXPECT_NEAR(slips["percent_with_breakage"].get<double>(),
                  100.0 * static_cast<double>(with_breakage) / static_cast<double>(count), 1e-9)
          << group;
      double sum = 0.0;
      for (double drop : table.friction_drop)
        sum += drop;
      EXPECT_NEAR(slips["mean_drop"].get<double>(), sum / static_cast<double>(count), 1e-12)
          << group;
    }
    // A recurrence time needs two slips.
    EXPECT_EQ(slips["recurrence_mean"].is_null(), count < 2) << group;
  }
  EXPECT_GT(summary["slips"]["count"].get<std::size_t>(), 0u) << "the shared run has no slip";

  // The major slips are the slips whose drop exceeds the larger threshold: a subset (each one
  // the same event as a slip, with the same drop), so there are never more of them.
  EXPECT_LE(summary["major_slips"]["count"].get<std::size_t>(),
            summary["slips"]["count"].get<std::size_t>());
  const Slips slips = read_slips(analysis.get(), "slips");
  const Slips major = read_slips(analysis.get(), "major_slips");
  for (std::size_t major_index = 0; major_index < major.friction_drop.size(); ++major_index) {
    bool inside = false;
    for (std::size_t slip_index = 0; slip_index < slips.friction_drop.size(); ++slip_index) {
      if (slips.start_step[slip_index] <= major.start_step[major_index] &&
          major.end_step[major_index] <= slips.end_step[slip_index]) {
        inside = true;
        EXPECT_LE(major.friction_drop[major_index], slips.friction_drop[slip_index])
            << "major slip " << major_index;
      }
    }
    EXPECT_TRUE(inside) << "major slip " << major_index << " (steps "
                        << major.start_step[major_index] << "–" << major.end_step[major_index]
                        << ") lies inside no slip";
  }

  EXPECT_EQ(summary["microslips"].get<std::size_t>(),
            shape(analysis.get(), "microslips/friction_drop").at(0));

  // Breakage against run.h5 and against the fragmentation table.
  const json& breakage = summary["breakage"];
  expect_keys(breakage, {"broken_in_window", "broken_total", "fragmentation_events", "types"},
              "breakage");
  const double shear_start_time = double_attribute(analysis.get(), "shear_start_time");
  {
    const output::RunFile run = output::RunFile::open(run_directory(), output::Access::read_only);
    const std::vector<output::BreakageEvent> events = run.read_breakage_events();
    EXPECT_EQ(breakage["broken_total"].get<std::size_t>(), events.size());
    EXPECT_EQ(breakage["broken_total"].get<std::size_t>(), run.breakage_events());
    EXPECT_GT(events.size(), 0u) << "the shared run broke no grain";
    const std::size_t in_window =
        std::count_if(events.begin(), events.end(), [&](const output::BreakageEvent& event) {
          const double time = event.time - shear_start_time;
          return time >= window_start && time <= window_end;
        });
    EXPECT_EQ(breakage["broken_in_window"].get<std::size_t>(), in_window);
  }
  const std::vector<std::int64_t> types = read_integers(analysis.get(), "fragmentation/type");
  const std::vector<std::int64_t> broken = read_integers(analysis.get(), "fragmentation/broken");
  EXPECT_EQ(breakage["fragmentation_events"].get<std::size_t>(), types.size());
  std::int64_t broken_sum = 0;
  for (std::int64_t grains : broken)
    broken_sum += grains;
  EXPECT_EQ(breakage["broken_in_window"].get<std::int64_t>(), broken_sum);
  expect_keys(breakage["types"], {"0", "1", "2", "3"}, "breakage.types");
  std::size_t type_sum = 0;
  for (int type = 0; type <= 3; ++type) {
    const std::size_t count = breakage["types"][std::to_string(type)].get<std::size_t>();
    type_sum += count;
    EXPECT_EQ(count, static_cast<std::size_t>(std::count(types.begin(), types.end(), type)))
        << "type " << type;
  }
  EXPECT_EQ(type_sum, breakage["fragmentation_events"].get<std::size_t>());

  // The last snapshot's size distribution and the mean forces.
  const json& psd = summary["psd"];
  expect_keys(psd, {"time", "fractal_dimension", "error", "fit_min", "fit_max"}, "psd");
  const std::vector<double> psd_time = read_doubles(analysis.get(), "psd/time");
  const std::vector<double> dimension = read_doubles(analysis.get(), "psd/fractal_dimension");
  ASSERT_FALSE(psd_time.empty());
  EXPECT_DOUBLE_EQ(psd["time"].get<double>(), psd_time.back());
  if (std::isfinite(dimension.back())) {
    EXPECT_DOUBLE_EQ(psd["fractal_dimension"].get<double>(), dimension.back());
  } else {
    EXPECT_TRUE(psd["fractal_dimension"].is_null());
  }
  expect_keys(summary["forces"], {"mean_normal", "mean_tangential", "coordination"}, "forces");
  EXPECT_GT(summary["forces"]["mean_normal"].get<double>(), 0.0);
  EXPECT_GT(summary["forces"]["coordination"].get<double>(), 0.0);
}

// analysis.h5 has the README's attributes and datasets, with consistent shapes: the fields of
// a slip group all of one length k and its recurrence k − 1; the fragmentation table of one
// length, types 0–3 and slip indices into slips; psd/cumulative [psd/time, psd/diameter] and
// the force distributions likewise; N(>= d) never rising with d; one psd row per snapshot taken
// while shearing, at that snapshot's shear time.
TEST_F(AnalyzeRun, AnalysisFileHasTheReadmeDatasetsWithConsistentShapes) {
  const Handle file = open_hdf5(run_directory() / "analysis.h5");
  ASSERT_TRUE(file.valid());
  const Handle analysis(H5Gopen2(file.get(), "analysis", H5P_DEFAULT), H5Gclose);
  ASSERT_TRUE(analysis.valid());
  const hid_t root = analysis.get();
  EXPECT_EQ(string_attribute(root, "format"), "gouge-analysis");
  EXPECT_EQ(integer_attribute(root, "format_version"), 1);
  for (const std::string name : {"shear_start_time", "window_start", "window_end", "threshold",
                                 "major_threshold", "merge_steps", "reversal", "microslip_min",
                                 "type_onset_window", "type_after_window", "run_end"})
    EXPECT_GT(H5Aexists(root, name.c_str()), 0) << name;
  const double threshold = double_attribute(root, "threshold");
  const double microslip_min = double_attribute(root, "microslip_min");

  const std::vector<std::string> fields = {"start_time",
                                           "end_time",
                                           "start_step",
                                           "end_step",
                                           "friction_drop",
                                           "thickness_change",
                                           "elastic_energy_change",
                                           "kinetic_energy_change",
                                           "kinetic_energy_peak",
                                           "broken"};
  std::map<std::string, hsize_t> lengths;
  for (const std::string group : {"slips", "major_slips", "microslips"}) {
    const hsize_t length = shape(root, group + "/start_time").at(0);
    lengths[group] = length;
    for (const std::string& field : fields)
      EXPECT_EQ(shape(root, group + "/" + field), std::vector<hsize_t>{length})
          << group << "/" << field;
    EXPECT_EQ(shape(root, group + "/recurrence"), std::vector<hsize_t>{length > 0 ? length - 1 : 0})
        << group;
    const Handle slip_group(H5Gopen2(root, group.c_str(), H5P_DEFAULT), H5Gclose);
    for (const std::string name : {"threshold", "recurrence_mean", "recurrence_deviation"})
      EXPECT_GT(H5Aexists(slip_group.get(), name.c_str()), 0) << group << " " << name;
    // Each event: inside the window, in time order, a drop of the group's size.
    const Slips table = read_slips(root, group);
    const double group_threshold = double_attribute(slip_group.get(), "threshold");
    for (std::size_t k = 0; k < table.friction_drop.size(); ++k) {
      EXPECT_GE(table.start_time[k], window_start) << group << " " << k;
      EXPECT_LE(table.end_time[k], window_end) << group << " " << k;
      EXPECT_LT(table.start_step[k], table.end_step[k]) << group << " " << k;
      EXPECT_LT(table.start_time[k], table.end_time[k]) << group << " " << k;
      if (k > 0) {
        EXPECT_GT(table.start_time[k], table.end_time[k - 1]) << group << " " << k;
      }
      if (group == "microslips") {
        EXPECT_GE(table.friction_drop[k], microslip_min) << k;
        EXPECT_LE(table.friction_drop[k], threshold) << k;
      } else {
        EXPECT_GT(table.friction_drop[k], group_threshold) << group << " " << k;
      }
    }
  }

  const hsize_t fragmentation = shape(root, "fragmentation/time").at(0);
  EXPECT_GT(fragmentation, 0u) << "the shared run has no fragmentation event in the window";
  for (const std::string field : {"time", "step", "broken", "type", "slip"})
    EXPECT_EQ(shape(root, "fragmentation/" + field), std::vector<hsize_t>{fragmentation}) << field;
  const std::vector<std::int64_t> types = read_integers(root, "fragmentation/type");
  const std::vector<std::int64_t> slip_of = read_integers(root, "fragmentation/slip");
  const std::vector<std::int64_t> broken = read_integers(root, "fragmentation/broken");
  const std::vector<double> fragmentation_time = read_doubles(root, "fragmentation/time");
  for (std::size_t event = 0; event < types.size(); ++event) {
    EXPECT_GE(types[event], 0) << event;
    EXPECT_LE(types[event], 3) << event;
    EXPECT_GE(broken[event], 1) << event;
    EXPECT_GE(fragmentation_time[event], window_start) << event;
    EXPECT_LE(fragmentation_time[event], window_end) << event;
    // Types 2 and 3 name their slip, the others none.
    if (types[event] == 2 || types[event] == 3) {
      EXPECT_GE(slip_of[event], 0) << event;
      EXPECT_LT(slip_of[event], static_cast<std::int64_t>(lengths["slips"])) << event;
    } else {
      EXPECT_EQ(slip_of[event], -1) << event;
    }
  }

  // Size distributions.
  const hsize_t snapshots = shape(root, "psd/time").at(0);
  const hsize_t diameters = shape(root, "psd/diameter").at(0);
  EXPECT_GT(snapshots, 0u);
  EXPECT_GT(diameters, 1u);
  EXPECT_EQ(shape(root, "psd/cumulative"), (std::vector<hsize_t>{snapshots, diameters}));
  for (const std::string field :
       {"fractal_dimension", "fractal_dimension_error", "fit_min", "fit_max"})
    EXPECT_EQ(shape(root, "psd/" + field), std::vector<hsize_t>{snapshots}) << field;
  const std::vector<double> diameter = read_doubles(root, "psd/diameter");
  for (std::size_t bin = 1; bin < diameter.size(); ++bin)
    EXPECT_GT(diameter[bin], diameter[bin - 1]) << bin;
  const auto expect_never_rising = [](const std::vector<double>& cumulative, std::size_t columns,
                                      const std::string& what) {
    for (std::size_t row = 0; columns > 0 && row < cumulative.size() / columns; ++row)
      for (std::size_t bin = 0; bin < columns; ++bin) {
        EXPECT_GE(cumulative[row * columns + bin], 0.0) << what << " [" << row << "," << bin << "]";
        if (bin > 0) {
          EXPECT_LE(cumulative[row * columns + bin], cumulative[row * columns + bin - 1])
              << what << " [" << row << "," << bin << "]";
        }
      }
  };
  expect_never_rising(read_doubles(root, "psd/cumulative"), diameters, "psd/cumulative");

  // Contact-force distributions.
  EXPECT_EQ(shape(root, "forces/time"), std::vector<hsize_t>{snapshots});
  const hsize_t normal_edges = shape(root, "forces/normal_edges").at(0);
  const hsize_t tangential_edges = shape(root, "forces/tangential_edges").at(0);
  EXPECT_EQ(shape(root, "forces/normal_cumulative"),
            (std::vector<hsize_t>{snapshots, normal_edges}));
  EXPECT_EQ(shape(root, "forces/tangential_cumulative"),
            (std::vector<hsize_t>{snapshots, tangential_edges}));
  for (const std::string field : {"mean_normal", "mean_tangential", "coordination"})
    EXPECT_EQ(shape(root, "forces/" + field), std::vector<hsize_t>{snapshots}) << field;
  expect_never_rising(read_doubles(root, "forces/normal_cumulative"), normal_edges,
                      "forces/normal_cumulative");
  expect_never_rising(read_doubles(root, "forces/tangential_cumulative"), tangential_edges,
                      "forces/tangential_cumulative");
  EXPECT_EQ(read_doubles(root, "forces/time"), read_doubles(root, "psd/time"));

  // One row per snapshot of run.h5 taken while shearing, at its shear time.
  const double shear_start_time = double_attribute(root, "shear_start_time");
  std::vector<double> shear_snapshot_time;
  {
    const output::RunFile run = output::RunFile::open(run_directory(), output::Access::read_only);
    for (const output::SnapshotSummary& snapshot : run.snapshots())
      if (snapshot.time - shear_start_time >= 0.0)
        shear_snapshot_time.push_back(snapshot.time - shear_start_time);
  }
  const std::vector<double> psd_time = read_doubles(root, "psd/time");
  ASSERT_EQ(psd_time.size(), shear_snapshot_time.size());
  for (std::size_t snapshot = 0; snapshot < psd_time.size(); ++snapshot)
    EXPECT_DOUBLE_EQ(psd_time[snapshot], shear_snapshot_time[snapshot]) << snapshot;
}

// run.h5 reaches the analysis through its external link /analysis: the link exists, is
// external, and H5Oopen of analysis/slips/friction_drop from run.h5 opens the dataset, which
// reads the same values as analysis.h5 itself.
TEST_F(AnalyzeRun, RunFileReachesTheAnalysisThroughItsExternalLink) {
  std::vector<double> direct;
  {
    const Handle file = open_hdf5(run_directory() / "analysis.h5");
    ASSERT_TRUE(file.valid());
    direct = read_doubles(file.get(), "analysis/slips/friction_drop");
  }
  const Handle run = open_hdf5(run_directory() / "run.h5");
  ASSERT_TRUE(run.valid());
  ASSERT_GT(H5Lexists(run.get(), "analysis", H5P_DEFAULT), 0);
  H5L_info_t information{};
  ASSERT_GE(H5Lget_info(run.get(), "analysis", &information, H5P_DEFAULT), 0);
  EXPECT_EQ(information.type, H5L_TYPE_EXTERNAL);
  ASSERT_GT(H5Lexists(run.get(), "analysis/slips", H5P_DEFAULT), 0);
  ASSERT_GT(H5Lexists(run.get(), "analysis/slips/friction_drop", H5P_DEFAULT), 0);
  const Handle dataset(H5Oopen(run.get(), "analysis/slips/friction_drop", H5P_DEFAULT), H5Oclose);
  ASSERT_TRUE(dataset.valid());
  EXPECT_EQ(H5Iget_type(dataset.get()), H5I_DATASET);
  EXPECT_EQ(read_doubles(run.get(), "analysis/slips/friction_drop"), direct);
}

// Physics, independent of the analysis code: from run.h5's series on the shear clock (time −
// shear_start_time), the largest single friction fall in the window, max over i < j of
// μ_i − μ_j. No slip's drop exceeds it (every event lies in the window), and when it exceeds
// the threshold the largest slip drop equals it: merging only joins drops, and a stick-slip fall
// of that size is one drop, or drops within merge_steps, above the threshold (a staircase of
// drops each below the threshold would escape, but it is not what a stick-slip layer does).
TEST_F(AnalyzeRun, LargestSlipDropIsTheLargestFrictionFallInTheWindow) {
  double shear_start_time = 0.0, threshold = 0.0;
  std::vector<double> drops;
  {
    const Handle file = open_hdf5(run_directory() / "analysis.h5");
    ASSERT_TRUE(file.valid());
    const Handle analysis(H5Gopen2(file.get(), "analysis", H5P_DEFAULT), H5Gclose);
    ASSERT_TRUE(analysis.valid());
    shear_start_time = double_attribute(analysis.get(), "shear_start_time");
    threshold = double_attribute(analysis.get(), "threshold");
    drops = read_doubles(analysis.get(), "slips/friction_drop");
  }
  const output::RunFile run = output::RunFile::open(run_directory(), output::Access::read_only);
  const std::vector<double> time = run.read_series("time");
  const std::vector<double> friction = run.read_series("friction");
  const std::vector<double> phase = run.read_series("phase");
  ASSERT_EQ(time.size(), friction.size());
  ASSERT_EQ(time.size(), phase.size());

  // Shearing began between the last row before the shearing phase (run/phase.hpp: 2) and the
  // first row in it.
  const std::size_t first_shear = static_cast<std::size_t>(
      std::find_if(phase.begin(), phase.end(), [](double p) { return p >= 2.0; }) - phase.begin());
  ASSERT_GT(first_shear, 0u);
  ASSERT_LT(first_shear, phase.size());
  EXPECT_GE(shear_start_time, time[first_shear - 1]);
  EXPECT_LE(shear_start_time, time[first_shear]);

  double highest = -std::numeric_limits<double>::infinity(), largest_fall = 0.0;
  std::size_t rows = 0;
  for (std::size_t row = 0; row < time.size(); ++row) {
    const double shear_time = time[row] - shear_start_time;
    if (shear_time < window_start || shear_time > window_end) continue;
    ++rows;
    largest_fall = std::max(largest_fall, highest - friction[row]);
    highest = std::max(highest, friction[row]);
  }
  ASSERT_GT(rows, 100u);
  std::cout << "[  physics ] largest friction fall in the window " << largest_fall << " over "
            << rows << " rows\n";
  for (std::size_t slip = 0; slip < drops.size(); ++slip)
    EXPECT_LE(drops[slip], largest_fall) << "slip " << slip;
  ASSERT_GT(largest_fall, threshold) << "the shared run has no friction fall above the threshold";
  ASSERT_FALSE(drops.empty());
  EXPECT_DOUBLE_EQ(*std::max_element(drops.begin(), drops.end()), largest_fall);
}

// --threshold 0.5 gives no more slips than the default 0.01, each one larger than 0.5, and the
// threshold is what the files record. (At 0.5, above the run's largest fall, that is none.)
TEST_F(AnalyzeRun, AHigherThresholdGivesNoMoreSlips) {
  const fs::path copy = copy_of_run();
  const CommandResult result =
      gouge({"analyze", copy.string(), "--threshold", "0.5"}, logs(), "threshold");
  ASSERT_EQ(result.exit_code, 0) << describe(result);
  const json high = read_json(copy / "summary.json");
  const json standard = read_json(run_directory() / "summary.json");
  EXPECT_DOUBLE_EQ(high["parameters"]["threshold"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(high["slips"]["threshold"].get<double>(), 0.5);
  EXPECT_LE(high["slips"]["count"].get<std::size_t>(),
            standard["slips"]["count"].get<std::size_t>());
  const Handle file = open_hdf5(copy / "analysis.h5");
  ASSERT_TRUE(file.valid());
  const Handle analysis(H5Gopen2(file.get(), "analysis", H5P_DEFAULT), H5Gclose);
  ASSERT_TRUE(analysis.valid());
  EXPECT_DOUBLE_EQ(double_attribute(analysis.get(), "threshold"), 0.5);
  const std::vector<double> drops = read_doubles(analysis.get(), "slips/friction_drop");
  EXPECT_EQ(drops.size(), high["slips"]["count"].get<std::size_t>());
  for (double drop : drops)
    EXPECT_GT(drop, 0.5);
}

// --merge-steps 0: with no merging, a slip is one drop above the threshold, so the major slips
// are a subset of the slips (the same peak and trough steps) and major_slips.count <= slips.count.
TEST_F(AnalyzeRun, WithoutMergingEveryMajorSlipIsASlip) {
  const fs::path copy = copy_of_run();
  const CommandResult result =
      gouge({"analyze", copy.string(), "--merge-steps", "0"}, logs(), "merge");
  ASSERT_EQ(result.exit_code, 0) << describe(result);
  const json summary = read_json(copy / "summary.json");
  EXPECT_EQ(summary["parameters"]["merge_steps"].get<std::int64_t>(), 0);
  EXPECT_LE(summary["major_slips"]["count"].get<std::size_t>(),
            summary["slips"]["count"].get<std::size_t>());
  const Handle file = open_hdf5(copy / "analysis.h5");
  ASSERT_TRUE(file.valid());
  const Slips slips = read_slips(file.get(), "analysis/slips");
  const Slips major = read_slips(file.get(), "analysis/major_slips");
  EXPECT_GT(major.friction_drop.size(), 0u);
  for (std::size_t major_index = 0; major_index < major.friction_drop.size(); ++major_index) {
    bool found = false;
    for (std::size_t slip_index = 0; slip_index < slips.friction_drop.size(); ++slip_index)
      if (slips.start_step[slip_index] == major.start_step[major_index] &&
          slips.end_step[slip_index] == major.end_step[major_index]) {
        found = true;
        EXPECT_DOUBLE_EQ(slips.friction_drop[slip_index], major.friction_drop[major_index])
            << major_index;
      }
    EXPECT_TRUE(found) << "major slip " << major_index << " is no slip";
  }
}

// ---------------------------------------------------------------------------------------------
// Refusals: exit code 2, one message on stderr naming the path or the problem, nothing written.

// --window with END beyond the run's end: refused with a message naming run.h5 and the run's
// length (0.003 s of shearing); analysis.h5, summary.json and run.h5 stay byte for byte what
// they were, and nothing is added (no plots, no temporary).
TEST_F(AnalyzeRunRefusals, AWindowBeyondTheRunsEndOverwritesNothing) {
  const fs::path copy = copy_of_run();
  const std::map<std::string, std::string> before = contents(copy);
  const CommandResult result =
      gouge({"analyze", copy.string(), "--window", "0.001,0.01", "--plots"}, logs(), "beyond");
  expect_refused(result, {(copy / "run.h5").string(), "sheared for 0.003 s", "0.01"});
  const std::map<std::string, std::string> after = contents(copy);
  EXPECT_EQ(names(after), names(before));
  EXPECT_TRUE(after.at("analysis.h5") == before.at("analysis.h5"));
  EXPECT_TRUE(after.at("summary.json") == before.at("summary.json"));
  EXPECT_TRUE(after == before);
}

// --window 0.3,0.1 (END before START): refused naming the option and its value; the run's
// files stay as they were.
TEST_F(AnalyzeRunRefusals, AWindowThatEndsBeforeItStarts) {
  const fs::path copy = copy_of_run();
  const std::map<std::string, std::string> before = contents(copy);
  const CommandResult result =
      gouge({"analyze", copy.string(), "--window", "0.3,0.1"}, logs(), "reversed");
  expect_refused(result, {"--window", "0.3,0.1"});
  EXPECT_TRUE(contents(copy) == before);
}

// A run.h5 cut to half its size (an interrupted copy): refused naming the file and that it is
// truncated; the directory still holds only the cut file.
TEST_F(AnalyzeRunRefusals, ATruncatedRunFile) {
  const fs::path directory = scratch_.path() / "truncated";
  fs::create_directories(directory);
  fs::copy_file(run_directory() / "run.h5", directory / "run.h5");
  fs::resize_file(directory / "run.h5", fs::file_size(directory / "run.h5") / 2);
  const std::map<std::string, std::string> before = contents(directory);
  const CommandResult result = gouge({"analyze", directory.string()}, logs(), "truncated");
  expect_refused(result, {(directory / "run.h5").string(), "truncated"});
  EXPECT_TRUE(contents(directory) == before);
}

// A directory that does not exist: refused naming it; it is not created.
TEST(AnalyzeBadInput, ADirectoryThatDoesNotExist) {
  const TemporaryDirectory scratch("gouge-analyze-");
  const fs::path directory = scratch.path() / "missing";
  const CommandResult result =
      gouge({"analyze", directory.string()}, scratch.path() / "logs", "missing");
  expect_refused(result, {directory.string(), "no such run directory"});
  EXPECT_FALSE(fs::exists(directory));
}

// A directory without run.h5: refused naming the directory and run.h5; it stays empty.
TEST(AnalyzeBadInput, ADirectoryWithoutARunFile) {
  const TemporaryDirectory scratch("gouge-analyze-");
  const fs::path directory = scratch.path() / "empty";
  fs::create_directories(directory);
  const CommandResult result =
      gouge({"analyze", directory.string()}, scratch.path() / "logs", "empty");
  expect_refused(result, {directory.string(), "run.h5"});
  EXPECT_TRUE(fs::is_empty(directory));
}

// An HDF5 file of another program named run.h5 (a dataset, no "format" attribute): refused
// naming the file and the missing format; nothing is added beside it.
TEST(AnalyzeBadInput, AForeignHdf5File) {
  const TemporaryDirectory scratch("gouge-analyze-");
  const fs::path directory = scratch.path() / "foreign";
  fs::create_directories(directory);
  {
    const Handle file(
        H5Fcreate((directory / "run.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
        H5Fclose);
    ASSERT_TRUE(file.valid());
    const hsize_t rows = 3;
    const Handle space(H5Screate_simple(1, &rows, nullptr), H5Sclose);
    const Handle dataset(H5Dcreate2(file.get(), "data", H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT,
                                    H5P_DEFAULT, H5P_DEFAULT),
                         H5Dclose);
    const double values[3] = {1.0, 2.0, 3.0};
    ASSERT_GE(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), 0);
  }
  const std::map<std::string, std::string> before = contents(directory);
  const CommandResult result =
      gouge({"analyze", directory.string()}, scratch.path() / "logs", "foreign");
  expect_refused(result, {(directory / "run.h5").string(), "format"});
  EXPECT_TRUE(contents(directory) == before);
}

}  // namespace
}  // namespace gouge::test
