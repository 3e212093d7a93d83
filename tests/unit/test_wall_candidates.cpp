// The wall law runs only on the grains within the skin of a wall at the last
// neighbour build (WallCandidates). Until the next rebuild a grain may close
// its gap by half a skin and the wall by half a skin along its normal; a wall
// that moves so far calls a rebuild itself (Simulation::walls_moved), even when
// no particle moves. Here grains in a row meet a wall that advances: first at
// rest (the wall's own trigger alone), then drifting towards it (the whole
// skin of the candidate band in use: at the first build no grain touches the
// wall and several lie between half a skin and a skin from it). The force on a
// grain the wall has just reached is Hertz's, F = 4/3 E* √r δ^{3/2} (a flat
// wall: R* = r; restitution 1, so no damping; no tangential motion), written
// here from the theory.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "physics.hpp"

namespace gouge::test {
namespace {

constexpr double radius = 50e-6;    // m
constexpr double skin = 10e-6;      // m
constexpr double time_step = 1e-8;  // s

// Grains at gaps from `first_gap` skins on in steps of 0.05 skin above a
// frictional floor z = 0, 300 µm apart in x (no grain touches another),
// approaching it at `speed` (m/s).
std::unique_ptr<Simulation> row_before_wall(int grains, double first_gap, double speed, int threads,
                                            ForceKernel kernel) {
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  materials.set_interaction(grain, grain, {0.5, 1.0});
  SimulationSettings settings;
  settings.time_step = time_step;
  settings.skin = skin;
  settings.threads = threads;
  settings.force_kernel = kernel;
  auto simulation = std::make_unique<Simulation>(settings, std::move(materials));
  simulation->add_wall({"floor", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, grain});
  for (int k = 0; k < grains; ++k) {
    const double gap = (first_gap + 0.05 * k) * skin;
    simulation->add_particle({{300e-6 * k, 0.0, radius + gap},
                              {0.0, 0.0, -speed},
                              {0.0, 0.0, 0.0},
                              radius,
                              grain,
                              -1,
                              k});
  }
  return simulation;
}

// Advances the wall by `advance` (m) `moves` times, each followed by a step
// (or a force evaluation only); after each, every grain the wall reaches for
// the first time must feel Hertz's force, every grain not reached none.
// Returns how many grains were reached.
int meet_the_wall(Simulation& simulation, int moves, double advance, bool stepping) {
  const double hertz_stiffness = 4.0 / 3.0 * effective_youngs() * std::sqrt(radius);
  int reached = 0;
  for (int move = 1; move <= moves; ++move) {
    simulation.walls()[0].offset += advance;
    const ParticleStore& p = simulation.particles();
    const std::vector<double> force_before(p.force_z.begin(), p.force_z.end());
    const std::vector<std::int64_t> id_before(p.id.begin(), p.id.end());
    if (stepping)
      simulation.step();
    else
      simulation.compute_forces();
    for (std::size_t q = 0; q < p.size(); ++q) {
      // Particles may have been reordered by a rebuild: match them by id.
      std::size_t before = 0;
      while (id_before[before] != p.id[q])
        ++before;
      if (force_before[before] != 0.0) continue;  // touched before: bouncing now
      const double overlap = p.radius[q] - (p.position_z[q] - simulation.walls()[0].offset);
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
  return reached;
}

TEST(WallCandidates, AWallMovingBetweenRebuildsMeetsEveryGrainItReaches) {
  // Grains at rest 1.05 to 1.5 skins away; the wall advances a fifth of a skin
  // at a time, by force evaluations alone, then by full steps.
  for (const bool stepping : {false, true}) {
    SCOPED_TRACE(stepping ? "step()" : "compute_forces()");
    auto simulation = row_before_wall(10, 1.05, 0.0, 2, ForceKernel::automatic);
    simulation->compute_forces();
    EXPECT_EQ(meet_the_wall(*simulation, 12, 0.2 * skin, stepping), 10);
  }
}

TEST(WallCandidates, GrainsAndAWallClosingInTogetherMeetWhereverTheyMeet) {
  // Grains 0.55 to 2.5 skins away drift towards the wall at 0.03 skin per step
  // (a rebuild for them after 17 steps), the wall advances 0.045 skin per step
  // (after 12): until the first rebuild the gap closes by 0.83 skin, so grains
  // listed beyond half a skin are met; between the wall's rebuild and the
  // grains' the gap closes by more than a skin. On every kernel, 1 and 2 threads.
  for (const ForceKernel kernel : {ForceKernel::scalar, ForceKernel::automatic}) {
    for (const int threads : {1, 2}) {
      SCOPED_TRACE(force_kernel_name(kernel) + ", threads " + std::to_string(threads));
      auto simulation = row_before_wall(40, 0.55, 0.03 * skin / time_step, threads, kernel);
      simulation->compute_forces();
      EXPECT_EQ(meet_the_wall(*simulation, 35, 0.045 * skin, true), 40);
    }
  }
}

}  // namespace
}  // namespace gouge::test
