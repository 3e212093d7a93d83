// The pair pass adds each pair's force straight into its two particles' sums,
// through a cross slot where a pair joins two blocks, one per block and
// particle, which several pairs may add to (PairList::first_sum). Checked
// against an independent sum: every particle's force and torque rebuilt from
// the per-pair results (each pair once per partner, by the gather lists) and
// the wall contacts, on a packing cut into several blocks. And skipping the
// per-pair results and the store's motion (Simulation::PairResults::skip)
// changes nothing else, once a step keeps them again.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

#include "sheared_packing.hpp"

namespace gouge::test {
namespace {

struct Totals {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  double scale = 0.0;  // Σ |contribution|, N: the size of the rounding to expect
};

// Particle q's force and torque from its pairs' results and its wall contacts.
std::vector<Totals> independent_totals(const Simulation& simulation) {
  const ParticleStore& p = simulation.particles();
  const PairList& pairs = simulation.pairs();
  std::vector<Totals> totals(p.size());
  for (std::size_t q = 0; q < p.size(); ++q) {
    for (std::uint32_t m = pairs.gather_begin[q]; m < pairs.gather_begin[q + 1]; ++m) {
      const std::uint32_t entry = pairs.gather_entries[m];
      const PairResult& r = pairs.results[entry >> 1];
      const double sign = (entry & 1u) == 0 ? 1.0 : -1.0;  // i feels +F, j −F
      const Eigen::Vector3d force{r.force_x, r.force_y, r.force_z};
      totals[q].force += sign * force;
      // Both partners turn the same way: r' (n × F_t), with the lever r − δ/2.
      totals[q].torque +=
          (p.radius[q] - r.half_overlap) * Eigen::Vector3d{r.torque_x, r.torque_y, r.torque_z};
      totals[q].scale += force.norm();
    }
  }
  std::vector<WallContact> walls;
  simulation.wall_contacts(walls);
  for (const WallContact& contact : walls) {
    Totals& t = totals[contact.particle];
    const std::size_t q = contact.particle;
    const Eigen::Vector3d centre{p.position_x[q], p.position_y[q], p.position_z[q]};
    t.force += contact.force;
    t.torque += (contact.contact_point - centre).cross(contact.force);
    t.scale += contact.force.norm();
  }
  return totals;
}

TEST(PairSums, EveryParticleGetsEachOfItsPairsOnceAcrossBlocks) {
  // Frictional side walls, so that walls add torques too.
  auto simulation = sheared_packing(2, 0.3);
  simulation->run(300);
  simulation->compute_forces();  // forces and results of one pass, walls evaluated alike
  const ParticleStore& p = simulation->particles();
  const PairList& pairs = simulation->pairs();
  // The test means something only if some pairs join two blocks.
  ASSERT_GT(pairs.sums.size(), p.size() + 1) << "no cross slots: the packing is one block";
  ASSERT_GT(pairs.cross_sums.size(), 50u);
  // And that some cross slots take several pairs (one slot per block and particle).
  std::size_t cross_contributions = 0;
  const std::size_t sink = pairs.sums.size() - 1;
  for (std::size_t k = 0; k < pairs.count; ++k) {
    for (const std::uint32_t offset : {pairs.first_sum[k], pairs.second_sum[k]}) {
      const std::size_t target = offset / sizeof(ParticleSum);
      cross_contributions += target >= p.size() && target < sink ? 1 : 0;
    }
  }
  ASSERT_GT(cross_contributions, pairs.cross_sums.size() + 20);

  const std::vector<Totals> expected = independent_totals(*simulation);
  int wrong = 0;
  double largest = 0.0;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const Eigen::Vector3d force{p.force_x[q], p.force_y[q], p.force_z[q]};
    const Eigen::Vector3d torque{p.torque_x[q], p.torque_y[q], p.torque_z[q]};
    const double scale = expected[q].scale;
    const double force_error = (force - expected[q].force).norm();
    // Torque scale: force × the largest lever, the radius.
    const double torque_error = (torque - expected[q].torque).norm() / p.radius[q];
    largest = std::max(largest, std::max(force_error, torque_error) / std::max(scale, 1e-300));
    if ((force_error > 1e-13 * scale || torque_error > 1e-13 * scale) && ++wrong <= 5) {
      ADD_FAILURE() << "particle " << q << ": force " << force.transpose() << " against "
                    << expected[q].force.transpose() << ", torque " << torque.transpose()
                    << " against " << expected[q].torque.transpose();
    }
  }
  std::printf("%zu particles, %zu cross slots, largest relative difference %.2g\n", p.size(),
              pairs.cross_sums.size(), largest);
  EXPECT_EQ(wrong, 0);
}

TEST(PairResults, SkippingThemChangesNothingElse) {
  // Energy budget on and frictional walls: every per-pair and per-wall array in play.
  auto keep = sheared_packing(2, 0.3, true);
  auto skip = sheared_packing(2, 0.3, true);
  for (int s = 0; s < 400; ++s) {
    keep->step(Simulation::PairResults::keep);
    skip->step(Simulation::PairResults::skip);
  }
  EXPECT_TRUE(keep->pair_results_current());
  EXPECT_FALSE(skip->pair_results_current());
  // The skipping run's store is not current, and says so to its readers.
  EXPECT_TRUE(keep->store_current());
  EXPECT_FALSE(skip->store_current());
  EXPECT_THROW((void)std::as_const(*skip).particles(), std::logic_error);
  EXPECT_THROW(skip->particles(), std::logic_error);
  EXPECT_THROW((void)skip->kinetic_energy(), std::logic_error);
  EXPECT_THROW((void)skip->energy_budget(), std::logic_error);
  EXPECT_THROW((void)skip->save_state(), std::logic_error);
  EXPECT_THROW(skip->compute_forces(), std::logic_error);
  const std::size_t walls = skip->walls().size();
  EXPECT_THROW(skip->add_wall(skip->walls().front()), std::logic_error);
  EXPECT_EQ(skip->walls().size(), walls);  // refused before anything was added

  // One step that keeps them: the same store, budget and results as a run
  // that kept them all along.
  keep->step();
  skip->step();
  ASSERT_TRUE(skip->pair_results_current());
  ASSERT_TRUE(skip->store_current());
  expect_bitwise_equal(*keep, *skip);
  const EnergyBudget budget_keep = keep->energy_budget(), budget_skip = skip->energy_budget();
  EXPECT_EQ(std::memcmp(&budget_keep, &budget_skip, sizeof budget_keep), 0);
  const PairList &a = keep->pairs(), &b = skip->pairs();
  ASSERT_EQ(a.count, b.count);
  EXPECT_EQ(std::memcmp(a.results.data(), b.results.data(), a.count * sizeof(PairResult)), 0);

  // run(n) keeps them on its last step only.
  skip->run(5);
  EXPECT_TRUE(skip->pair_results_current());
  EXPECT_TRUE(skip->store_current());
}

}  // namespace
}  // namespace gouge::test
