// The half neighbour list against an independent search: every pair i < j
// whose surfaces are closer than the skin (|x_j − x_i| < r_i + r_j + skin, x
// by minimum image where periodic), but two rigid-group members, is listed
// exactly once, and no other pair is. Checked by testing all n(n − 1)/2 pairs
// on the shear8k packing (periodic x, plates) and on the sheared packing
// (walls, frequent rebuilds) after it has been sheared.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "shear8k.hpp"
#include "sheared_packing.hpp"

namespace gouge::test {
namespace {

using PairKey = std::pair<std::int32_t, std::int32_t>;

// Every qualifying pair by testing them all, with the list's own arithmetic
// for the distance (x_j − x_i, then the period added or taken away).
std::vector<PairKey> all_pairs_within_reach(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  const Box& box = sim.settings().box;
  const double skin = sim.settings().skin;
  std::vector<PairKey> found;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (p.group[i] >= 0 && p.group[j] >= 0) continue;
      const double raw_dx = p.position_x[j] - p.position_x[i];
      double shift = 0.0;
      if (box.periodic_x && raw_dx > 0.5 * box.length_x) shift = -box.length_x;
      if (box.periodic_x && raw_dx < -0.5 * box.length_x) shift = box.length_x;
      const double dx = raw_dx + shift;
      const double dy = p.position_y[j] - p.position_y[i];
      const double dz = p.position_z[j] - p.position_z[i];
      const double reach = p.radius[i] + p.radius[j] + skin;
      if (dx * dx + dy * dy + dz * dz < reach * reach)
        found.emplace_back(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
    }
  }
  return found;
}

void expect_list_is_exact(const Simulation& sim) {
  const PairList& pairs = sim.pairs();
  std::vector<PairKey> listed;
  for (std::size_t k = 0; k < pairs.count; ++k) {
    EXPECT_LT(pairs.first[k], pairs.second[k]) << "pair " << k;
    listed.emplace_back(pairs.first[k], pairs.second[k]);
  }
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(std::adjacent_find(listed.begin(), listed.end()), listed.end()) << "a pair twice";
  const std::vector<PairKey> expected = all_pairs_within_reach(sim);
  std::vector<PairKey> missing, extra;
  std::set_difference(expected.begin(), expected.end(), listed.begin(), listed.end(),
                      std::back_inserter(missing));
  std::set_difference(listed.begin(), listed.end(), expected.begin(), expected.end(),
                      std::back_inserter(extra));
  std::printf("%zu pairs within reach, %zu missing, %zu extra\n", expected.size(), missing.size(),
              extra.size());
  EXPECT_GT(expected.size(), 1000u);
  EXPECT_TRUE(missing.empty()) << "first missing: " << missing.front().first << ", "
                               << missing.front().second;
  EXPECT_TRUE(extra.empty()) << "first extra: " << extra.front().first << ", "
                             << extra.front().second;
}

TEST(NeighbourList, Shear8kHoldsExactlyThePairsWithinReach) {
  bench::Shear8kOptions options;
  auto sim = bench::make_shear8k(options);
  sim->run(50);
  sim->rebuild_neighbours();
  expect_list_is_exact(*sim);
}

TEST(NeighbourList, ShearedPackingHoldsExactlyThePairsWithinReach) {
  auto sim = sheared_packing(2, 0.3);
  sim->run(400);  // rebuilt every few tens of steps (skin 1 µm)
  sim->rebuild_neighbours();
  expect_list_is_exact(*sim);
}

}  // namespace
}  // namespace gouge::test
