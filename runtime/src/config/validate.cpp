// Validation of a configuration (every key against its range in schema.cpp, then the rules that
// tie keys together), and the quantities derived from it.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include <fmt/core.h>

#include "config/config.hpp"
#include "config/schema.hpp"
#include "config/units.hpp"

namespace gouge::config {

namespace {

std::string shown(const Config& config, const Key& key) {
  switch (key.kind) {
    case Kind::quantity:
      return format_quantity(key.real(config), key.dimension, key.unit);
    case Kind::number:
      return shortest_number(key.real(config));
    case Kind::integer:
      return fmt::format("{}", key.integer(config));
    case Kind::boolean:
      return key.boolean(config) ? "true" : "false";
    case Kind::text:
    case Kind::choice:
      return "'" + key.text(config) + "'";
  }
  return {};
}

// What is wrong with one key on its own, or an empty string.
std::string check_key(const Config& config, const Key& key) {
  const std::string head = fmt::format("{} = {}", key.full_name(), shown(config, key));
  switch (key.kind) {
    case Kind::quantity:
    case Kind::number: {
      const double value = key.real(config);
      if (key.allow_infinity && value == std::numeric_limits<double>::infinity()) return {};
      if (!std::isfinite(value)) {
        return fmt::format("{} is out of range; allowed: a finite value {}", head,
                           key.range.describe());
      }
      if (!key.range.contains(value)) {
        return fmt::format("{} is out of range; allowed: {}{}", head, key.range.describe(),
                           key.allow_infinity ? ", or inf" : "");
      }
      return {};
    }
    case Kind::integer:
      if (!key.range.contains(static_cast<double>(key.integer(config))))
        return fmt::format("{} is out of range; allowed: {}", head, key.range.describe());
      return {};
    case Kind::boolean:
      return {};
    case Kind::text:
      if (!key.allow_empty && key.text(config).empty())
        return fmt::format("{} is empty; allowed: a non-empty string", head);
      return {};
    case Kind::choice: {
      const std::string& value = key.text(config);
      if (std::find(key.choices.begin(), key.choices.end(), value) != key.choices.end()) return {};
      std::string list;
      std::string_view nearest;
      std::size_t nearest_distance = 3;  // suggest only near misses
      for (std::string_view option : key.choices) {
        list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", option);
        const std::size_t distance = edit_distance(value, option);
        if (distance < nearest_distance) {
          nearest = option;
          nearest_distance = distance;
        }
      }
      return fmt::format("{} is not a choice; allowed: {}{}", head, list,
                         nearest.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", nearest));
    }
  }
  return {};
}

std::string length_text(double metres) {
  return describe_quantity(metres, Dimension::length, metres < 1e-3 ? "um" : "mm");
}
std::string time_text(double seconds) {
  return describe_quantity(seconds, Dimension::time, "s");
}
std::string value_of(const Config& config, std::string_view name) {
  return fmt::format("{} = {}", name, shown(config, key(name)));
}

// Why the particle file cannot be used, or an empty string.
std::string particle_file_problem(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) return "does not exist";
  if (std::filesystem::is_directory(path, error)) return "is a directory";
  std::ifstream in(path);
  if (!in) return "cannot be opened for reading";
  std::string header;
  if (!std::getline(in, header)) return "is empty; expected a CSV header line";
  std::set<std::string> columns;
  std::istringstream fields(header);
  for (std::string column; std::getline(fields, column, ',');) {
    const auto first = column.find_first_not_of(" \t\r");
    const auto last = column.find_last_not_of(" \t\r");
    if (first != std::string::npos) columns.insert(column.substr(first, last - first + 1));
  }
  for (const char* needed : {"x", "y", "z", "diameter"}) {
    if (!columns.contains(needed)) {
      return fmt::format(
          "has no column '{}' in its header line; expected a CSV header naming x, y, z and "
          "diameter (as bench/data/shear8k.csv: id,kind,x,y,z,diameter)",
          needed);
    }
  }
  return {};
}

}  // namespace

double rayleigh_time(double radius, double youngs_modulus, double poisson_ratio, double density) {
  const double shear_modulus = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) /
         (0.1631 * poisson_ratio + 0.8766);
}

double time_step_limit(const Config& config) {
  return rayleigh_fraction * rayleigh_time(0.5 * config.sample.diameter_min,
                                           config.material.youngs_modulus,
                                           config.material.poisson_ratio, config.sample.density);
}

double smallest_fragment_diameter(const Config& config) {
  return config.breakage.min_diameter * std::pow(4.0, -1.0 / 3.0);
}

double mean_grain_volume(const Config& config) {
  const double a = config.sample.diameter_min, b = config.sample.diameter_max;
  // Uniform diameters in [a, b]: E[d³] = (b⁴ − a⁴) / (4 (b − a)).
  const double mean_cube = b > a ? (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a)) : a * a * a;
  return std::numbers::pi / 6.0 * mean_cube;
}

PlateLattice plate_lattice(const Config& config) {
  const double length = config.sample.length, width = config.sample.width;
  const double spacing = config.plates.spacing;
  PlateLattice lattice;
  lattice.count_x = std::max(1, static_cast<int>(std::lround(length / spacing)));
  lattice.spacing_x = length / lattice.count_x;
  // The small tolerance keeps a width of exactly n spacings at n rows despite rounding.
  lattice.count_z = std::max(1, static_cast<int>(std::floor(width / spacing * (1.0 + 1e-12))));
  lattice.spacing_z = spacing;
  lattice.first_z = 0.5 * (width - (lattice.count_z - 1) * spacing);
  return lattice;
}

double top_plate_mass(const Config& config) {
  if (config.plates.top_mass > 0.0) return config.plates.top_mass;
  const PlateLattice lattice = plate_lattice(config);
  const double d = config.plates.sphere_diameter;
  return lattice.count_x * lattice.count_z * config.sample.density * std::numbers::pi / 6.0 * d *
         d * d;
}

double normal_force(const Config& config) {
  return config.loading.normal_stress * config.sample.length * config.sample.width;
}

std::vector<std::string> validation_errors(const Config& config) {
  std::vector<std::string> errors;
  std::set<std::string> bad;  // keys that failed on their own: the rules below skip them
  for (const Key& key : schema()) {
    std::string problem = check_key(config, key);
    if (problem.empty()) continue;
    bad.insert(key.full_name());
    errors.push_back(std::move(problem));
  }
  const auto fine = [&](std::initializer_list<std::string_view> names) {
    return std::none_of(names.begin(), names.end(),
                        [&](std::string_view name) { return bad.contains(std::string(name)); });
  };
  const RunConfig& run = config.run;
  const SampleConfig& sample = config.sample;
  const MaterialConfig& material = config.material;
  const IntegrationConfig& integration = config.integration;
  const BreakageConfig& breakage = config.breakage;

  if (fine({"run.duration", "run.steps"}) && run.duration == 0.0 && run.steps == 0) {
    errors.push_back(
        "run.duration = 0 s and run.steps = 0: the run would not shear; allowed: a duration > 0 "
        "or a number of steps > 0");
  }

  const bool diameters_fine = fine({"sample.diameter_min", "sample.diameter_max"});
  if (diameters_fine && sample.diameter_min > sample.diameter_max) {
    errors.push_back(fmt::format(
        "{} is larger than {}: the diameter range is reversed; allowed: diameter_min <= "
        "diameter_max",
        value_of(config, "sample.diameter_min"), value_of(config, "sample.diameter_max")));
  }

  const bool box_fine = fine({"sample.length", "sample.width", "sample.thickness"});
  if (diameters_fine && box_fine &&
      (sample.diameter_max >= sample.width || sample.diameter_max >= sample.thickness)) {
    errors.push_back(fmt::format("{} does not fit into the box; allowed: smaller than {} and {}",
                                 value_of(config, "sample.diameter_max"),
                                 value_of(config, "sample.width"),
                                 value_of(config, "sample.thickness")));
  }

  if (diameters_fine && box_fine && fine({"sample.grains"}) &&
      sample.diameter_min <= sample.diameter_max) {
    const double box = sample.length * sample.width * sample.thickness;
    const double grain = mean_grain_volume(config);
    const double solid = static_cast<double>(sample.grains) * grain;
    if (solid > max_packing_fraction * box) {
      errors.push_back(fmt::format(
          "{} does not fit into the box: {} grains of {} to {} fill {:.4g} mm^3 on average, a "
          "solid fraction of {:.3f} of length x width x thickness = {:.4g} mm^3; allowed: a solid "
          "fraction of at most {}, "
          "i.e. at most {} grains in this box",
          value_of(config, "sample.grains"), sample.grains, length_text(sample.diameter_min),
          length_text(sample.diameter_max), solid * 1e9, solid / box, box * 1e9,
          max_packing_fraction,
          static_cast<std::int64_t>(std::floor(max_packing_fraction * box / grain))));
    }
  }

  if (fine(
          {"sample.length", "sample.diameter_max", "plates.sphere_diameter", "integration.skin"})) {
    const double largest = std::max(sample.diameter_max, config.plates.sphere_diameter);
    const double shortest = 3.0 * (largest + integration.skin);
    if (sample.length < shortest) {
      errors.push_back(fmt::format(
          "{} is shorter than the periodic neighbour search needs, three contact cut-offs: 3 x "
          "({} largest diameter + {} skin); allowed: >= {}",
          value_of(config, "sample.length"), length_text(largest), length_text(integration.skin),
          length_text(shortest)));
    }
  }

  if (box_fine && fine({"plates.spacing"}) &&
      (config.plates.spacing > sample.width || config.plates.spacing > sample.length)) {
    errors.push_back(fmt::format(
        "{} is larger than the box ({}, {}): no row of plate spheres fits; allowed: <= {}",
        value_of(config, "plates.spacing"), value_of(config, "sample.width"),
        value_of(config, "sample.length"), length_text(std::min(sample.width, sample.length))));
  }

  const bool material_fine = fine({"sample.diameter_min", "sample.density",
                                   "material.youngs_modulus", "material.poisson_ratio"});
  const std::string material_text = fmt::format(
      "E = {}, poisson_ratio = {}, density = {}",
      format_quantity(material.youngs_modulus, Dimension::stress, "GPa"), material.poisson_ratio,
      format_quantity(sample.density, Dimension::density, "kg/m^3"));
  if (material_fine && fine({"integration.time_step"})) {
    const double limit = time_step_limit(config);
    if (integration.time_step > limit) {
      errors.push_back(fmt::format(
          "{} is above the stability limit {}: {} of the Rayleigh time {} of the smallest grain "
          "(sample.diameter_min = {}, {}); allowed: <= {}",
          value_of(config, "integration.time_step"), time_text(limit), rayleigh_fraction,
          time_text(limit / rayleigh_fraction), length_text(sample.diameter_min), material_text,
          time_text(limit)));
    }
  }
  if (material_fine &&
      fine({"loading.compaction_time_step", "loading.compaction_youngs_modulus"})) {
    const double limit = rayleigh_fraction * rayleigh_time(0.5 * sample.diameter_min,
                                                           config.loading.compaction_youngs_modulus,
                                                           material.poisson_ratio, sample.density);
    if (config.loading.compaction_time_step > limit) {
      errors.push_back(fmt::format(
          "{} is above the stability limit {}: {} of the Rayleigh time of the smallest grain "
          "(sample.diameter_min = {}) with {}; allowed: <= {}",
          value_of(config, "loading.compaction_time_step"), time_text(limit), rayleigh_fraction,
          length_text(sample.diameter_min), value_of(config, "loading.compaction_youngs_modulus"),
          time_text(limit)));
    }
  }

  if (fine({"integration.time_step", "integration.time_step_min", "integration.time_step_max"})) {
    if (integration.time_step_min > integration.time_step_max) {
      errors.push_back(fmt::format("{} is larger than {}; allowed: time_step_min <= time_step_max",
                                   value_of(config, "integration.time_step_min"),
                                   value_of(config, "integration.time_step_max")));
    } else if (integration.time_step < integration.time_step_min ||
               integration.time_step > integration.time_step_max) {
      errors.push_back(fmt::format(
          "{} is outside [integration.time_step_min, integration.time_step_max] = [{}, {}]; "
          "allowed: a step in that range",
          value_of(config, "integration.time_step"), time_text(integration.time_step_min),
          time_text(integration.time_step_max)));
    }
  }

  if (breakage.enabled && material_fine &&
      fine({"integration.time_step_min", "breakage.min_diameter"})) {
    const double fragment = smallest_fragment_diameter(config);
    const double limit = rayleigh_fraction * rayleigh_time(0.5 * fragment, material.youngs_modulus,
                                                           material.poisson_ratio, sample.density);
    if (integration.time_step_min > limit) {
      errors.push_back(fmt::format(
          "{} is above the stability limit {} of the smallest fragment breakage can make "
          "(4^(-1/3) x breakage.min_diameter = {}): {} of its Rayleigh time {}; allowed: <= {}, "
          "or a larger breakage.min_diameter",
          value_of(config, "integration.time_step_min"), time_text(limit), length_text(fragment),
          rayleigh_fraction, time_text(limit / rayleigh_fraction), time_text(limit)));
    }
  }

  if (breakage.enabled && run.steps == 0 && fine({"run.duration", "breakage.start_time"}) &&
      breakage.start_time >= run.duration) {
    errors.push_back(
        fmt::format("{} is not before the end of the run ({}), so nothing would break; allowed: < "
                    "run.duration",
                    value_of(config, "breakage.start_time"), value_of(config, "run.duration")));
  }

  const AnalysisConfig& analysis = config.analysis;
  if (fine({"analysis.window_start", "analysis.window_end"}) &&
      analysis.window_start >= analysis.window_end) {
    errors.push_back(fmt::format("{} is not before {}; allowed: window_start < window_end",
                                 value_of(config, "analysis.window_start"),
                                 value_of(config, "analysis.window_end")));
  }
  if (fine({"analysis.microslip_min", "analysis.threshold"}) &&
      analysis.microslip_min > analysis.threshold) {
    errors.push_back(fmt::format("{} is above {}; allowed: microslip_min <= threshold",
                                 value_of(config, "analysis.microslip_min"),
                                 value_of(config, "analysis.threshold")));
  }
  if (fine({"analysis.psd_fit_min", "analysis.psd_fit_max"}) && analysis.psd_fit_max > 0.0 &&
      analysis.psd_fit_min >= analysis.psd_fit_max) {
    errors.push_back(fmt::format(
        "{} is not below {}; allowed: psd_fit_min < psd_fit_max, or "
        "psd_fit_max = 0 (automatic)",
        value_of(config, "analysis.psd_fit_min"), value_of(config, "analysis.psd_fit_max")));
  }

  if (!sample.particle_file.empty()) {
    const std::string problem = particle_file_problem(sample.particle_file);
    if (!problem.empty())
      errors.push_back(
          fmt::format("{}: {}; allowed: a readable CSV file, or empty to generate the "
                      "packing",
                      value_of(config, "sample.particle_file"), problem));
  }
  return errors;
}

void validate(const Config& config) {
  std::vector<std::string> errors = validation_errors(config);
  if (!errors.empty()) throw ConfigError(std::move(errors));
}

void check_output_directory(const std::filesystem::path& directory) {
  std::error_code error;
  if (!std::filesystem::exists(directory, error)) return;
  if (std::filesystem::is_directory(directory, error) &&
      std::filesystem::is_empty(directory, error) && !error)
    return;
  throw ConfigError(fmt::format(
      "run.output_directory = '{}' exists and is not an empty directory; allowed: a new or empty "
      "directory (choose another one, remove it, or resume the run in it)",
      directory.string()));
}

}  // namespace gouge::config
