// Contact history across the periodic boundary and across neighbour rebuilds.
// Two touching, very heavy spheres (ρ = 1e8 kg/m³, so the contact barely
// changes their motion) move together at 20 m/s along x through x = L, their
// line of centres at 60° to x (so the pair straddles the boundary for a while
// and is stored with a periodic image shift), and slide slowly past each other
// along z at 1 mm/s. Skin 2 µm: the list is rebuilt every ~0.05 µs; at the
// rebuilds positions are wrapped, the particles reordered and the pair's
// (i, j) order flips (the spring then changes sign, ξ being i against j).
// Friction μ = 0.5 keeps the contact sticking, e = 1 so that F_t = −k_t ξ.
//
// Checks, every step, with ξ read from the pair list as A against B:
//   (1) ξ_{n+1} = P_n(ξ_n + u_t dt), with u_t computed here from the bodies'
//       half-step velocities and spins and P_n the projection normal to n:
//       the history is continuous across the wrap and every rebuild (losing
//       it, or a wrong sign at a flip, is an error of size |ξ| ≫ |u_t dt|);
//   (2) the tangential force on A is −k_t ξ with k_t = 8 G* √(R* δ), and the
//       torques are τ_A = r_A' n × F_t and τ_B = r_B' n × F_t (the same sense,
//       DESIGN §2), r' = r − δ/2;
//   (3) at the end ξ equals ξ_ref = Σ P_n(ξ_ref + u_t dt), integrated here
//       from the kinematics alone (never reading the kernel's spring).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics.hpp"

namespace gouge::test {
namespace {

TEST(PeriodicHistory, SpringSurvivesWrapAndRebuilds) {
  constexpr double radius = 60e-6, overlap0 = 0.1e-6, length = 1e-3;  // m
  constexpr double drift = 20.0, slide = 1e-3;                        // m/s
  constexpr double heavy = 1e8;                                       // kg/m³
  MaterialTable materials;
  const int grain = materials.add({"heavy", youngs, poisson, heavy});
  materials.set_interaction(grain, grain, {0.5, 1.0});
  SimulationSettings settings;
  settings.time_step = 1e-9;
  settings.skin = 2e-6;
  settings.box.periodic_x = true;
  settings.box.length_x = length;
  settings.threads = 1;
  settings.force_kernel = ForceKernel::scalar;
  Simulation sim(settings, materials);

  const double theta = std::numbers::pi / 3.0;
  const Eigen::Vector3d n0(std::cos(theta), std::sin(theta), 0.0);
  const Eigen::Vector3d xa(length - 70e-6, 200e-6, 200e-6);
  const auto a = sim.add_particle({xa, {drift, 0.0, 0.5 * slide}, {0.0, 0.0, 0.0}, radius, grain});
  const auto b = sim.add_particle({xa + (2.0 * radius - overlap0) * n0,
                                   {drift, 0.0, -0.5 * slide},
                                   {0.0, 0.0, 0.0},
                                   radius,
                                   grain});

  const double dt = settings.time_step, mass = sphere_mass(radius, heavy),
               inertia = 0.4 * mass * radius * radius;
  const double g_eff = effective_shear(), r_eff = 0.5 * radius;
  Eigen::Vector3d spring_prev = Eigen::Vector3d::Zero(), spring_ref = Eigen::Vector3d::Zero();
  bool straddled = false, a_first = false, b_first = false;
  double worst_increment = 0.0, worst_force = 0.0, worst_torque = 0.0;
  for (int s = 0; s < 5000; ++s) {
    sim.step();
    const Body A = body(sim, a), B = body(sim, b);
    const auto ia = sim.index_of(a), ib = sim.index_of(b);
    // The pair (either order) and its spring as A against B.
    const PairList& pairs = sim.pairs();
    std::size_t k = 0;
    while (k < pairs.count && !((pairs.first[k] == ia && pairs.second[k] == ib) ||
                                (pairs.first[k] == ib && pairs.second[k] == ia)))
      ++k;
    ASSERT_LT(k, pairs.count) << "step " << s << ": the pair is not in the list";
    const double sign = pairs.first[k] == ia ? 1.0 : -1.0;
    (sign > 0 ? a_first : b_first) = true;
    if (pairs.shift_x[k] != 0.0) straddled = true;
    const Eigen::Vector3d spring =
        sign * Eigen::Vector3d(pairs.spring_x[k], pairs.spring_y[k], pairs.spring_z[k]);

    // Geometry at the end of the step (the force pass saw these positions), minimum image in x.
    Eigen::Vector3d separation = B.x - A.x;
    separation.x() -= length * std::round(separation.x() / length);
    const double distance = separation.norm();
    const Eigen::Vector3d n = separation / distance;
    const double overlap = 2.0 * radius - distance;
    ASSERT_GT(overlap, 0.5 * overlap0);
    // Half-step velocities (what the force pass used): v_{n+½} = v_{n+1} − ½ dt F/m.
    const Eigen::Vector3d va = A.v - 0.5 * dt * A.f / mass, vb = B.v - 0.5 * dt * B.f / mass;
    const Eigen::Vector3d wa = A.w - 0.5 * dt * A.t / inertia, wb = B.w - 0.5 * dt * B.t / inertia;
    const double lever = radius - 0.5 * overlap;
    const Eigen::Vector3d u = va - vb + (lever * wa + lever * wb).cross(n);
    const Eigen::Vector3d u_t = u - u.dot(n) * n;
    const auto project = [&](const Eigen::Vector3d& xi) {
      return Eigen::Vector3d(xi - xi.dot(n) * n);
    };

    // (1) one step of history, from the kernel's previous spring.
    const Eigen::Vector3d predicted = project(spring_prev + u_t * dt);
    worst_increment = std::max(worst_increment, (spring - predicted).norm() / (u_t * dt).norm());
    // (3) the reference integral, from kinematics only.
    spring_ref = project(spring_ref + u_t * dt);
    // (2) F_t on A = −k_t ξ.
    const double k_t = 8.0 * g_eff * std::sqrt(r_eff * overlap);
    const Eigen::Vector3d f_t = A.f - A.f.dot(n) * n;
    worst_force = std::max(worst_force, (f_t + k_t * spring).norm() / (k_t * spring.norm()));
    const Eigen::Vector3d torque = lever * n.cross(f_t);
    worst_torque = std::max({worst_torque, (A.t - torque).norm() / torque.norm(),
                             (B.t - torque).norm() / torque.norm()});
    spring_prev = spring;
  }
  const Body A = body(sim, a), B = body(sim, b);
  std::printf(
      "rebuilds %lld, |xi| = %.4e m (w T = %.4e m), worst step error %.3e of |u_t dt|, worst F_t "
      "error %.3e, "
      "worst torque error %.3e, final xi vs reference %.3e\n",
      static_cast<long long>(sim.phase_times().rebuilds), spring_prev.norm(), slide * 5000 * dt,
      worst_increment, worst_force, worst_torque,
      (spring_prev - spring_ref).norm() / spring_ref.norm());
  // The scenario happened: both crossed x = L, the pair straddled it, the order flipped, many
  // rebuilds.
  EXPECT_LT(A.x.x(), 40e-6);
  EXPECT_LT(B.x.x(), 100e-6);
  EXPECT_TRUE(straddled);
  EXPECT_TRUE(a_first && b_first) << "the pair's order never flipped";
  EXPECT_GT(sim.phase_times().rebuilds, 50);
  // ξ grew to about w T (it is nonzero and the right size; ~3% less, because the
  // friction torque spins both spheres up and r'(ω_A + ω_B) × n takes from u_t).
  EXPECT_NEAR(spring_prev.norm(), slide * 5000 * dt, 0.05 * slide * 5000 * dt);
  EXPECT_LT(worst_increment, 1e-6);
  EXPECT_LT(worst_force, 1e-9);
  EXPECT_LT(worst_torque, 1e-9);
  EXPECT_LT((spring_prev - spring_ref).norm(), 1e-9 * spring_ref.norm());
}

}  // namespace
}  // namespace gouge::test
