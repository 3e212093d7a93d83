// Removing particles mid-run (what the breakage pass does to a parent grain):
// the pairs it was not part of keep their contact history bit for bit, and the
// energy its contacts dissipated stays in the budget.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "sheared_packing.hpp"

namespace gouge::test {
namespace {

using PairKey = std::pair<std::int64_t, std::int64_t>;

// Springs of touching pairs by (lower id, higher id), oriented from the lower id.
std::map<PairKey, Eigen::Vector3d> springs_by_id(const Simulation& sim) {
  std::map<PairKey, Eigen::Vector3d> springs;
  const PairList& pairs = sim.pairs();
  const ParticleStore& p = sim.particles();
  for (std::size_t k = 0; k < pairs.count; ++k) {
    const Eigen::Vector3d spring(pairs.spring_x[k], pairs.spring_y[k], pairs.spring_z[k]);
    if (spring.isZero(0.0)) continue;
    const std::int64_t a = p.id[static_cast<std::size_t>(pairs.first[k])];
    const std::int64_t b = p.id[static_cast<std::size_t>(pairs.second[k])];
    springs[{std::min(a, b), std::max(a, b)}] = a < b ? spring : Eigen::Vector3d(-spring);
  }
  return springs;
}

TEST(RemoveParticles, OthersKeepTheirHistoryAndTheBudgetKeepsItsDissipation) {
  auto sim = sheared_packing(1, 0.3, true);
  sim->run(400);
  const auto before = springs_by_id(*sim);
  const EnergyBudget budget_before = sim->energy_budget();

  // The grain with the most sticking contacts.
  std::map<std::int64_t, int> contacts;
  for (const auto& [key, spring] : before) {
    ++contacts[key.first];
    ++contacts[key.second];
  }
  std::int64_t victim = -1;
  int most = 0;
  for (const auto& [id, count] : contacts) {
    const std::int64_t index = sim->index_of(id);
    if (sim->particles().group[static_cast<std::size_t>(index)] < 0 && count > most) {
      victim = id;
      most = count;
    }
  }
  ASSERT_GE(most, 3);
  const std::size_t count_before = sim->particles().size();
  sim->remove_particles({victim});
  sim->compute_forces();  // rebuilds the list without advancing history
  EXPECT_EQ(sim->particles().size(), count_before - 1);
  EXPECT_LT(sim->index_of(victim), 0);

  const auto after = springs_by_id(*sim);
  std::size_t kept = 0;
  for (const auto& [key, spring] : before) {
    if (key.first == victim || key.second == victim) {
      EXPECT_EQ(after.count(key), 0u);
      continue;
    }
    const auto found = after.find(key);
    ASSERT_NE(found, after.end()) << "pair " << key.first << "-" << key.second
                                  << " lost its history";
    EXPECT_EQ(found->second, spring);  // bitwise
    ++kept;
  }
  EXPECT_GT(kept, 100u);

  // What the victim's contacts dissipated is still counted (sums in another order: rounding only).
  const EnergyBudget budget_after = sim->energy_budget();
  EXPECT_NEAR(budget_after.normal_damping, budget_before.normal_damping,
              1e-12 * budget_before.normal_damping);
  EXPECT_NEAR(budget_after.tangential_damping, budget_before.tangential_damping,
              1e-12 * budget_before.tangential_damping);
  EXPECT_NEAR(budget_after.boundary_work, budget_before.boundary_work,
              1e-12 * std::abs(budget_before.boundary_work));
}

TEST(RemoveParticles, AnUnknownIdIsRefused) {
  auto sim = sheared_packing(1);
  sim->run(5);
  EXPECT_THROW(sim->remove_particles({-5}), std::invalid_argument);
}

}  // namespace
}  // namespace gouge::test
