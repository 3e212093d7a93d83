// The analysis of one run: read, compute, write analysis.h5, the link in
// run.h5 and summary.json (run_analysis.hpp; the layout is in README.md).
#include "gouge/analysis/run_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "config/config.hpp"
#include "distributions.hpp"
#include "output/analysis_file.hpp"
#include "output/atomic_replace.hpp"
#include "output/output_error.hpp"
#include "run_input.hpp"

namespace gouge::analysis {

namespace {

using nlohmann::json;

// NaN and infinity have no JSON spelling: they are written as null.
json number(double value) {
  return std::isfinite(value) ? json(value) : json(nullptr);
}

struct Statistics {
  double mean = 0.0, deviation = 0.0;
};
Statistics statistics(std::span<const double> values) {
  Statistics s;
  if (values.empty()) return {std::nan(""), std::nan("")};
  for (double v : values)
    s.mean += v;
  s.mean /= static_cast<double>(values.size());
  for (double v : values)
    s.deviation += (v - s.mean) * (v - s.mean);
  s.deviation = values.size() > 1 ? std::sqrt(s.deviation / static_cast<double>(values.size() - 1))
                                  : std::nan("");
  return s;
}

// The slip table: one dataset per field, and the recurrence times.
void write_slips(output::AnalysisFile& out, const std::string& group,
                 std::span<const SlipEvent> slips, double threshold) {
  std::vector<double> start_time, end_time, drop, thickness, elastic, kinetic, kinetic_peak;
  std::vector<std::int64_t> start_step, end_step, broken;
  for (const SlipEvent& e : slips) {
    start_time.push_back(e.start_time);
    end_time.push_back(e.end_time);
    start_step.push_back(e.start_step);
    end_step.push_back(e.end_step);
    drop.push_back(e.friction_drop);
    thickness.push_back(e.thickness_change);
    elastic.push_back(e.elastic_energy_change);
    kinetic.push_back(e.kinetic_energy_change);
    kinetic_peak.push_back(e.kinetic_energy_peak);
    broken.push_back(e.broken);
  }
  out.write(group + "/start_time", start_time);
  out.write(group + "/end_time", end_time);
  out.write(group + "/start_step", start_step);
  out.write(group + "/end_step", end_step);
  out.write(group + "/friction_drop", drop);
  out.write(group + "/thickness_change", thickness);
  out.write(group + "/elastic_energy_change", elastic);
  out.write(group + "/kinetic_energy_change", kinetic);
  out.write(group + "/kinetic_energy_peak", kinetic_peak);
  out.write(group + "/broken", broken);
  const Recurrence r = recurrence(slips);
  out.write(group + "/recurrence", r.intervals);
  out.attribute(group, "threshold", threshold);
  out.attribute(group, "recurrence_mean", r.mean);
  out.attribute(group, "recurrence_deviation", r.deviation);
}

// Slip events with at least one grain broken inside them (paper Fig. 6, red bars).
std::size_t count_with_breakage(std::span<const SlipEvent> slips) {
  return static_cast<std::size_t>(
      std::count_if(slips.begin(), slips.end(), [](const SlipEvent& e) { return e.broken > 0; }));
}

json slip_summary(std::span<const SlipEvent> slips, double threshold) {
  const std::size_t with_breakage = count_with_breakage(slips);
  std::vector<double> drops;
  for (const SlipEvent& e : slips)
    drops.push_back(e.friction_drop);
  const Recurrence r = recurrence(slips);
  const double count = static_cast<double>(slips.size());
  return {{"threshold", threshold},
          {"count", slips.size()},
          {"with_breakage", with_breakage},
          {"percent_with_breakage",
           number(count > 0 ? 100.0 * static_cast<double>(with_breakage) / count : std::nan(""))},
          {"mean_drop", number(statistics(drops).mean)},
          {"recurrence_mean", number(r.mean)},
          {"recurrence_deviation", number(r.deviation)}};
}

void write_distributions(output::AnalysisFile& out, const detail::Distributions& d) {
  const std::size_t snapshots = d.time.size();
  out.write("psd/time", d.time);
  out.write("psd/diameter", d.diameter);
  out.write("psd/cumulative", d.size_cumulative, d.diameter.size());
  std::vector<double> dimension, error, fit_min, fit_max;
  for (const PowerLawFit& fit : d.fits) {
    dimension.push_back(fit.valid ? fit.exponent : std::nan(""));
    error.push_back(fit.valid ? fit.error : std::nan(""));
    fit_min.push_back(fit.lower);
    fit_max.push_back(fit.upper);
  }
  out.write("psd/fractal_dimension", dimension);
  out.write("psd/fractal_dimension_error", error);
  out.write("psd/fit_min", fit_min);
  out.write("psd/fit_max", fit_max);
  out.write("forces/time", d.time);
  out.write("forces/normal_edges", d.normal_edges);
  out.write("forces/tangential_edges", d.tangential_edges);
  out.write("forces/normal_cumulative", d.normal_cumulative,
            snapshots > 0 ? d.normal_edges.size() : 0);
  out.write("forces/tangential_cumulative", d.tangential_cumulative,
            snapshots > 0 ? d.tangential_edges.size() : 0);
  out.write("forces/mean_normal", d.mean_normal);
  out.write("forces/mean_tangential", d.mean_tangential);
  out.write("forces/coordination", d.coordination);
}

}  // namespace

AnalysisSettings settings_from_config(const std::string& config_toml) {
  const config::Config c =
      config::parse_config(config_toml, {"sample.particle_file="}, "default", "the run's config");
  const config::AnalysisConfig& a = c.analysis;
  AnalysisSettings s;
  s.window_start = a.window_start;
  s.window_end = a.window_end;
  s.slips = {.threshold = a.threshold, .merge_steps = a.merge_steps, .reversal = a.reversal};
  s.major_threshold = a.major_threshold;
  s.microslip_min = a.microslip_min;
  s.types = {.onset = a.type_onset_window, .after = a.type_after_window};
  s.psd_fit_min = a.psd_fit_min;
  s.psd_fit_max = a.psd_fit_max;
  return s;
}

AnalysisReport analyze_run(const std::filesystem::path& run_directory,
                           const AnalysisSettings& settings) {
  detail::RunInput input = detail::read_run(run_directory, settings);
  const SeriesView series = input.series();

  const std::vector<SlipEvent> slips =
      find_slip_events(series, input.breakage_time, settings.slips);
  // The major slips are the slip events whose drop exceeds the larger threshold: a subset, so
  // that the two counts of paper Fig. 7 describe the same events. (Detecting afresh with the
  // larger threshold would merge differently: small slips that chain big ones into one event at
  // 0.01 are not there at 0.06, and there would be more "major" events than events.)
  std::vector<SlipEvent> major_slips;
  for (const SlipEvent& e : slips)
    if (e.friction_drop > settings.major_threshold) major_slips.push_back(e);
  const std::vector<SlipEvent> microslips =
      find_microslips(series, input.breakage_time, settings.slips, settings.microslip_min);
  std::vector<FragmentationEvent> fragmentation =
      group_fragmentation(input.breakage_time, input.breakage_step);
  classify(fragmentation, slips, microslips, settings.types);
  const detail::Distributions distributions = [&] {
    try {
      return detail::snapshot_distributions(input, settings);
    } catch (const output::OutputError& error) {
      throw AnalysisInputError(error.what());
    }
  }();

  output::AnalysisFile out(run_directory);
  out.attribute("", "shear_start_time", input.shear_start_time);
  out.attribute("", "run_end", input.run_end);
  out.attribute("", "window_start", input.window_start);
  out.attribute("", "window_end", input.window_end);
  out.attribute("", "threshold", settings.slips.threshold);
  out.attribute("", "major_threshold", settings.major_threshold);
  out.attribute("", "merge_steps", settings.slips.merge_steps);
  out.attribute("", "reversal", settings.slips.reversal);
  out.attribute("", "microslip_min", settings.microslip_min);
  out.attribute("", "type_onset_window", settings.types.onset);
  out.attribute("", "type_after_window", settings.types.after);
  write_slips(out, "slips", slips, settings.slips.threshold);
  write_slips(out, "major_slips", major_slips, settings.major_threshold);
  write_slips(out, "microslips", microslips, settings.slips.threshold);
  {
    std::vector<double> time;
    std::vector<std::int64_t> step, broken, type, slip;
    for (const FragmentationEvent& f : fragmentation) {
      time.push_back(f.time);
      step.push_back(f.step);
      broken.push_back(f.broken);
      type.push_back(f.type);
      slip.push_back(f.slip);
    }
    out.write("fragmentation/time", time);
    out.write("fragmentation/step", step);
    out.write("fragmentation/broken", broken);
    out.write("fragmentation/type", type);
    out.write("fragmentation/slip", slip);
  }
  write_distributions(out, distributions);
  out.commit();
  input.file.close();  // the link is written through a handle of its own, which HDF5 refuses
                       // while this one is open
  output::link_analysis(run_directory);

  // summary.json
  const Statistics friction = statistics(input.friction);
  const Statistics thickness = statistics(input.thickness);
  json types = {{"0", 0}, {"1", 0}, {"2", 0}, {"3", 0}};
  for (const FragmentationEvent& f : fragmentation)
    types[std::to_string(f.type)] = types[std::to_string(f.type)].get<int>() + 1;
  json psd = nullptr;
  double final_dimension = std::nan("");
  if (!distributions.fits.empty()) {
    const PowerLawFit& last = distributions.fits.back();
    final_dimension = last.valid ? last.exponent : std::nan("");
    psd = {{"time", distributions.time.back()},
           {"fractal_dimension", number(final_dimension)},
           {"error", number(last.valid ? last.error : std::nan(""))},
           {"fit_min", last.lower},
           {"fit_max", last.upper}};
  }
  const json summary = {
      {"format", "gouge-analysis-summary"},
      {"format_version", 1},
      {"run_directory", std::filesystem::absolute(run_directory).lexically_normal().string()},
      {"window", {input.window_start, input.window_end}},
      {"run_end", input.run_end},
      {"parameters",
       {{"threshold", settings.slips.threshold},
        {"major_threshold", settings.major_threshold},
        {"merge_steps", settings.slips.merge_steps},
        {"reversal", settings.slips.reversal},
        {"microslip_min", settings.microslip_min},
        {"type_onset_window", settings.types.onset},
        {"type_after_window", settings.types.after},
        {"breakage_enabled", input.config.breakage.enabled},
        {"critical_strength", number(input.config.breakage.critical_strength)}}},
      {"friction", {{"mean", number(friction.mean)}, {"deviation", number(friction.deviation)}}},
      {"thickness",
       {{"mean", number(thickness.mean)},
        {"change", input.thickness.back() - input.thickness.front()}}},
      {"slips", slip_summary(slips, settings.slips.threshold)},
      {"major_slips", slip_summary(major_slips, settings.major_threshold)},
      {"microslips", microslips.size()},
      {"breakage",
       {{"broken_in_window", input.breakage_time.size()},
        {"broken_total", input.broken_total},
        {"fragmentation_events", fragmentation.size()},
        {"types", types}}},
      {"psd", psd},
      {"forces",
       {{"mean_normal", number(statistics(input.mean_normal_force).mean)},
        {"mean_tangential", number(statistics(input.mean_tangential_force).mean)},
        {"coordination", number(statistics(input.coordination).mean)}}},
  };
  const std::filesystem::path summary_path = run_directory / "summary.json";
  output::write_file_atomically(summary_path, summary.dump(2) + "\n");

  AnalysisReport report;
  report.window_start = input.window_start;
  report.window_end = input.window_end;
  report.slips = slips.size();
  report.slips_with_breakage = count_with_breakage(slips);
  report.major_slips = major_slips.size();
  report.fragmentation_events = fragmentation.size();
  report.friction_mean = friction.mean;
  report.thickness_mean = thickness.mean;
  const Recurrence r = recurrence(slips);
  report.recurrence_mean = r.mean;
  report.recurrence_deviation = r.deviation;
  report.fractal_dimension = final_dimension;
  report.analysis_file = run_directory / output::AnalysisFile::file_name;
  report.summary_file = summary_path;
  return report;
}

}  // namespace gouge::analysis
