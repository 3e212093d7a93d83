// `gouge sweep` and `gouge sweep status` (command.hpp).
#include "gouge/jobs/command.hpp"

#include <iostream>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "gouge/jobs/aggregate.hpp"
#include "gouge/jobs/local_backend.hpp"
#include "gouge/jobs/manifest.hpp"
#include "gouge/jobs/slurm_backend.hpp"
#include "gouge/jobs/sweep.hpp"
#include "output/atomic_replace.hpp"

namespace gouge::jobs {

namespace {

// Writes runs/NAME/config.toml for every run, or checks the one there: a sweep directory
// belongs to one sweep, and resuming it with a changed sweep file would mix two.
void prepare_run_directories(const std::filesystem::path& sweep_directory, Sweep& sweep) {
  for (SweepRun& run : sweep.runs) {
    const std::filesystem::path directory = run_directory(sweep_directory, run.name);
    run.config.run.output_directory = directory.string();
    run.config.analysis.after_run = true;  // the table is made of the runs' summaries
    const std::filesystem::path path = directory / "config.toml";
    if (std::filesystem::exists(path)) {
      config::Config stored;
      try {
        stored = config::load_config(path, {}, "default");
      } catch (const config::ConfigError& error) {
        throw SweepError(fmt::format("{}: {}", path.string(), error.what()));
      }
      // What a resume may change: threads, the directory (a sweep directory may be moved or
      // copied) and the analysis.
      stored.run.threads = run.config.run.threads;
      stored.run.output_directory = run.config.run.output_directory;
      stored.analysis = run.config.analysis;
      if (!(stored == run.config))
        throw SweepError(fmt::format(
            "{} differs from what {} gives for run {} now; allowed: the sweep file this "
            "directory was made with, or another -o directory",
            path.string(), sweep.file.string(), run.name));
      continue;
    }
    std::filesystem::create_directories(directory);
    output::write_file_atomically(path, config::render_config(run.config));
  }
}

Manifest load_or_start(const std::filesystem::path& sweep_directory, const Sweep& sweep,
                       const std::string& backend) {
  std::optional<Manifest> existing = read_manifest(sweep_directory);
  Manifest fresh = new_manifest(sweep, backend);
  if (!existing) return fresh;
  if (existing->runs.size() != fresh.runs.size())
    throw SweepError(fmt::format("{} lists {} runs, {} gives {}; allowed: the same sweep",
                                 manifest_path(sweep_directory).string(), existing->runs.size(),
                                 sweep.file.string(), fresh.runs.size()));
  for (std::size_t k = 0; k < fresh.runs.size(); ++k)
    if (existing->runs[k].name != fresh.runs[k].name)
      throw SweepError(fmt::format("{}: run {} is {}, {} gives {}; allowed: the same sweep",
                                   manifest_path(sweep_directory).string(), k,
                                   existing->runs[k].name, sweep.file.string(),
                                   fresh.runs[k].name));
  existing->backend = backend;
  for (RunRecord& r : existing->runs)
    if (r.state == RunState::running) r.state = RunState::pending;  // the sweep was killed
  return *existing;
}

std::filesystem::path this_executable() {
  return std::filesystem::read_symlink("/proc/self/exe");
}

}  // namespace

SweepCommands add_sweep_command(CLI::App& app, SweepOptions& options) {
  SweepCommands commands;
  commands.sweep = app.add_subcommand(
      "sweep",
      "Run every combination of a sweep's axes (q_crit, seeds, any config key) as separate "
      "`gouge run` processes, resumably, and aggregate their analyses (Figs. 6-8)");
  commands.sweep->add_option("sweep_file", options.sweep_file, "SWEEP.toml");
  commands.sweep->add_option("-o,--output", options.output_directory,
                             "Sweep directory (default: sweeps/<sweep name>)");
  commands.sweep->add_option("--jobs", options.jobs, "Runs at a time (0: one per core)")
      ->check(CLI::Range(0, 1024));
  commands.sweep
      ->add_option("--threads-per-job", options.threads_per_job,
                   "Threads of each run (0: cores / jobs)")
      ->check(CLI::Range(0, 1024));
  commands.sweep->add_option("--backend", options.backend, "local or slurm")
      ->check(CLI::IsMember({"local", "slurm"}));
  commands.status = commands.sweep->add_subcommand("status", "Print a sweep's manifest as a table");
  commands.status->add_option("sweep_directory", options.status_directory, "SWEEP_DIR")->required();
  return commands;
}

int run_sweep_command(const SweepOptions& options) {
  if (options.sweep_file.empty()) {
    std::cerr << "gouge sweep: give a SWEEP.toml (or `gouge sweep status SWEEP_DIR`)\n";
    return sweep_error_exit_code;
  }
  std::filesystem::path sweep_directory;
  Manifest manifest;
  Sweep sweep;
  try {
    sweep = read_sweep(options.sweep_file);
    sweep_directory = std::filesystem::absolute(
        options.output_directory ? std::filesystem::path(*options.output_directory)
                                 : std::filesystem::path("sweeps") / sweep.name);
    std::filesystem::create_directories(sweep_directory / "runs");
    prepare_run_directories(sweep_directory, sweep);
    manifest = load_or_start(sweep_directory, sweep, options.backend);
    write_manifest(sweep_directory, manifest);
  } catch (const SweepError& error) {
    std::cerr << "gouge sweep: " << error.what() << "\n";
    return sweep_error_exit_code;
  }
  std::cout << fmt::format("gouge sweep: {} runs in {} ({} backend)\n", manifest.runs.size(),
                           sweep_directory.string(), options.backend);
  int signal = 0;
  if (options.backend == "slurm") {
    signal = run_slurm(sweep_directory, sweep, manifest,
                       {.gouge = this_executable(), .threads = options.threads_per_job});
  } else {
    signal = run_local(
        sweep_directory, manifest,
        {.jobs = options.jobs, .threads = options.threads_per_job, .gouge = this_executable()});
  }
  std::cout << status_table(manifest);
  if (signal != 0) {
    std::cout << "gouge sweep: interrupted; run the same command again to finish the sweep\n";
    return 128 + signal;
  }
  const AggregateReport report = aggregate(sweep_directory, manifest);
  std::cout << fmt::format("gouge sweep: {} runs in the table: {} and {}\n", report.rows,
                           report.csv.string(), report.markdown.string());
  if (report.rows > 0) draw_sweep_plots(sweep_directory);
  for (const RunRecord& r : manifest.runs)
    if (r.state != RunState::done) return 1;
  return 0;
}

int run_sweep_status_command(const SweepOptions& options) {
  try {
    const std::optional<Manifest> manifest = read_manifest(options.status_directory);
    if (!manifest) {
      std::cerr << fmt::format("gouge sweep status: {} holds no sweep (no manifest.json)\n",
                               options.status_directory);
      return sweep_error_exit_code;
    }
    std::cout << status_table(*manifest);
  } catch (const SweepError& error) {
    std::cerr << "gouge sweep status: " << error.what() << "\n";
    return sweep_error_exit_code;
  }
  return 0;
}

}  // namespace gouge::jobs
