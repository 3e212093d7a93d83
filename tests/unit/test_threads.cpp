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

#include "late_gather.hpp"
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

// Two slices on one thread (TBB allowed a single thread): the slice that
// runs first finds the writers of its late plate spheres, blocks of the other
// slice, not done and leaves them, and the second, the last to leave,
// gathers them (kernel/src/late_gather.hpp). Forgetting them, or gathering
// them before their sums are complete, would change the forces on the plates.
// (Slices run in order here, so the late grains, whose writers are all in
// earlier slices, are gathered by their own slice; the protocol's other
// orders are LateGather's test below.)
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

// The protocol itself, with slices in both orders: a run is ready only once
// every writer has marked itself done in this pass, the last slice to leave
// is told so, and a mark or a take of an earlier pass never counts.
TEST(LateGather, RunsWaitForTheirWritersAndTheLastSliceTakesTheRest) {
  detail::LateGather late;
  late.resize(4, 2);
  // Slice 0 owns blocks 0, 1 and run 0, written by block 2; slice 1 owns
  // blocks 2, 3 and run 1, written by blocks 0 and 1.
  late.writers = {2, 0, 1};
  late.runs = {{0, 1, false, 0, 1}, {1, 2, false, 1, 3}};
  for (const bool second_first : {true, false}) {
    const std::uint64_t pass = late.start_pass();
    EXPECT_FALSE(late.ready(late.runs[0], pass));  // marks of the last pass do not count
    EXPECT_FALSE(late.ready(late.runs[1], pass));
    const std::size_t first = second_first ? 1 : 0, second = 1 - first;
    // The first slice: its blocks, then its run, not ready, so left.
    late.block_done(2 * first, pass);
    late.block_done(2 * first + 1, pass);
    EXPECT_FALSE(late.ready(late.runs[first], pass));
    EXPECT_FALSE(late.leave_is_last(2));
    // The second: its run is ready and taken; it leaves last and finds the
    // first slice's run untaken, and ready by now.
    late.block_done(2 * second, pass);
    late.block_done(2 * second + 1, pass);
    ASSERT_TRUE(late.ready(late.runs[second], pass));
    late.take(second, pass);
    EXPECT_TRUE(late.leave_is_last(2));
    EXPECT_TRUE(late.taken(second, pass));
    EXPECT_FALSE(late.taken(first, pass));
    EXPECT_TRUE(late.ready(late.runs[first], pass));
  }
}

}  // namespace
}  // namespace gouge::test
