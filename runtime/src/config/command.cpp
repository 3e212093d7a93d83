#include "config/command.hpp"

#include <iostream>
#include <optional>

#include "config/config.hpp"

namespace gouge::config {

int run_config_command(const ConfigCommandOptions& options) {
  try {
    std::optional<std::filesystem::path> file;
    if (!options.file.empty()) file = options.file;
    std::cout << render_config(load_config(file, options.overrides, options.preset));
    return 0;
  } catch (const ConfigError& error) {
    for (const std::string& message : error.messages())
      std::cerr << "gouge: " << message << "\n";
    return config_error_exit_code;
  }
}

}  // namespace gouge::config
