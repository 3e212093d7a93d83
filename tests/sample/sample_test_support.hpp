#pragma once
// Helpers of the sample tests.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "temporary_directory.hpp"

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

// A fresh directory for one test, removed with it (tests/common).
struct TemporaryDirectory : test::TemporaryDirectory {
  TemporaryDirectory() : test::TemporaryDirectory("gouge-sample-") {}
};

}  // namespace gouge::sample::testing
