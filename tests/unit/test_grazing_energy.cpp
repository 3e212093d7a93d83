// A collision must never create energy. Sweep sphere–sphere impacts from
// head-on to grazing (impact parameter b up to 0.999 of 2r) and sphere–wall
// impacts from normal to grazing (tangential/normal speed up to 100), with
// friction μ = 0.5 and e = 0.87 or e = 1 (no normal or tangential damping to
// hide a gain): the total kinetic energy (translational + rotational) after the
// collision is at most the one before. Frictionless and elastic (μ = 0, e = 1)
// it is the one before, to velocity Verlet's O((dt/t_c)²) error (see check()). Grazing contacts
// are the dangerous ones: they are short, mostly sliding, and the normal force
// is small and briefly attractive, so a wrong sign or a missing reset in the
// tangential spring shows up there first as an energy gain.

#include <gtest/gtest.h>

#include <cmath>

#include "physics.hpp"

namespace gouge::test {
namespace {

constexpr double radius = 60e-6;  // m

Simulation make(double restitution, double friction, double time_step, int& grain) {
  MaterialTable materials;
  grain = materials.add({"grain", youngs, poisson, density});
  materials.set_interaction(grain, grain, {friction, restitution});
  SimulationSettings settings;
  settings.time_step = time_step;
  settings.skin = 0.2 * radius;
  settings.threads = 1;
  settings.force_kernel = ForceKernel::scalar;
  return Simulation(settings, materials);
}

// Runs until the bodies have touched and are apart again (pair and wall contacts).
void run_collision(Simulation& sim) {
  bool touched = false;
  for (int s = 0; s < 200000; ++s) {
    sim.step();
    const bool in_contact = sim.contact_count() > 0 || sim.elastic_energy() > 0.0;
    if (in_contact) touched = true;
    if (touched && !in_contact) break;
  }
  ASSERT_TRUE(touched);
  sim.run(5);
  ASSERT_EQ(sim.elastic_energy(), 0.0);
}

struct Law {
  double restitution, friction;
};
constexpr Law laws[] = {{0.87, 0.5}, {1.0, 0.5}, {1.0, 0.0}};

// E_after/E_before must be ≤ 1 + 1e-7, and 1 ± 1e-7 without friction and
// damping. The 1e-7 is velocity Verlet's energy error of an elastic impact at
// dt = t_c/1000 (measured ≤ 4.2e-8 in the μ = 0, e = 1 sweeps).
void check(const Law& law, double before, double after, const char* what, double value) {
  std::printf("e = %.2f, mu = %.1f, %s = %6.3f: E_after/E_before - 1 = %.3e\n", law.restitution,
              law.friction, what, value, after / before - 1.0);
  EXPECT_LE(after / before, 1.0 + 1e-7)
      << what << " = " << value << ", e = " << law.restitution << ", mu = " << law.friction;
  if (law.friction == 0.0 && law.restitution == 1.0) {
    EXPECT_NEAR(after / before, 1.0, 1e-7) << what << " = " << value;
  }
}

TEST(GrazingImpact, SphereSphereGainsNoEnergy) {
  const double speed = 1.0;  // m/s, relative
  const double t_c =
      hertz_contact_time(0.5 * sphere_mass(radius), 0.5 * radius, effective_youngs(), speed);
  for (const Law& law : laws)
    for (double b : {0.0, 0.3, 0.6, 0.9, 0.97, 0.99, 0.999}) {
      int grain = 0;
      Simulation sim = make(law.restitution, law.friction, t_c / 1000.0, grain);
      const double gap = 0.01 * radius;
      // Along x with lateral offset b·2r in y, and some spin about z to make the slip direction
      // vary.
      sim.add_particle(
          {{0.0, 0.0, 0.0}, {0.5 * speed, 0.0, 0.0}, {0.0, 0.0, 2000.0}, radius, grain});
      sim.add_particle({{std::sqrt(1.0 - b * b) * 2.0 * radius + gap, b * 2.0 * radius, 0.0},
                        {-0.5 * speed, 0.0, 0.0},
                        {3000.0, 0.0, -1000.0},
                        radius,
                        grain});
      const double before = sim.kinetic_energy();
      run_collision(sim);
      check(law, before, sim.kinetic_energy(), "b/(2r)", b);
    }
}

TEST(GrazingImpact, SphereWallGainsNoEnergy) {
  for (const Law& law : laws)
    for (double ratio : {0.0, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0}) {  // v_t / v_n
      const double normal_speed = 0.05;
      const double t_c =
          hertz_contact_time(sphere_mass(radius), radius, effective_youngs(), normal_speed);
      int grain = 0;
      Simulation sim = make(law.restitution, law.friction, t_c / 1000.0, grain);
      sim.add_wall({"floor", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, grain});
      sim.add_particle({{0.0, 0.0, radius + 1e-8},
                        {ratio * normal_speed, 0.0, -normal_speed},
                        {0.0, -500.0, 0.0},
                        radius,
                        grain});
      const double before = sim.kinetic_energy();
      run_collision(sim);
      check(law, before, sim.kinetic_energy(), "v_t/v_n", ratio);
    }
}

}  // namespace
}  // namespace gouge::test
