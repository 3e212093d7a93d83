#pragma once
// `gouge config [FILE] [--preset default|paper] [--set section.key=value]...`: prints the complete
// configuration as commented TOML (the preset, then FILE, then the overrides), after validation.

#include <string>
#include <vector>

namespace gouge::config {

struct ConfigCommandOptions {
  std::string file;  // empty: the preset alone
  std::string preset = "default";
  std::vector<std::string> overrides;  // "section.key=value"
};

// Writes the TOML to stdout and returns 0, or writes every problem to stderr and returns
// config_error_exit_code.
int run_config_command(const ConfigCommandOptions& options);

}  // namespace gouge::config
