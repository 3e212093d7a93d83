// The sweep's table and plots (aggregate.hpp).
#include "gouge/jobs/aggregate.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "output/atomic_replace.hpp"

namespace gouge::jobs {

namespace {

using nlohmann::json;

// A column: its CSV name, its Markdown heading, the summary value (SI) and the factor and
// precision it is shown with in Markdown.
struct Column {
  std::string name, heading;
  std::vector<std::string> path;  // keys into summary.json
  double scale = 1.0;
  int digits = 3;
};

const std::vector<Column>& columns() {
  static const std::vector<Column> table{
      {"slips", "slips", {"slips", "count"}, 1, 0},
      {"slips_with_breakage", "with breakage", {"slips", "with_breakage"}, 1, 0},
      {"percent_with_breakage", "% with breakage", {"slips", "percent_with_breakage"}, 1, 0},
      {"major_slips", "slips > major threshold", {"major_slips", "count"}, 1, 0},
      {"friction_mean", "mean friction", {"friction", "mean"}, 1, 3},
      {"thickness_mean", "mean thickness (mm)", {"thickness", "mean"}, 1e3, 4},
      {"recurrence_mean", "recurrence (ms)", {"slips", "recurrence_mean"}, 1e3, 3},
      {"recurrence_deviation", "recurrence sd (ms)", {"slips", "recurrence_deviation"}, 1e3, 3},
      {"mean_drop", "mean friction drop", {"slips", "mean_drop"}, 1, 4},
      {"grains_broken", "grains broken", {"breakage", "broken_total"}, 1, 0},
      {"fractal_dimension", "final D", {"psd", "fractal_dimension"}, 1, 2},
  };
  return table;
}

// The value at `path`, NaN for null or absent.
double value_at(const json& summary, const std::vector<std::string>& path) {
  const json* node = &summary;
  for (const std::string& key : path) {
    if (!node->is_object() || !node->contains(key)) return std::nan("");
    node = &(*node)[key];
  }
  return node->is_number() ? node->get<double>() : std::nan("");
}

std::string csv_number(double v) {
  return std::isfinite(v) ? fmt::format("{:.10g}", v) : "";
}
std::string markdown_number(double v, double scale, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v * scale, digits) : "–";
}

std::string csv_text(const std::string& text) {
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

AggregateReport aggregate(const std::filesystem::path& sweep_directory, const Manifest& manifest) {
  AggregateReport report;
  std::vector<std::string> axis_keys;
  if (!manifest.runs.empty())
    for (const auto& [key, value] : manifest.runs.front().values)
      axis_keys.push_back(key);

  std::string csv = "run";
  std::string markdown = "| run";
  std::string rule = "|---";
  for (const std::string& key : axis_keys) {
    csv += fmt::format(",{}", key);
    markdown += fmt::format(" | {}", key);
    rule += "|---";
  }
  // q_crit as a number too (Pa, inf), whichever axes the sweep has, for plots against it.
  csv += ",critical_strength";
  for (const Column& c : columns()) {
    csv += fmt::format(",{}", c.name);
    markdown += fmt::format(" | {}", c.heading);
    rule += "|---:";
  }
  csv += "\n";
  markdown += fmt::format(" |\n{}|\n", rule);

  for (const RunRecord& record : manifest.runs) {
    if (record.state != RunState::done) continue;
    const std::filesystem::path path = run_directory(sweep_directory, record.name) / "summary.json";
    json summary;
    try {
      std::ifstream in(path);
      summary = json::parse(in);
    } catch (const json::exception&) {
      ++report.missing;
      std::cerr << fmt::format(
          "gouge sweep: {} has no readable summary ({}); left out of the table\n", record.name,
          path.string());
      continue;
    }
    ++report.rows;
    csv += csv_text(record.name);
    markdown += fmt::format("| {}", record.name);
    for (const auto& [key, value] : record.values) {
      csv += fmt::format(",{}", csv_text(value));
      markdown += fmt::format(" | {}", value);
    }
    const double strength = value_at(summary, {"parameters", "critical_strength"});
    csv += std::isnan(strength) ? std::string(",inf") : fmt::format(",{}", csv_number(strength));
    for (const Column& c : columns()) {
      const double v = value_at(summary, c.path);
      csv += fmt::format(",{}", csv_number(v));
      markdown += fmt::format(" | {}", markdown_number(v, c.scale, c.digits));
    }
    csv += "\n";
    markdown += " |\n";
  }
  report.csv = sweep_directory / "aggregate.csv";
  report.markdown = sweep_directory / "aggregate.md";
  output::write_file_atomically(report.csv, csv);
  output::write_file_atomically(
      report.markdown,
      fmt::format("# Sweep {}\n\nOne row per finished run (its summary.json; the analysis window "
                  "and thresholds are in each run's config).\n\n{}",
                  manifest.sweep_file, markdown));
  return report;
}

bool draw_sweep_plots(const std::filesystem::path& sweep_directory) {
  std::string script = GOUGE_SOURCE_SWEEP_SCRIPT;
  if (!std::filesystem::exists(script)) script = GOUGE_INSTALLED_SWEEP_SCRIPT;
  if (const char* chosen = std::getenv("GOUGE_SWEEP_PLOT_SCRIPT")) script = chosen;
  std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (const char* chosen = std::getenv("GOUGE_PYTHON")) python = chosen;
  std::cout << std::flush;  // before the child's output
  const std::string command =
      "'" + python + "' '" + script + "' '" + sweep_directory.string() + "'";
  const int status = std::system(command.c_str());
  if (status != 0) {
    std::cerr << "gouge sweep: the plots failed (" << command << ", status " << status << ")\n";
    return false;
  }
  return true;
}

}  // namespace gouge::jobs
