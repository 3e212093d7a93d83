// Checkpoints: every type round-trips, doubles bit for bit (NaN payloads,
// denormals, −0.0, infinities), reading checks names and types, and writing
// is atomic.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "output/atomic_replace.hpp"
#include "output/checkpoint.hpp"
#include "output/output_error.hpp"
#include "output_test_support.hpp"

namespace gouge::output {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDirectory;

std::vector<double> awkward_doubles() {
  std::vector<double> values = {
      0.0,
      -0.0,
      std::numeric_limits<double>::denorm_min(),
      -std::numeric_limits<double>::denorm_min() * 12345,
      std::numeric_limits<double>::min() / 3,  // a denormal
      std::numeric_limits<double>::max(),
      std::numeric_limits<double>::lowest(),
      std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::quiet_NaN(),
      std::bit_cast<double>(std::uint64_t{0x7ff0000000000001}),  // signalling NaN
      std::bit_cast<double>(std::uint64_t{0xfff8dead0000beef}),  // negative NaN, payload
      std::bit_cast<double>(std::uint64_t{0x7ff4000000c0ffee}),
      0.1,
      1.0 / 3.0,
      std::nextafter(1.0, 2.0),
  };
  return values;
}

std::vector<std::uint64_t> bits_of(const std::vector<double>& values) {
  std::vector<std::uint64_t> bits;
  for (double value : values)
    bits.push_back(std::bit_cast<std::uint64_t>(value));
  return bits;
}

TEST(Checkpoint, DoublesRoundTripBitwise) {
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "checkpoint.h5";
  const std::vector<double> values = awkward_doubles();
  Checkpoint::write_atomically(path, [&](Checkpoint& checkpoint) {
    checkpoint.put("values", std::span<const double>(values));
    checkpoint.put_scalar("nan", values[11]);
    checkpoint.put_scalar("negative_zero", -0.0);
  });
  const Checkpoint checkpoint = Checkpoint::open(path);
  EXPECT_EQ(bits_of(checkpoint.get<double>("values")), bits_of(values));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(checkpoint.get_scalar<double>("nan")),
            std::bit_cast<std::uint64_t>(values[11]));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(checkpoint.get_scalar<double>("negative_zero")),
            std::bit_cast<std::uint64_t>(-0.0));
}

TEST(Checkpoint, EveryTypeRoundTripsUnderNestedNames) {
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "checkpoint.h5";
  const std::vector<std::int64_t> ids = {std::numeric_limits<std::int64_t>::min(), -1, 0,
                                         std::numeric_limits<std::int64_t>::max()};
  const std::vector<std::int32_t> materials = {std::numeric_limits<std::int32_t>::min(), 7};
  std::vector<std::uint32_t> rng_state(624);
  for (size_t k = 0; k < rng_state.size(); ++k) {
    rng_state[k] = static_cast<std::uint32_t>(0xffffffffu - 977 * k);
  }
  const std::vector<std::uint64_t> wide = {0, std::numeric_limits<std::uint64_t>::max()};
  const std::vector<double> empty;
  Checkpoint::write_atomically(path, [&](Checkpoint& checkpoint) {
    checkpoint.put("particles/id", std::span<const std::int64_t>(ids));
    checkpoint.put("particles/material", std::span<const std::int32_t>(materials));
    checkpoint.put("rng/mt19937", std::span<const std::uint32_t>(rng_state));
    checkpoint.put("rng/wide", std::span<const std::uint64_t>(wide));
    checkpoint.put("pairs/spring_x", std::span<const double>(empty));
    checkpoint.put_scalar("step", std::int64_t{75000000});
    checkpoint.put_scalar("rng/draws", 12);  // an int: stored as int64
    checkpoint.put_scalar("time", 0.75);
    checkpoint.put_string("config", "[shear]\nvelocity = 0.012\n");
    checkpoint.put_string("particles/note", "");
  });
  const Checkpoint checkpoint = Checkpoint::open(path);
  EXPECT_EQ(checkpoint.get<std::int64_t>("particles/id"), ids);
  EXPECT_EQ(checkpoint.get<std::int32_t>("particles/material"), materials);
  EXPECT_EQ(checkpoint.get<std::uint32_t>("rng/mt19937"), rng_state);
  EXPECT_EQ(checkpoint.get<std::uint64_t>("rng/wide"), wide);
  EXPECT_TRUE(checkpoint.get<double>("pairs/spring_x").empty());
  EXPECT_EQ(checkpoint.get_scalar<std::int64_t>("step"), 75000000);
  EXPECT_EQ(checkpoint.get_scalar<std::int64_t>("rng/draws"), 12);
  EXPECT_EQ(checkpoint.get_scalar<double>("time"), 0.75);
  EXPECT_EQ(checkpoint.get_string("config"), "[shear]\nvelocity = 0.012\n");
  EXPECT_EQ(checkpoint.get_string("particles/note"), "");
  EXPECT_TRUE(checkpoint.contains("rng/draws"));
  EXPECT_TRUE(checkpoint.contains("particles/id"));
  EXPECT_FALSE(checkpoint.contains("particles/radius"));
  EXPECT_FALSE(checkpoint.contains("nothing/here/at/all"));
  EXPECT_EQ(checkpoint.array_names(),
            (std::vector<std::string>{"pairs/spring_x", "particles/id", "particles/material",
                                      "rng/mt19937", "rng/wide"}));
}

// The message of the OutputError that `body` throws, or a failure.
template <class Body>
std::string error_of(Body body) {
  try {
    body();
  } catch (const OutputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no OutputError was thrown";
  return "";
}

TEST(Checkpoint, ReadingTheWrongTypeOrAMissingNameSaysWhich) {
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "checkpoint.h5";
  const std::vector<double> x = {1.0, 2.0};
  Checkpoint::write_atomically(path, [&](Checkpoint& checkpoint) {
    checkpoint.put("particles/x", std::span<const double>(x));
    checkpoint.put_scalar("step", std::int64_t{5});
    checkpoint.put_string("config", "x");
  });
  const Checkpoint checkpoint = Checkpoint::open(path);
  const auto mentions = [&](const std::string& message, std::initializer_list<const char*> words) {
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    for (const char* word : words)
      EXPECT_NE(message.find(word), std::string::npos) << message;
  };
  mentions(error_of([&] { checkpoint.get<std::int64_t>("particles/x"); }),
           {"particles/x", "float64", "int64"});
  mentions(error_of([&] { checkpoint.get<double>("particles/y"); }), {"particles/y", "no array"});
  mentions(error_of([&] { checkpoint.get<double>("missing/group/y"); }), {"missing/group/y"});
  mentions(error_of([&] { checkpoint.get<double>("step"); }), {"step", "single int64"});
  mentions(error_of([&] { checkpoint.get_scalar<double>("step"); }), {"step", "int64", "float64"});
  mentions(error_of([&] { checkpoint.get_scalar<double>("particles/x"); }),
           {"particles/x", "array"});
  mentions(error_of([&] { checkpoint.get_scalar<double>("dt"); }), {"dt"});
  mentions(error_of([&] { checkpoint.get_string("step"); }), {"step", "not a string"});
  mentions(error_of([&] { checkpoint.get_string("particles/x"); }), {"particles/x"});
}

TEST(Checkpoint, PuttingANameTwiceOrAReservedNameIsAnError) {
  ScratchDirectory scratch;
  Checkpoint checkpoint = Checkpoint::create(scratch.path() / "checkpoint.h5");
  const std::vector<double> x = {1.0};
  checkpoint.put("a/x", std::span<const double>(x));
  EXPECT_THROW(checkpoint.put("a/x", std::span<const double>(x)), OutputError);
  EXPECT_THROW(checkpoint.put_scalar("a/x", 1.0), OutputError);
  EXPECT_THROW(checkpoint.put_scalar("a", 1.0), OutputError);  // "a" is a group
  EXPECT_THROW(checkpoint.put_scalar("format", 1.0), OutputError);
  EXPECT_THROW(checkpoint.put("/absolute", std::span<const double>(x)), OutputError);
  EXPECT_THROW(checkpoint.put("a//b", std::span<const double>(x)), OutputError);
  EXPECT_THROW(checkpoint.put("", std::span<const double>(x)), OutputError);
  checkpoint.put_scalar("b", 1.0);
  EXPECT_THROW(checkpoint.put_string("b", "x"), OutputError);
  checkpoint.close();
  EXPECT_THROW(checkpoint.put_scalar("c", 1.0), OutputError);
}

TEST(Checkpoint, OpenedCheckpointIsReadOnly) {
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "checkpoint.h5";
  Checkpoint::write_atomically(
      path, [](Checkpoint& checkpoint) { checkpoint.put_scalar("step", std::int64_t{1}); });
  Checkpoint checkpoint = Checkpoint::open(path);
  EXPECT_THROW(checkpoint.put_scalar("other", 1.0), OutputError);
}

TEST(Checkpoint, FailedWriteLeavesThePreviousCheckpointAndNoTemporary) {
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "checkpoint.h5";
  Checkpoint::write_atomically(
      path, [](Checkpoint& checkpoint) { checkpoint.put_scalar("step", std::int64_t{1000}); });
  const auto size_before = fs::file_size(path);
  EXPECT_THROW(Checkpoint::write_atomically(path,
                                            [](Checkpoint& checkpoint) {
                                              checkpoint.put_scalar("step", std::int64_t{2000});
                                              throw std::runtime_error("disk on fire");
                                            }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(temporary_path(path)));
  EXPECT_EQ(fs::file_size(path), size_before);
  EXPECT_EQ(Checkpoint::open(path).get_scalar<std::int64_t>("step"), 1000);
  // And the next good one replaces it.
  Checkpoint::write_atomically(
      path, [](Checkpoint& checkpoint) { checkpoint.put_scalar("step", std::int64_t{3000}); });
  EXPECT_EQ(Checkpoint::open(path).get_scalar<std::int64_t>("step"), 3000);
}

TEST(Checkpoint, LargeStateRoundTrips) {
  // About the size of a shear8k state: 30 arrays of 10^5 doubles.
  ScratchDirectory scratch;
  const fs::path path = scratch.path() / "checkpoint.h5";
  std::vector<std::vector<double>> arrays(30, std::vector<double>(100000));
  for (size_t a = 0; a < arrays.size(); ++a) {
    for (size_t k = 0; k < arrays[a].size(); ++k) {
      arrays[a][k] = std::sin(static_cast<double>(a * 100000 + k));
    }
  }
  Checkpoint::write_atomically(path, [&](Checkpoint& checkpoint) {
    for (size_t a = 0; a < arrays.size(); ++a) {
      checkpoint.put("state/array_" + std::to_string(a), std::span<const double>(arrays[a]));
    }
  });
  const Checkpoint checkpoint = Checkpoint::open(path);
  for (size_t a = 0; a < arrays.size(); ++a) {
    EXPECT_EQ(bits_of(checkpoint.get<double>("state/array_" + std::to_string(a))),
              bits_of(arrays[a]));
  }
}

}  // namespace
}  // namespace gouge::output
