// The wall law runs only on the grains within the skin of a wall at the last
// neighbour build (WallCandidates). A wall that moves must therefore call a
// rebuild once it has moved half the skin along its normal
// (Simulation::walls_moved), even when no particle moves. Here grains rest in a
// row at gaps of 1.05 to 1.95 skins from a wall that advances a fifth of a skin
// at a time: at the last build every grain was beyond the skin, so each one
// the wall reaches is felt only if a rebuild came in between. The force on a
// grain the wall has just reached is Hertz's, F = 4/3 E* √r δ^{3/2} (a flat
// wall: R* = r; at rest: no damping, no tangential force), written here from
// the theory.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "physics.hpp"

namespace gouge::test {
namespace {

constexpr int grains = 10;
constexpr double radius = 50e-6;  // m

std::unique_ptr<Simulation> row_before_wall(double skin) {
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  materials.set_interaction(grain, grain, {0.5, 0.87});
  SimulationSettings settings;
  settings.time_step = 1e-8;
  settings.skin = skin;
  settings.threads = 2;
  auto simulation = std::make_unique<Simulation>(settings, std::move(materials));
  // A frictional wall z = offset (normal +z), so that its springs are in play too.
  simulation->add_wall({"floor", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, grain});
  for (int k = 0; k < grains; ++k) {
    const double gap = (1.05 + 0.1 * k) * skin;
    // 300 µm apart in x: no grain touches another.
    simulation->add_particle(
        {{300e-6 * k, 0.0, radius + gap}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, radius, grain, -1, k});
  }
  return simulation;
}

TEST(WallCandidates, AWallMovingBetweenRebuildsMeetsEveryGrainItReaches) {
  constexpr double skin = 10e-6;  // m
  const double hertz_stiffness = 4.0 / 3.0 * effective_youngs() * std::sqrt(radius);
  // Forces alone (compute_forces), then full steps (step), which rebuild at
  // different places.
  for (const bool stepping : {false, true}) {
    SCOPED_TRACE(stepping ? "step()" : "compute_forces()");
    auto simulation = row_before_wall(skin);
    simulation->compute_forces();
    int reached = 0;
    for (int move = 1; move <= 12; ++move) {
      simulation->walls()[0].offset += 0.2 * skin;
      const ParticleStore& p = simulation->particles();
      std::vector<double> force_before(p.force_z.begin(), p.force_z.end());
      std::vector<std::int64_t> id_before(p.id.begin(), p.id.end());
      if (stepping)
        simulation->step();
      else
        simulation->compute_forces();
      for (std::size_t q = 0; q < p.size(); ++q) {
        // Particles may have been reordered by a rebuild: match them by id.
        std::size_t before = 0;
        while (id_before[before] != p.id[q])
          ++before;
        if (force_before[before] != 0.0) continue;  // touched before: moving now
        const double overlap = p.radius[q] - (p.position_z[q] - simulation->walls()[0].offset);
        if (overlap > 0.0) {
          const double hertz = hertz_stiffness * std::pow(overlap, 1.5);
          EXPECT_NEAR(p.force_z[q], hertz, 1e-12 * hertz)
              << "grain " << p.id[q] << " after move " << move << ", overlap " << overlap;
          ++reached;
        } else {
          EXPECT_EQ(p.force_z[q], 0.0) << "grain " << p.id[q] << " after move " << move;
        }
        EXPECT_EQ(p.force_x[q], 0.0);
        EXPECT_EQ(p.force_y[q], 0.0);
      }
    }
    // The wall advanced 2.4 skins: it reached every grain.
    EXPECT_EQ(reached, grains);
  }
}

}  // namespace
}  // namespace gouge::test
