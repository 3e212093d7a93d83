// `gouge run`: configuration, the run directory and resume checks, then the
// driver (command.hpp).

#include "run/command.hpp"

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <string_view>

#include <fmt/core.h>

#include "config/config.hpp"
#include "config/schema.hpp"
#include "output/output_error.hpp"
#include "run/driver.hpp"

namespace gouge::run {

namespace {

using config::Config;
using config::ConfigError;

// Keys a resumed run may change: they decide how long it goes on and how
// often it checkpoints, not what it computes.
const std::set<std::string, std::less<>> resumable_keys{
    "run.threads", "run.output_directory", "run.duration", "run.steps", "run.checkpoint_every"};

Config requested_config(const RunCommandOptions& options) {
  std::optional<std::filesystem::path> file;
  if (options.file) file = *options.file;
  Config config = config::load_config(file, options.overrides, options.preset);
  if (options.output_directory) config.run.output_directory = *options.output_directory;
  if (options.threads > 0) config.run.threads = options.threads;
  // Stored absolute in RUN_DIR/config.toml, so that resuming from another
  // directory finds the same file.
  if (!config.sample.particle_file.empty())
    config.sample.particle_file = std::filesystem::absolute(config.sample.particle_file).string();
  config::validate(config);
  return config;
}

// The configuration a run was started with, with the keys a resume may change
// taken from the request; every other difference is an error.
Config resumed_config(const std::filesystem::path& stored_path, const Config& requested,
                      bool compare) {
  Config stored = config::load_config(stored_path, {}, "default");
  std::vector<std::string> problems;
  for (const config::Key& key : config::schema()) {
    const std::string name = key.full_name();
    const std::string was = config::value_text(stored, name);
    const std::string now = config::value_text(requested, name);
    // The [analysis] keys say what is done with the output, never what is computed.
    if (resumable_keys.contains(name) || key.section == "analysis") {
      if (compare) config::set_value(stored, name, now);
      continue;
    }
    if (compare && was != now) {
      problems.push_back(fmt::format(
          "{} = {} differs from {} in {}, the run being resumed; allowed: the same value (only {} "
          "may change on resume)",
          name, now, was, stored_path.string(),
          "run.threads, run.output_directory, run.duration, run.steps, run.checkpoint_every and "
          "the analysis keys"));
    }
  }
  if (!problems.empty()) throw ConfigError(problems);
  config::validate(stored);
  return stored;
}

}  // namespace

int run_command(const RunCommandOptions& options) {
  try {
    const Config requested = requested_config(options);
    const std::filesystem::path directory = requested.run.output_directory;
    RunRequest request;
    request.directory = directory;
    request.threads = static_cast<int>(requested.run.threads);
    request.resume = options.resume;
    request.log = stdout;
    request.terminal = isatty(fileno(stdout)) != 0;
    if (options.resume && std::filesystem::exists(config_path(directory))) {
      const bool compare =
          options.file.has_value() || !options.overrides.empty() || options.preset != "default";
      request.config = resumed_config(config_path(directory), requested, compare);
      if (!compare) {
        request.config.run.output_directory = requested.run.output_directory;
        request.config.run.threads = requested.run.threads;
      }
    } else {
      if (!options.resume) config::check_output_directory(directory);
      request.config = requested;
    }
    const int code = run_shear_cell(request);
    if (code == 0 && request.config.analysis.after_run && options.analyze)
      options.analyze(directory, request.config.analysis.plots);
    return code;
  } catch (const ConfigError& error) {
    for (const std::string& message : error.messages())
      std::cerr << "gouge: " << message << "\n";
    return config::config_error_exit_code;
  } catch (const output::OutputError& error) {
    std::cerr << "gouge: " << error.what() << "\n";
    return run_error_exit_code;
  }
}

}  // namespace gouge::run
