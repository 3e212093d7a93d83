#pragma once
// Helpers of the configuration tests.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "temporary_directory.hpp"

#include "config/config.hpp"

namespace gouge::config::testing {

// The messages of the ConfigError `action` throws (empty, and a test failure, if none).
template <typename Action>
std::vector<std::string> config_errors(Action action) {
  try {
    action();
  } catch (const ConfigError& error) {
    return error.messages();
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return {};
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A fresh directory for one test, removed with it (tests/common).
struct TemporaryDirectory : test::TemporaryDirectory {
  TemporaryDirectory() : test::TemporaryDirectory("gouge-config-") {}
};

inline const std::string particle_header = "id,kind,x,y,z,diameter\n";

}  // namespace gouge::config::testing
