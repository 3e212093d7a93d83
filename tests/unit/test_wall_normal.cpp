// Elastic (e = 1), frictionless normal impact of a sphere on a planar wall:
// Hertz with R* = r (the wall is flat) and m* = m (the wall is infinitely
// massive). The wall is a different material (steel-like, E = 200 GPa, ν = 0.3)
// so that the mixing rule 1/E* = (1 − ν_g²)/E_g + (1 − ν_w²)/E_w is exercised:
//   δ_max = (15 m v² / (16 E* √r))^{2/5},  F_max = 4/3 E* √r δ_max^{3/2},
//   t_c = 2.868 (m² / (r E*² v))^{1/5};  each within 1% (issue requirement).

#include <gtest/gtest.h>

#include <cmath>

#include "physics.hpp"

namespace gouge::test {
namespace {

TEST(WallNormalImpact, MatchesHertzWithFlatInfinitelyMassiveWall) {
  const double radius = 60e-6, speed = 0.5;  // m, m/s
  const double wall_youngs = 200e9, wall_poisson = 0.3;
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  const int steel = materials.add({"wall", wall_youngs, wall_poisson, 7800.0});
  materials.set_interaction(grain, steel, {0.0, 1.0});

  const double m_eff = sphere_mass(radius), r_eff = radius;
  const double e_eff = 1.0 / ((1.0 - poisson * poisson) / youngs +
                              (1.0 - wall_poisson * wall_poisson) / wall_youngs);
  const double t_c = hertz_contact_time(m_eff, r_eff, e_eff, speed);
  SimulationSettings settings;
  settings.time_step = t_c / 2000.0;
  settings.skin = 0.2 * radius;
  settings.threads = 1;
  settings.force_kernel = ForceKernel::scalar;
  Simulation sim(settings, materials);
  sim.add_wall(
      {"floor", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, steel});  // the plane z = 0, domain z > 0
  const double gap = 100.0 * settings.time_step * speed;
  const auto id = sim.add_particle(
      {{0.0, 0.0, radius + gap}, {0.0, 0.0, -speed}, {0.0, 0.0, 0.0}, radius, grain});

  double previous_time = 0.0, previous_overlap = -gap, entry = -1.0, exit = -1.0;
  double max_overlap = 0.0, max_force = 0.0;
  for (int s = 0; s < 10000 && exit < 0.0; ++s) {
    sim.step();
    const Body b = body(sim, id);
    const double overlap = radius - b.x.z();  // δ = r − (n·x − offset)
    if (overlap > 0.0 && previous_overlap <= 0.0)
      entry = zero_crossing(previous_time, previous_overlap, sim.time(), overlap);
    if (overlap <= 0.0 && previous_overlap > 0.0)
      exit = zero_crossing(previous_time, previous_overlap, sim.time(), overlap);
    max_overlap = std::max(max_overlap, overlap);
    max_force = std::max(max_force, b.f.z());
    previous_time = sim.time();
    previous_overlap = overlap;
  }
  ASSERT_GT(entry, 0.0);
  ASSERT_GT(exit, entry);
  sim.run(5);

  const double overlap_error = max_overlap / hertz_max_overlap(m_eff, r_eff, e_eff, speed) - 1.0;
  const double force_error = max_force / hertz_max_force(m_eff, r_eff, e_eff, speed) - 1.0;
  const double time_error = (exit - entry) / t_c - 1.0;
  std::printf("sphere-wall: delta_max error %.3e, F_max error %.3e, t_c error %.3e\n",
              overlap_error, force_error, time_error);
  EXPECT_LT(std::abs(overlap_error), 0.01);
  EXPECT_LT(std::abs(force_error), 0.01);
  EXPECT_LT(std::abs(time_error), 0.01);
  EXPECT_NEAR(body(sim, id).v.z() / speed, 1.0, 1e-4);  // elastic rebound
  EXPECT_EQ(body(sim, id).v.x(), 0.0);                  // a normal impact stays normal
  EXPECT_EQ(body(sim, id).w.norm(), 0.0);
}

}  // namespace
}  // namespace gouge::test
