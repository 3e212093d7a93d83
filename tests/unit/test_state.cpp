// Checkpoint/resume at the kernel level (DESIGN §3): a Simulation restored
// from a saved KernelState continues bitwise identically to the one that
// never stopped, through neighbour rebuilds, frictional walls (wall springs),
// a force-driven plate and contact history.

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "sheared_packing.hpp"

namespace gouge::test {
namespace {

TEST(State, RestoredRunContinuesBitwise) {
  auto original = sheared_packing(2, 0.3);
  original->run(300);
  const KernelState saved = original->save_state();
  original->run(700);

  auto resumed = sheared_packing(1, 0.3);  // another thread count on purpose
  resumed->restore_state(saved);
  EXPECT_EQ(resumed->step_count(), 300);
  resumed->run(700);
  EXPECT_GT(resumed->phase_times().rebuilds, 3);  // the continuation rebuilt its list
  EXPECT_EQ(resumed->step_count(), original->step_count());
  EXPECT_EQ(resumed->time(), original->time());
  expect_bitwise_equal(*original, *resumed);

  // The wall springs were in play and came back too.
  const auto fields = resumed->wall_spring_fields(0);
  double largest = 0.0;
  for (double value : resumed->particles().field(fields[0]))
    largest = std::max(largest, std::abs(value));
  for (double value : resumed->particles().field(fields[1]))
    largest = std::max(largest, std::abs(value));
  EXPECT_GT(largest, 0.0);
}

// Two grain materials, so pairs of three material pairs, whose coefficients
// the pass reads by each pair's material-pair byte (MaterialPairTable): the
// restored list must name them as the saved one did.
TEST(State, RestoredRunWithTwoGrainMaterialsContinuesBitwise) {
  auto original = sheared_packing(2, 0.0, false, 1, true);
  original->run(200);
  const KernelState saved = original->save_state();
  original->run(300);

  auto resumed = sheared_packing(1, 0.0, false, 1, true);
  resumed->restore_state(saved);
  resumed->run(300);
  EXPECT_EQ(resumed->step_count(), original->step_count());
  expect_bitwise_equal(*original, *resumed);
}

TEST(State, RejectsAStateOfAnotherSetUp) {
  auto original = sheared_packing(1);
  original->run(10);
  KernelState saved = original->save_state();
  saved.pair_second.pop_back();
  auto other = sheared_packing(1);
  EXPECT_THROW(other->restore_state(saved), std::invalid_argument);
}

// A pair whose first particle does not come before its second: the force
// pass's sums rely on the half list's order (pair_pass_impl.hpp), so a state
// that breaks it is refused, naming the pair, rather than run.
TEST(State, RejectsAPairOutOfOrder) {
  auto original = sheared_packing(1);
  original->run(10);
  KernelState saved = original->save_state();
  ASSERT_FALSE(saved.pair_first.empty());
  std::swap(saved.pair_first[0], saved.pair_second[0]);
  auto other = sheared_packing(1);
  try {
    other->restore_state(saved);
    ADD_FAILURE() << "a pair out of order was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("pair 0 joins particle"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace gouge::test
