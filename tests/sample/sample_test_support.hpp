#pragma once
// Helpers of the sample tests.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sample/grain.hpp"

namespace gouge::sample::testing {

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The bits of a double: equal bits, not just equal values (+0 and -0 differ).
inline std::uint64_t bits(double value) {
  std::uint64_t result = 0;
  std::memcpy(&result, &value, sizeof result);
  return result;
}

// Every field of two grains, doubles compared bit for bit.
inline ::testing::AssertionResult same_bits(const Grain& a, const Grain& b) {
  for (int axis = 0; axis < 3; ++axis) {
    if (bits(a.position[axis]) != bits(b.position[axis]) ||
        bits(a.velocity[axis]) != bits(b.velocity[axis])) {
      return ::testing::AssertionFailure() << "position or velocity differs on axis " << axis;
    }
  }
  if (bits(a.diameter) != bits(b.diameter)) return ::testing::AssertionFailure() << "diameter";
  if (a.kind != b.kind) return ::testing::AssertionFailure() << a.kind << " != " << b.kind;
  if (a.id != b.id) return ::testing::AssertionFailure() << a.id << " != " << b.id;
  return ::testing::AssertionSuccess();
}

// A fresh directory for one test, removed with it.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("gouge-sample-") + test->test_suite_name() + "-" + test->name();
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

  std::filesystem::path write(const std::string& name, const std::string& content) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream(file, std::ios::binary) << content;
    return file;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace gouge::sample::testing
