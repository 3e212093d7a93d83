#pragma once
// A fresh directory for one test under the system's temporary directory, named
// after the running test, removed with it. Shared by the test suites.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace gouge::test {

class TemporaryDirectory {
 public:
  // prefix: the suite's own ("gouge-config-"), so that suites running at once never meet.
  explicit TemporaryDirectory(const std::string& prefix) {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = prefix + test->test_suite_name() + "-" + test->name();
    for (char& c : name) {
      if (c == '/') c = '_';  // parametrised tests are named Suite/Test/0
    }
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

  // Writes `content` to a file of that name in the directory and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& content) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream(file, std::ios::binary) << content;
    return file;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace gouge::test
