// Conservation in a dense, elastic (e = 1), frictionless (μ = 0) packing:
// 320 spheres on a slightly compressed FCC lattice (radii 60 µm ± 0.4%,
// nearest-neighbour distance 0.998 × 120 µm, so most neighbours overlap by up
// to ~0.7 µm: a vibrating solid with ~1400 persistent contacts), periodic in x,
// held in y and z by four frictionless walls, with random velocities (~0.3 m/s)
// and spins.
//
// Energy: velocity Verlet is symplectic, so without dissipation the total
// E = kinetic + elastic (Σ 2/5 k_n δ², walls included) has no drift, only an
// O((ω dt)²) bounded offset (measured: it settles within the first 1000 steps,
// at −8e-6 of E for dt = 1e-9 s and −3e-7 for dt = 2e-10 s, then stays flat).
// With dt = 2e-10 s the worst |E(t) − E(0)|/E(0) over 1e5 steps must stay
// below 1e-6 (issue requirement). A skin of 0.2 µm makes the list rebuild
// (wrap, reorder, history transfer) hundreds of times during the run.
//
// Momentum: the walls are normal to y and z and frictionless, and every pair
// force acts as ±F on its two spheres, so the x momentum is conserved to
// round-off: 1e-12 of Σ m |v_x| (issue requirement).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "physics.hpp"

namespace gouge::test {
namespace {

TEST(Conservation, DensePeriodicPackingEnergyAndMomentum) {
  constexpr double r0 = 60e-6;             // m, nominal radius
  constexpr double nn = 0.998 * 2.0 * r0;  // m, nearest-neighbour distance
  const double a = nn * std::sqrt(2.0);    // m, FCC cube edge
  constexpr int nx = 5, ny = 4, nz = 4;    // cubes; 4 spheres each
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  materials.set_interaction(grain, grain, {0.0, 1.0});
  SimulationSettings settings;
  // s; the contact oscillation period 2π √(m*/(2 E* √(R* δ))) is ≈ 5e-7 s at δ ≈ 0.3 µm
  // and the Hertz contact time of a 1 m/s impact 3.9e-7 s: dt ≈ t_c/2000.
  settings.time_step = 2e-10;
  settings.skin =
      0.2e-6;  // m; small, so the list is rebuilt (and the particles reordered) during the run
  settings.box.periodic_x = true;
  settings.box.length_x = nx * a;
  settings.threads = 1;
  settings.force_kernel = ForceKernel::automatic;
  Simulation sim(settings, materials);

  // Walls just touching the outermost layers (overlap 0.1% of r0 for a nominal sphere).
  const double y_top = (ny - 0.5) * a, z_top = (nz - 0.5) * a;
  const double reach = 0.999 * r0;
  sim.add_wall({"y_low", {0.0, 1.0, 0.0}, -reach, {0.0, 0.0, 0.0}, grain});
  sim.add_wall({"y_high", {0.0, -1.0, 0.0}, -(y_top + reach), {0.0, 0.0, 0.0}, grain});
  sim.add_wall({"z_low", {0.0, 0.0, 1.0}, -reach, {0.0, 0.0, 0.0}, grain});
  sim.add_wall({"z_high", {0.0, 0.0, -1.0}, -(z_top + reach), {0.0, 0.0, 0.0}, grain});

  std::mt19937_64 random(20240611);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        for (const auto& s : basis) {
          const Eigen::Vector3d x((i + s[0] + 0.25) * a, (j + s[1]) * a, (k + s[2]) * a);
          const Eigen::Vector3d v(0.3 * gauss(random), 0.3 * gauss(random), 0.3 * gauss(random));
          const Eigen::Vector3d w(3e3 * gauss(random), 3e3 * gauss(random), 3e3 * gauss(random));
          sim.add_particle({x, v, w, r0 * (1.0 + 0.004 * unit(random)), grain});
        }
  ASSERT_EQ(sim.particles().size(), 320u);

  sim.compute_forces();
  const double e0 = sim.kinetic_energy() + sim.elastic_energy();
  const double p0 = sim.momentum().x();
  double scale = 0.0;  // Σ m |v_x|, kg m/s
  for (std::size_t q = 0; q < sim.particles().size(); ++q)
    scale += std::abs(sim.particles().velocity_x[q]) / sim.particles().inverse_mass[q];
  const std::int64_t contacts = sim.contact_count();
  std::printf("contacts %lld, kinetic %.3e J, elastic %.3e J\n", static_cast<long long>(contacts),
              sim.kinetic_energy(), sim.elastic_energy());
  EXPECT_GT(contacts, 1000);

  double worst_energy = 0.0, worst_momentum = 0.0;
  for (int block = 0; block < 100; ++block) {
    sim.run(1000);
    worst_energy =
        std::max(worst_energy, std::abs(sim.kinetic_energy() + sim.elastic_energy() - e0) / e0);
    worst_momentum = std::max(worst_momentum, std::abs(sim.momentum().x() - p0) / scale);
  }
  const double drift = (sim.kinetic_energy() + sim.elastic_energy() - e0) / e0;
  std::printf(
      "after 1e5 steps: energy drift %.3e (worst %.3e), x momentum error %.3e of sum m|v_x|, "
      "rebuilds %lld\n",
      drift, worst_energy, worst_momentum, static_cast<long long>(sim.phase_times().rebuilds));
  EXPECT_EQ(sim.step_count(), 100000);
  EXPECT_GT(sim.phase_times().rebuilds, 100);
  EXPECT_LT(std::abs(drift), 1e-6);
  EXPECT_LT(worst_energy, 1e-6);
  EXPECT_LT(worst_momentum, 1e-12);
  // The packing stayed a packing (a blow-up would conserve nothing, but check anyway).
  EXPECT_GT(sim.contact_count(), contacts / 2);
}

}  // namespace
}  // namespace gouge::test
