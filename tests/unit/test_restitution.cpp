// Damped head-on impact (e < 1, μ = 0) of two identical spheres: the kernel's
// rebound ratio v_out/v_in against an independent RK4 integration, written
// here, of the same normal law (DESIGN §2):
//   m* δ'' = −(k_n δ + γ_n δ'),  k_n = 4/3 E* √(R* δ),
//   γ_n = −2√(5/6) β √(2 E* √(R* δ) m*),  β = ln e / √(ln² e + π²),
// from δ = 0, δ' = v_in until δ returns to 0 (the force is not clamped, so it
// turns attractive shortly before separation, as in LIGGGHTS; the contact ends
// when δ = 0, not when F_n = 0). Within 0.5% (issue requirement) at 0.01, 0.1
// and 1 m/s for e = 0.87 and 0.5.
//
// What the ODE shows (checked below too): with γ_n ∝ δ^{1/4} the rebound ratio
// does not depend on the impact speed, and with the 2√(5/6) β prefactor it is
// the input e to ~1e-8 (an independent Python RK4 agrees), so the kernel's
// restitution must come out as e itself. The kernel's remaining error is O(dt):
// the damping force of a velocity-Verlet step sees the half-step velocity.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <tuple>

#include "physics.hpp"

namespace gouge::test {
namespace {

// Rebound ratio of the normal ODE, RK4 with `steps_per_contact` steps per Hertz
// contact time, the last step shortened by bisection to end exactly at δ = 0.
double ode_restitution(double m_eff, double r_eff, double e_eff, double restitution, double speed,
                       int steps_per_contact) {
  const double stiffness = 4.0 / 3.0 * e_eff * std::sqrt(r_eff);  // N/m^{3/2}
  const double damping = -2.0 * std::sqrt(5.0 / 6.0) * damping_beta(restitution) *
                         std::sqrt(2.0 * e_eff * std::sqrt(r_eff) * m_eff);  // kg s⁻¹ m^{-1/4}
  using State = std::array<double, 2>;                                       // δ, δ'
  const auto rate = [&](const State& s) -> State {
    if (s[0] <= 0.0) return {s[1], 0.0};  // apart: no force
    const double force = stiffness * std::pow(s[0], 1.5) + damping * std::pow(s[0], 0.25) * s[1];
    return {s[1], -force / m_eff};
  };
  const auto rk4 = [&](const State& s, double h) {
    const State k1 = rate(s);
    const State k2 = rate({s[0] + 0.5 * h * k1[0], s[1] + 0.5 * h * k1[1]});
    const State k3 = rate({s[0] + 0.5 * h * k2[0], s[1] + 0.5 * h * k2[1]});
    const State k4 = rate({s[0] + h * k3[0], s[1] + h * k3[1]});
    return State{s[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
                 s[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])};
  };
  const double h = hertz_contact_time(m_eff, r_eff, e_eff, speed) / steps_per_contact;
  State s{0.0, speed};
  for (int n = 0; n < 100 * steps_per_contact; ++n) {
    const State next = rk4(s, h);
    if (next[0] < 0.0 && n > 0) {
      double low = 0.0, high = h;  // δ(low) ≥ 0 > δ(high)
      for (int b = 0; b < 60; ++b) {
        const double mid = 0.5 * (low + high);
        (rk4(s, mid)[0] >= 0.0 ? low : high) = mid;
      }
      return -rk4(s, low)[1] / speed;
    }
    s = next;
  }
  ADD_FAILURE() << "the ODE contact did not end";
  return 0.0;
}

// The kernel: relative normal speed after separation over the one before.
double kernel_restitution(double radius, double restitution, double speed, double time_step) {
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  materials.set_interaction(grain, grain, {0.0, restitution});
  SimulationSettings settings;
  settings.time_step = time_step;
  settings.skin = 0.2 * radius;
  settings.threads = 1;
  settings.force_kernel = ForceKernel::scalar;
  Simulation sim(settings, materials);
  const double gap = 50.0 * time_step * speed;
  const auto a =
      sim.add_particle({{0.0, 0.0, 0.0}, {0.5 * speed, 0.0, 0.0}, {0.0, 0.0, 0.0}, radius, grain});
  const auto b = sim.add_particle(
      {{2.0 * radius + gap, 0.0, 0.0}, {-0.5 * speed, 0.0, 0.0}, {0.0, 0.0, 0.0}, radius, grain});
  bool touched = false;
  for (int s = 0; s < 20000; ++s) {
    sim.step();
    const double overlap = 2.0 * radius - (body(sim, b).x - body(sim, a).x).norm();
    if (overlap > 0.0) touched = true;
    if (touched && overlap < 0.0) {
      sim.run(5);  // apart: velocities are final
      return (body(sim, b).v.x() - body(sim, a).v.x()) / speed;
    }
  }
  ADD_FAILURE() << "the kernel contact did not end (touched: " << touched << ")";
  return 0.0;
}

class Restitution : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(Restitution, MatchesIndependentOde) {
  const auto [restitution, speed] = GetParam();
  const double radius = 60e-6;
  const double m_eff = 0.5 * sphere_mass(radius), r_eff = 0.5 * radius, e_eff = effective_youngs();

  const double reference = ode_restitution(m_eff, r_eff, e_eff, restitution, speed, 200000);
  // The reference itself is converged far below the tolerance, and equals e.
  EXPECT_NEAR(ode_restitution(m_eff, r_eff, e_eff, restitution, speed, 100000), reference,
              1e-6 * reference);
  EXPECT_NEAR(reference, restitution, 1e-6);

  const double t_c = hertz_contact_time(m_eff, r_eff, e_eff, speed);
  const double got = kernel_restitution(radius, restitution, speed, t_c / 2000.0);
  const double error = got / reference - 1.0;
  std::printf("e = %.2f, v = %g m/s: kernel v_out/v_in = %.6f, ODE %.6f, error %.3e\n", restitution,
              speed, got, reference, error);
  RecordProperty("restitution_error", std::to_string(error));
  EXPECT_LT(std::abs(error), 0.005);
}

INSTANTIATE_TEST_SUITE_P(RestitutionAndSpeed, Restitution,
                         ::testing::Combine(::testing::Values(0.87, 0.5),
                                            ::testing::Values(0.01, 0.1, 1.0)),
                         [](const ::testing::TestParamInfo<std::tuple<double, double>>& param) {
                           std::string name = "e";
                           name += std::to_string(std::lround(std::get<0>(param.param) * 100));
                           name += "_v";
                           name += std::to_string(std::lround(std::get<1>(param.param) * 1000));
                           name += "mm_per_s";
                           return name;
                         });

}  // namespace
}  // namespace gouge::test
