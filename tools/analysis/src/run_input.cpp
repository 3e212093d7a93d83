// Reading a run for the analysis (run_input.hpp).
#include "run_input.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "output/output_error.hpp"

namespace gouge::analysis::detail {

namespace {

constexpr double shearing_phase = 2.0;  // run/phase.hpp: 2 shearing, 3 finished

std::vector<double> column(const output::RunFile& file, std::string_view name) {
  const auto& columns = file.series_columns();
  if (std::find(columns.begin(), columns.end(), name) == columns.end())
    throw AnalysisInputError(
        fmt::format("{}: the series has no column '{}' (a run file of an "
                    "older or foreign program?)",
                    file.hdf5_path().string(), name));
  return file.read_series(name);
}

}  // namespace

RunInput read_run(const std::filesystem::path& run_directory, const AnalysisSettings& settings) {
  const std::filesystem::path run_path = run_directory / "run.h5";
  if (!std::filesystem::is_directory(run_directory))
    throw AnalysisInputError(fmt::format("{}: no such run directory", run_directory.string()));
  if (!std::filesystem::exists(run_path))
    throw AnalysisInputError(
        fmt::format("{} holds no run: there is no run.h5 in it", run_directory.string()));
  RunInput input{.file = [&] {
    try {
      return output::RunFile::open(run_directory, output::Access::read_only);
    } catch (const output::OutputError& error) {
      throw AnalysisInputError(error.what());
    }
  }()};
  const output::RunFile& file = input.file;
  try {
    // The particle file of a generated run may since have moved; the analysis needs none of it.
    input.config = config::parse_config(file.config(), {"sample.particle_file="}, "default",
                                        run_path.string() + " (its config)");
  } catch (const config::ConfigError& error) {
    throw AnalysisInputError(fmt::format("{}: the run's stored configuration does not load: {}",
                                         run_path.string(), error.what()));
  }

  std::vector<double> time, phase, displacement, friction, thickness, elastic, kinetic, normal,
      tangential, coordination, step;
  try {
    time = column(file, "time");
    phase = column(file, "phase");
    displacement = column(file, "shear_displacement");
    friction = column(file, "friction");
    thickness = column(file, "thickness");
    elastic = column(file, "elastic_energy");
    kinetic = column(file, "kinetic_energy");
    normal = column(file, "mean_normal_force");
    tangential = column(file, "mean_tangential_force");
    coordination = column(file, "coordination");
    step = column(file, "step");
  } catch (const output::OutputError& error) {
    throw AnalysisInputError(error.what());
  }

  // Shearing began when the bottom plate, moving at the constant shear velocity, was at
  // displacement 0: t0 = t − x / v at any shearing row (the first one here).
  const double velocity = input.config.loading.shear_velocity;
  const auto first_shear =
      std::find_if(phase.begin(), phase.end(), [](double p) { return p >= shearing_phase; });
  if (first_shear == phase.end())
    throw AnalysisInputError(fmt::format(
        "{}: the run has not begun shearing yet ({} series rows, all compaction or settling); "
        "there is nothing to analyse",
        run_path.string(), phase.size()));
  const std::size_t first = static_cast<std::size_t>(first_shear - phase.begin());
  input.shear_start_time = time[first] - displacement[first] / velocity;
  input.run_end = time.back() - input.shear_start_time;

  input.window_start = settings.window_start;
  input.window_end =
      settings.clip_to_run ? std::min(settings.window_end, input.run_end) : settings.window_end;
  // A run may stop within a fraction of a series interval of its nominal end.
  const double interval = time.size() > first + 1 ? time[first + 1] - time[first] : 0.0;
  if (input.run_end + interval < input.window_end || input.window_start >= input.window_end) {
    throw AnalysisInputError(fmt::format(
        "{}: the run sheared for {:.6g} s, too short for the analysis window {:.6g}–{:.6g} s; "
        "allowed: a window inside the run (--window START,END with END <= {:.6g})",
        run_path.string(), input.run_end, settings.window_start, settings.window_end,
        input.run_end));
  }
  for (std::size_t row = first; row < time.size(); ++row) {
    const double t = time[row] - input.shear_start_time;
    if (phase[row] < shearing_phase || t < input.window_start || t > input.window_end) continue;
    input.time.push_back(t);
    input.step.push_back(static_cast<std::int64_t>(step[row]));
    input.friction.push_back(friction[row]);
    input.thickness.push_back(thickness[row]);
    input.elastic_energy.push_back(elastic[row]);
    input.kinetic_energy.push_back(kinetic[row]);
    input.mean_normal_force.push_back(normal[row]);
    input.mean_tangential_force.push_back(tangential[row]);
    input.coordination.push_back(coordination[row]);
  }
  if (input.time.size() < 3)
    throw AnalysisInputError(fmt::format(
        "{}: the window {:.6g}–{:.6g} s holds {} series rows; allowed: a window with at least 3 "
        "(a wider window, or a smaller run.series_every)",
        run_path.string(), input.window_start, input.window_end, input.time.size()));

  try {
    const std::vector<output::BreakageEvent> events = file.read_breakage_events();
    input.broken_total = static_cast<std::int64_t>(events.size());
    for (const output::BreakageEvent& event : events) {
      const double t = event.time - input.shear_start_time;
      if (t < input.window_start || t > input.window_end) continue;
      input.breakage_time.push_back(t);
      input.breakage_step.push_back(event.step);
    }
    for (const output::SnapshotSummary& snapshot : file.snapshots()) {
      const double t = snapshot.time - input.shear_start_time;
      if (t < 0.0) continue;
      input.snapshot_index.push_back(snapshot.index);
      input.snapshot_time.push_back(t);
    }
  } catch (const output::OutputError& error) {
    throw AnalysisInputError(error.what());
  }
  return input;
}

}  // namespace gouge::analysis::detail
