// gouge: the command-line front end.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "config/command.hpp"
#include "gouge/analysis/command.hpp"
#include "gouge/jobs/command.hpp"
#include "run/command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gouge: DEM of sheared granular fault gouge with grain fragmentation"};
  app.require_subcommand(1);

  gouge::cli::DemoOptions demo;
  CLI::App* demo_command = app.add_subcommand(
      "demo", "Kernel demo: compress a few thousand spheres between corrugated plates to 10 MPa");
  demo_command->add_option("--grains", demo.grains, "Number of grains")
      ->check(CLI::Range(10, 200000));
  demo_command->add_option("--threads", demo.threads, "Threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  demo_command->add_option("--seed", demo.seed, "Random seed of the packing");
  demo_command->add_option("--stress", demo.stress, "Target normal stress, Pa")
      ->check(CLI::PositiveNumber);

  CLI::App* info_command =
      app.add_subcommand("info", "Print the SIMD kernel chosen, threads and build facts");

  gouge::config::ConfigCommandOptions config;
  CLI::App* config_command = app.add_subcommand(
      "config", "Print the complete configuration as TOML, a comment per key (exit 2 if invalid)");
  config_command->add_option("file", config.file, "TOML file read on top of the preset");
  config_command->add_option("--preset", config.preset, "Built-in preset: default or paper");
  config_command->add_option("--set", config.overrides, "Override one key: section.key=value")
      ->allow_extra_args(false);

  gouge::run::RunCommandOptions run;
  CLI::App* run_command = app.add_subcommand(
      "run",
      "Prepare, confine and shear a gouge layer; writes RUN_DIR/run.h5 (+ run.xmf for ParaView) "
      "and checkpoints. Without a config: the built-in default (about 2000 grains, a few minutes)");
  run_command->add_option("config", run.file, "TOML file read on top of the preset");
  run_command->add_option("--preset", run.preset, "Built-in preset: default or paper");
  run_command->add_option("--set", run.overrides, "Override one key: section.key=value")
      ->allow_extra_args(false);
  run_command->add_option("-o,--output", run.output_directory,
                          "Run directory (replaces run.output_directory)");
  run_command->add_option("--threads", run.threads, "Threads (replaces run.threads; 0: keep)")
      ->check(CLI::Range(0, 1024));
  run_command->add_flag("--resume", run.resume,
                        "Continue the run in RUN_DIR from its last checkpoint (or start it)");

  run.analyze = [](const std::filesystem::path& directory, bool plots) {
    gouge::analysis::analyze_after_run(directory, plots);
  };

  gouge::analysis::AnalyzeOptions analyze;
  CLI::App* analyze_command = gouge::analysis::add_analyze_command(app, analyze);

  gouge::jobs::SweepOptions sweep;
  const gouge::jobs::SweepCommands sweep_commands = gouge::jobs::add_sweep_command(app, sweep);

  CLI11_PARSE(app, argc, argv);
  try {
    if (demo_command->parsed()) return gouge::cli::run_demo(demo);
    if (info_command->parsed()) return gouge::cli::print_info();
    if (config_command->parsed()) return gouge::config::run_config_command(config);
    if (run_command->parsed()) return gouge::run::run_command(run);
    if (analyze_command->parsed()) return gouge::analysis::run_analyze_command(analyze);
    if (sweep_commands.status->parsed()) return gouge::jobs::run_sweep_status_command(sweep);
    if (sweep_commands.sweep->parsed()) return gouge::jobs::run_sweep_command(sweep);
  } catch (const std::exception& error) {
    std::cerr << "gouge: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
