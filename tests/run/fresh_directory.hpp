#pragma once
// A fresh, empty directory for the run suite's tests. Emptied when it is made again, not
// removed after the test.

#include <unistd.h>

#include <filesystem>
#include <string>

namespace gouge::test {

// NAME-PID under the system's temporary directory: the process id keeps two test processes
// running at once apart.
inline std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

}  // namespace gouge::test
