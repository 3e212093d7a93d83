// Determinism (DESIGN §3): the same set-up gives bitwise-identical states for
// any thread count. One thread against two (and three), compared by particle id with
// memcmp on positions, velocities and spins (no tolerance), on
//  - ~1900 grains cut from the shear8k packing (a random dense packing at
//    10 MPa, diameters 90–150 µm), sheared at 1 m/s between corrugated plates
//    (the top one force-driven), friction 0.5, e = 0.87; 1000 steps with a
//    1 µm skin, so with many neighbour rebuilds;
//  - the shear8k benchmark case itself (7996 grains), 300 steps.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>

#include <tbb/global_control.h>

#include "physics.hpp"
#include "shear8k.hpp"
#include "sheared_packing.hpp"

namespace gouge::test {
namespace {

TEST(Threads, OneAndTwoThreadsBitwiseEqualOnShearedPacking) {
  auto one = sheared_packing(1);
  auto two = sheared_packing(2);
  ASSERT_EQ(one->threads(), 1);
  ASSERT_EQ(two->threads(), 2);
  one->run(1000);
  two->run(1000);
  std::size_t grains = 0;
  for (auto g : one->particles().group)
    grains += g < 0 ? 1 : 0;
  std::printf("%zu grains: %lld contacts, %lld rebuilds\n", grains,
              static_cast<long long>(one->contact_count()),
              static_cast<long long>(one->phase_times().rebuilds));
  EXPECT_GT(grains, 1800u);
  EXPECT_GT(one->phase_times().rebuilds, 5);  // the first build plus several during the run
  EXPECT_EQ(one->phase_times().rebuilds, two->phase_times().rebuilds);
  EXPECT_GT(one->contact_count(),
            static_cast<std::int64_t>(2 * grains));  // dense: coordination > 4
  expect_bitwise_equal(*one, *two);
}

// Three threads as well: their runs of blocks (8 blocks, so 2, 3 and 3) cut
// the packing elsewhere, so other grains are late (Simulation::late_grains_),
// gathered once the blocks that add to them are done.
TEST(Threads, OneTwoAndThreeThreadsBitwiseEqualOnShear8k) {
  bench::Shear8kOptions options;
  options.threads = 1;
  auto one = bench::make_shear8k(options);
  options.threads = 2;
  auto two = bench::make_shear8k(options);
  options.threads = 3;
  auto three = bench::make_shear8k(options);
  ASSERT_EQ(two->threads(), 2);
  ASSERT_EQ(three->threads(), 3);
  one->run(300);
  two->run(300);
  three->run(300);
  EXPECT_GT(one->contact_count(), 20000);
  expect_bitwise_equal(*one, *two);
  expect_bitwise_equal(*one, *three);
}

// Two slices on one thread (TBB allowed a single thread): whichever slice runs
// first finds its late particles' writers in the other slice not done and
// leaves them, and the second, the last to leave, gathers them
// (kernel/src/late_gather.hpp). Forgetting them, or gathering them before
// their sums are complete, would change the forces of the grains at the
// slices' faces.
TEST(Threads, LateParticlesLeftToTheLastSliceGiveTheSameBits) {
  bench::Shear8kOptions options;
  options.threads = 1;
  auto one = bench::make_shear8k(options);
  std::unique_ptr<Simulation> serial_two;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    options.threads = 2;
    serial_two = bench::make_shear8k(options);
    ASSERT_EQ(serial_two->threads(), 2);
    serial_two->run(200);
  }
  one->run(200);
  expect_bitwise_equal(*one, *serial_two);
}

}  // namespace
}  // namespace gouge::test
