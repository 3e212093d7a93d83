#pragma once
// A fresh, empty directory for the run suite's tests. Emptied when it is made again; removed,
// with its sibling logs (the directory's path + ".log", ".log2", where the tests write a child's
// output), when the test program ends with every test passed. After a failure they stay for a look,
// and their paths are printed.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace gouge::test {

namespace detail {

// The directories this test program made.
inline std::vector<std::filesystem::path>& fresh_directories() {
  static std::vector<std::filesystem::path> made;
  return made;
}

class FreshDirectoryCleaner : public ::testing::EmptyTestEventListener {
  void OnTestProgramEnd(const ::testing::UnitTest& unit_test) override {
    for (const std::filesystem::path& path : fresh_directories()) {
      if (unit_test.Passed()) {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
        // Its sibling logs: NAME-PID.log, NAME-PID.log2, ...
        const std::string prefix = path.filename().string() + ".";
        for (const auto& entry : std::filesystem::directory_iterator(path.parent_path(), ignored))
          if (entry.path().filename().string().rfind(prefix, 0) == 0)
            std::filesystem::remove(entry.path(), ignored);
      } else {
        std::cerr << "kept for a look: " << path.string() << "\n";
      }
    }
    fresh_directories().clear();
  }
};

// Appends the cleaner to Google Test's listeners once per program (they own it).
inline void clean_fresh_directories_at_end() {
  static const bool appended = [] {
    ::testing::UnitTest::GetInstance()->listeners().Append(new FreshDirectoryCleaner);
    return true;
  }();
  (void)appended;
}

}  // namespace detail

// NAME-PID under the system's temporary directory: the process id keeps two test processes
// running at once apart.
inline std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  detail::clean_fresh_directories_at_end();
  detail::fresh_directories().push_back(path);
  return path;
}

}  // namespace gouge::test
