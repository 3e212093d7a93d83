// Contact history is carried across neighbour rebuilds by particle id
// (kernel/src/neighbour.cpp): through a table by low id when the ids are dense,
// through a binary search of the sorted entries when they are not. Both must
// give every new pair the same spring, so a run whose ids are spread a billion
// apart follows the run with the file's ids bit for bit, and so does its
// energy budget (whose retired part is summed in key order).

#include <gtest/gtest.h>

#include <cstring>

#include "sheared_packing.hpp"

namespace gouge::test {
namespace {

TEST(HistoryIds, SparseIdsCarryTheSameHistoryAsDenseOnes) {
  constexpr std::int64_t stride = 1'000'000'007;
  auto dense = sheared_packing(2, 0.3, true);
  auto sparse = sheared_packing(2, 0.3, true, stride);
  dense->run(600);
  sparse->run(600);
  ASSERT_GE(dense->phase_times().rebuilds, 5) << "the test needs rebuilds to carry history";
  EXPECT_EQ(dense->phase_times().rebuilds, sparse->phase_times().rebuilds);

  // Same insertion order and the same (monotone) id order, so the same indices.
  const ParticleStore &p = dense->particles(), &q = sparse->particles();
  ASSERT_EQ(p.size(), q.size());
  int differing = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    ASSERT_EQ(q.id[k], p.id[k] * stride);
    const double a[6] = {p.position_x[k], p.position_y[k], p.position_z[k],
                         p.velocity_x[k], p.velocity_y[k], p.velocity_z[k]};
    const double b[6] = {q.position_x[k], q.position_y[k], q.position_z[k],
                         q.velocity_x[k], q.velocity_y[k], q.velocity_z[k]};
    if (std::memcmp(a, b, sizeof a) != 0) ++differing;
  }
  EXPECT_EQ(differing, 0);

  // The springs themselves, and that there are some to carry.
  const PairList &one = dense->pairs(), &two = sparse->pairs();
  ASSERT_EQ(one.count, two.count);
  std::size_t sprung = 0;
  for (std::size_t k = 0; k < one.count; ++k) {
    if (one.spring_x[k] != 0.0) ++sprung;
    EXPECT_EQ(one.spring_x[k], two.spring_x[k]);
    EXPECT_EQ(one.spring_z[k], two.spring_z[k]);
  }
  EXPECT_GT(sprung, one.count / 4);
  const EnergyBudget a = dense->energy_budget(), b = sparse->energy_budget();
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
}

}  // namespace
}  // namespace gouge::test
