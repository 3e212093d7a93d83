// Oblique impact of a sphere on a frictional wall (μ = 0.3, e = 0.98) in the
// gross-sliding regime: the contact point slides in one direction for the whole
// contact, so the friction force is μ|F_n| throughout and, integrating,
//   J_t = μ J_n                                       (1)
// with the impulses measured from the velocity changes, J = m Δv. The torque
// about the centre is r' n × F_t with lever r' = r − δ/2, so the spin after the
// rebound is
//   ω = ∫ r' F_t dt / I,   I = 2/5 m r²,             (2)
// between J_t (r − δ_max/2)/I and J_t r/I: using r for the lever is exact to
// δ_max/(2r) ≈ 4e-4 here (δ_max ≈ 45 nm, r = 60 µm). To tell r' from r the
// test also rebuilds the torque from the sampled force and overlap,
// τ = (r − δ/2) n × F_t with n = −ẑ, and integrates it as velocity Verlet does
// (trapezoid over the steps): ω must match that to 1e-9.
//
// Gross sliding throughout: the contact-point slip speed v_t − ω r falls during
// the impact by (1 + 5/2) μ J_n/m ≤ 7/2 μ (1 + e) v_n = 2.08 v_n, so with
// v_t = 5 v_n it never reaches zero (checked below). Sliding also starts at
// once: at first touch k_t|ξ|/(μ F_n) = 6 (G*/E*) v_t/(μ v_n) ≈ 21 > 1.
// (1) holds to the tiny attractive part of F_n before separation (friction
// uses |F_n|), negligible for e = 0.98; tolerance 1% (issue requirement).

#include <gtest/gtest.h>

#include <cmath>

#include "physics.hpp"

namespace gouge::test {
namespace {

TEST(WallObliqueImpact, GrossSlidingImpulseAndSpin) {
  const double radius = 60e-6, normal_speed = 0.2, tangential_speed = 1.0;  // m, m/s, m/s
  const double friction = 0.3;
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  materials.set_interaction(grain, grain, {friction, 0.98});

  const double mass = sphere_mass(radius), inertia = 0.4 * mass * radius * radius;
  const double t_c = hertz_contact_time(mass, radius, effective_youngs(), normal_speed);
  SimulationSettings settings;
  settings.time_step = t_c / 2000.0;
  settings.skin = 0.2 * radius;
  settings.threads = 1;
  settings.force_kernel = ForceKernel::scalar;
  Simulation sim(settings, materials);
  sim.add_wall({"floor", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, grain});
  const double gap = 50.0 * settings.time_step * normal_speed;
  const auto id = sim.add_particle({{0.0, 0.0, radius + gap},
                                    {tangential_speed, 0.0, -normal_speed},
                                    {0.0, 0.0, 0.0},
                                    radius,
                                    grain});

  bool touched = false;
  double max_overlap = 0.0, min_slip = tangential_speed;
  Eigen::Vector3d torque_previous = Eigen::Vector3d::Zero(),
                  spin_from_torque = Eigen::Vector3d::Zero();
  for (int s = 0; s < 20000; ++s) {
    sim.step();
    const Body b = body(sim, id);
    const double overlap = radius - b.x.z();
    const Eigen::Vector3d normal(0.0, 0.0, -1.0);  // from the sphere to the wall
    const Eigen::Vector3d f_t = b.f - b.f.dot(normal) * normal;
    const Eigen::Vector3d torque =
        overlap > 0.0 ? Eigen::Vector3d((radius - 0.5 * overlap) * normal.cross(f_t))
                      : Eigen::Vector3d::Zero();
    spin_from_torque += 0.5 * settings.time_step * (torque_previous + torque) / inertia;
    torque_previous = torque;
    if (overlap > 0.0) {
      touched = true;
      max_overlap = std::max(max_overlap, overlap);
      min_slip = std::min(min_slip,
                          b.v.x() - b.w.y() * (radius - 0.5 * overlap));  // contact point, along x
    }
    if (touched && overlap < 0.0) break;
  }
  ASSERT_TRUE(touched);
  sim.run(5);
  const Body out = body(sim, id);
  ASSERT_GT(out.x.z(), radius) << "the sphere did not leave the wall";

  const double normal_impulse = mass * (out.v.z() + normal_speed);          // N s, J_n = m Δv_z
  const double tangential_impulse = mass * (tangential_speed - out.v.x());  // N s, J_t = −m Δv_x
  EXPECT_GT(min_slip, 0.1 * tangential_speed) << "not gross sliding throughout";
  EXPECT_NEAR(out.v.y(), 0.0, 1e-15);

  const double impulse_error = tangential_impulse / (friction * normal_impulse) - 1.0;
  std::printf("oblique wall: J_t/(mu J_n) - 1 = %.3e, e_n = %.5f, ", impulse_error,
              out.v.z() / normal_speed);
  EXPECT_LT(std::abs(impulse_error), 0.01);

  // Spin about +y: the friction on the sphere, −F x̂, acts at the contact point
  // −r ẑ, so τ = (−r ẑ) × (−F x̂) = r F ŷ: it spins up towards rolling in +x.
  const double spin_upper = tangential_impulse * radius / inertia;
  const double spin_lower = tangential_impulse * (radius - 0.5 * max_overlap) / inertia;
  std::printf("omega_y = %.8g rad/s, J_t r/I = %.8g (relative %.3e), lower bound %.8g\n", out.w.y(),
              spin_upper, out.w.y() / spin_upper - 1.0, spin_lower);
  std::printf("omega_y vs integrated (r - delta/2) n x F_t: relative %.3e\n",
              out.w.y() / spin_from_torque.y() - 1.0);
  EXPECT_NEAR(out.w.y(), spin_from_torque.y(), 1e-9 * spin_upper);
  EXPECT_LE(out.w.y(), spin_upper * (1.0 + 1e-9));
  EXPECT_GE(out.w.y(), spin_lower * (1.0 - 1e-9));
  EXPECT_NEAR(out.w.x(), 0.0, 1e-9 * spin_upper);
  EXPECT_NEAR(out.w.z(), 0.0, 1e-9 * spin_upper);
}

}  // namespace
}  // namespace gouge::test
