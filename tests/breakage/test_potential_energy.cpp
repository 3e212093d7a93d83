// The particles' potential energies (half of each pair contact's elastic
// energy, all of each wall contact's) add up to the kernel's total elastic
// energy, Simulation::elastic_energy(), to 1e-12 relative, on a dense random
// packing at 10 MPa sheared for a while, so pair springs are loaded; its side
// walls are frictional here, so wall springs are too.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cluster.hpp"
#include "sheared_packing.hpp"

namespace gouge::test {
namespace {

TEST(PotentialEnergy, SumsToTheElasticEnergyOnAShearedPacking) {
  auto sim = sheared_packing(2, 0.3);
  sim->run(300);
  std::vector<WallContact> walls;
  sim->wall_contacts(walls);
  std::vector<double> energy;
  breakage::particle_potential_energy(*sim, walls, energy);
  ASSERT_EQ(energy.size(), sim->particles().size());

  double total = 0.0, wall_total = 0.0;
  for (const double e : energy) {
    EXPECT_GE(e, 0.0);
    total += e;
  }
  for (const WallContact& contact : walls)
    wall_total += contact.elastic_energy;
  const double expected = sim->elastic_energy();
  std::printf(
      "%zu particles, %lld pair contacts, %zu wall contacts: U = %.6e J (walls %.3e J), "
      "sum of particles' energies off by %.2e relative\n",
      energy.size(), static_cast<long long>(sim->contact_count()), walls.size(), expected,
      wall_total, std::abs(total - expected) / expected);
  ASSERT_GT(expected, 0.0);
  EXPECT_GT(walls.size(), 10u);
  EXPECT_GT(wall_total, 0.0);
  EXPECT_NEAR(total, expected, 1e-12 * expected);
  EXPECT_NEAR(total, sim->energy_budget().elastic, 1e-12 * expected);
}

}  // namespace
}  // namespace gouge::test
