// `gouge analyze` (command.hpp).
#include "gouge/analysis/command.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "config/config.hpp"
#include "output/output_error.hpp"
#include "output/run_file.hpp"

namespace gouge::analysis {

namespace {

constexpr int bad_input = 2;

void print_report(const AnalysisReport& r) {
  std::cout << fmt::format(
      "gouge analyze: window {:.4g}–{:.4g} s of shearing: {} slips ({} with breakage), {} above "
      "the major threshold; {} fragmentation events; friction {:.3f}, thickness {:.4f} mm",
      r.window_start, r.window_end, r.slips, r.slips_with_breakage, r.major_slips,
      r.fragmentation_events, r.friction_mean, r.thickness_mean * 1e3);
  if (std::isfinite(r.recurrence_mean))
    std::cout << fmt::format("; recurrence {:.3g} s", r.recurrence_mean);
  if (std::isfinite(r.fractal_dimension))
    std::cout << fmt::format("; fractal dimension {:.2f}", r.fractal_dimension);
  std::cout << "\n  wrote " << r.analysis_file.string() << " and " << r.summary_file.string()
            << "\n";
}

// The run's own settings: read here, before analyze_run, so that a foreign or damaged file is
// reported as such rather than as a configuration problem.
AnalysisSettings stored_settings(const std::filesystem::path& run_directory) {
  if (!std::filesystem::is_directory(run_directory))
    throw AnalysisInputError(fmt::format("{}: no such run directory", run_directory.string()));
  if (!std::filesystem::exists(run_directory / "run.h5"))
    throw AnalysisInputError(
        fmt::format("{} holds no run: there is no run.h5 in it", run_directory.string()));
  std::string config;
  try {
    config = output::RunFile::open(run_directory, output::Access::read_only).config();
  } catch (const output::OutputError& error) {
    throw AnalysisInputError(error.what());
  }
  try {
    return settings_from_config(config);
  } catch (const config::ConfigError& error) {
    throw AnalysisInputError(fmt::format("{}: the run's stored configuration does not load: {}",
                                         (run_directory / "run.h5").string(), error.what()));
  }
}

std::filesystem::path plot_script() {
  if (const char* script = std::getenv("GOUGE_PLOT_SCRIPT")) return script;
  const std::filesystem::path source = GOUGE_SOURCE_PLOT_SCRIPT;
  if (std::filesystem::exists(source)) return source;
  return GOUGE_INSTALLED_PLOT_SCRIPT;
}

std::string python() {
  if (const char* interpreter = std::getenv("GOUGE_PYTHON")) return interpreter;
  // Debian's interpreter, which has python3-matplotlib and python3-h5py; a python3 earlier on
  // PATH (pyenv, a virtualenv) may not.
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

CLI::App* add_analyze_command(CLI::App& app, AnalyzeOptions& options) {
  CLI::App* command = app.add_subcommand(
      "analyze",
      "Slip events, breakage-slip types, size and contact-force distributions of a run; writes "
      "RUN_DIR/analysis.h5 (linked as /analysis in run.h5) and RUN_DIR/summary.json");
  command->add_option("run_directory", options.run_directory, "The run directory")->required();
  command
      ->add_option("--threshold", options.threshold,
                   "A slip is a friction drop above this (default: analysis.threshold)")
      ->check(CLI::Range(0.0, 1.0));
  command
      ->add_option("--major-threshold", options.major_threshold,
                   "The second threshold counted (default: analysis.major_threshold)")
      ->check(CLI::Range(0.0, 1.0));
  command
      ->add_option("--merge-steps", options.merge_steps,
                   "Drops closer than this many steps are one event (default: "
                   "analysis.merge_steps)")
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--reversal", options.reversal,
                   "Noise tolerance of the friction extrema (default: analysis.reversal)")
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--window", options.window,
                   "START,END in seconds of shearing (default: analysis.window_start, _end)")
      ->delimiter(',')
      ->expected(2);
  command->add_flag("--plots", options.plots, "Draw the plots into RUN_DIR/plots (matplotlib)");
  return command;
}

int run_analyze_command(const AnalyzeOptions& options) {
  const std::filesystem::path run_directory = options.run_directory;
  try {
    AnalysisSettings settings = stored_settings(run_directory);
    if (options.threshold) settings.slips.threshold = *options.threshold;
    if (options.major_threshold) settings.major_threshold = *options.major_threshold;
    if (options.merge_steps) settings.slips.merge_steps = *options.merge_steps;
    if (options.reversal) settings.slips.reversal = *options.reversal;
    if (!options.window.empty()) {
      if (!(options.window[0] >= 0.0 && options.window[0] < options.window[1])) {
        std::cerr << fmt::format(
            "gouge analyze: --window {},{}: allowed: START,END with 0 <= START < END (seconds "
            "of shearing)\n",
            options.window[0], options.window[1]);
        return bad_input;
      }
      settings.window_start = options.window[0];
      settings.window_end = options.window[1];
    }
    if (settings.microslip_min > settings.slips.threshold)
      settings.microslip_min = settings.slips.threshold;
    print_report(analyze_run(run_directory, settings));
  } catch (const AnalysisInputError& error) {
    std::cerr << "gouge analyze: " << error.what() << "\n";
    return bad_input;
  } catch (const std::exception& error) {
    std::cerr << "gouge analyze: " << error.what() << "\n";
    return 1;
  }
  if (options.plots && !draw_plots(run_directory)) return 1;
  return 0;
}

bool analyze_after_run(const std::filesystem::path& run_directory, bool plots) {
  try {
    AnalysisSettings settings = stored_settings(run_directory);
    settings.clip_to_run = true;
    print_report(analyze_run(run_directory, settings));
  } catch (const AnalysisInputError& error) {
    // A short run (a test, a first look) is not an error of the run.
    std::cout << "gouge run: not analysed: " << error.what() << "\n";
    return false;
  } catch (const std::exception& error) {
    std::cerr << "gouge run: the run is complete, but its analysis failed: " << error.what()
              << "\n";
    return false;
  }
  return !plots || draw_plots(run_directory);
}

bool draw_plots(const std::filesystem::path& run_directory) {
  std::cout << std::flush;  // before the child's output
  const std::string command = quoted(python()) + " " + quoted(plot_script().string()) + " " +
                              quoted(run_directory.string());
  const int status = std::system(command.c_str());
  if (status != 0) {
    std::cerr << "gouge analyze: the plots failed (" << command << " exited with status " << status
              << ")\n";
    return false;
  }
  return true;
}

}  // namespace gouge::analysis
