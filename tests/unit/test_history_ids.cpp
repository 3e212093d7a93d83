// Contact history is carried across neighbour rebuilds by particle id
// (kernel/src/neighbour.cpp): through a table by low id when the ids are dense,
// through a binary search of the sorted entries when they are not. Both must
// give every new pair the same spring, so a run whose ids are spread a billion
// apart follows the run with the file's ids bit for bit, and so does its
// energy budget. The rebuild also
// refuses an id used twice, by name.

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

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

// A repeated id is refused at the rebuild, which names the smallest repeated
// one: found through one flag per id when the ids are dense, through a sort
// when they are spread out (kernel/src/neighbour.cpp, require_unique_ids).
// refusal() builds grains in a row with these ids and steps once: the error, or "".
std::string refusal(const std::vector<std::int64_t>& ids) {
  MaterialTable materials;
  const int grain = materials.add({"grain", 65e9, 0.25, 2900.0});
  SimulationSettings settings;
  settings.time_step = 1e-8;
  settings.skin = 1e-5;
  settings.threads = 1;
  Simulation sim(settings, materials);
  try {
    for (std::size_t k = 0; k < ids.size(); ++k)
      sim.add_particle({{1e-3 * static_cast<double>(k), 0.0, 0.0},
                        {0.0, 0.0, 0.0},
                        {0.0, 0.0, 0.0},
                        1e-4,
                        grain,
                        -1,
                        ids[k]});
    sim.step();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

// Ids are ≥ 0 (a negative one asks for the next free id) and below the largest
// int64 (which would leave no next free id): the extremes are 0 and the
// largest allowed, dense near the top, as wide apart as can be otherwise.
TEST(HistoryIds, RepeatedExtremeIdsAreRefused) {
  constexpr std::int64_t top = std::numeric_limits<std::int64_t>::max() - 1;
  EXPECT_EQ(refusal({0, top + 1}), "particle id = " + std::to_string(top + 1) +
                                       " is out of range; allowed: 0 to " + std::to_string(top) +
                                       ", or < 0 for the next free id");
  EXPECT_EQ(refusal({top, -1}),
            "no free particle id is left (the largest is " + std::to_string(top) + ")");
  EXPECT_EQ(refusal({top - 3, top - 1, top, top - 3}),
            "particle id = " + std::to_string(top - 3) + " is used twice");  // through the flags
  EXPECT_EQ(refusal({0, top, 5, top}), "particle id = " + std::to_string(top) + " is used twice");
  EXPECT_EQ(refusal({top - 3, top - 1, top, top - 2}), "");
  EXPECT_EQ(refusal({0, top, 5, 6}), "");
}

TEST(HistoryIds, ARepeatedIdIsRefusedByName) {
  for (const std::int64_t stride : {std::int64_t{1}, std::int64_t{1'000'000'007}}) {
    // 5 and 7 repeat, 7 first.
    const std::vector<std::int64_t> ids{9 * stride,  7 * stride, 5 * stride,
                                        11 * stride, 7 * stride, 5 * stride};
    EXPECT_EQ(refusal(ids), "particle id = " + std::to_string(5 * stride) + " is used twice")
        << "stride " << stride;
  }
}

}  // namespace
}  // namespace gouge::test
