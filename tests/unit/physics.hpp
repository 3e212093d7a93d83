#pragma once
// Independent reference formulas for the tests: Hertz theory of the elastic
// impact of two spheres and the material mixing rules of DESIGN §2, written
// from the equations here and never by calling the kernel's own helpers
// (pair_coefficients, MaterialTable::pair, damping_factor_from_restitution), so
// a mistake in the kernel cannot cancel in the comparison. SI units throughout.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "gouge/simulation.hpp"

namespace gouge::test {

// The shear8k grain (DESIGN §4): E = 65 GPa, ν = 0.25, ρ = 2900 kg/m³.
inline constexpr double youngs = 65e9;
inline constexpr double poisson = 0.25;
inline constexpr double density = 2900.0;

// 1/E* = Σ (1 − ν²)/E over the two bodies (same material on both sides).
inline double effective_youngs(double e = youngs, double nu = poisson) {
  return 1.0 / (2.0 * (1.0 - nu * nu) / e);
}
// 1/G* = Σ 2(2 − ν)(1 + ν)/E over the two bodies.
inline double effective_shear(double e = youngs, double nu = poisson) {
  return 1.0 / (2.0 * 2.0 * (2.0 - nu) * (1.0 + nu) / e);
}
inline double sphere_mass(double radius, double rho = density) {
  return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * rho;
}

// Hertz elastic impact, m* δ'' = −k δ^{3/2} with k = 4/3 E* √R*, δ(0) = 0, δ'(0) = v.
// Energy: ½ m* v² = 2/5 k δ_max^{5/2}  ⇒  δ_max = (15 m* v² / (16 E* √R*))^{2/5}.
inline double hertz_max_overlap(double m_eff, double r_eff, double e_eff, double v) {
  return std::pow(15.0 * m_eff * v * v / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
}
// F_max = k δ_max^{3/2}.
inline double hertz_max_force(double m_eff, double r_eff, double e_eff, double v) {
  return 4.0 / 3.0 * e_eff * std::sqrt(r_eff) *
         std::pow(hertz_max_overlap(m_eff, r_eff, e_eff, v), 1.5);
}
// Contact duration. From the energy integral δ' = v √(1 − (δ/δ_max)^{5/2}),
//   t_c = 2 (δ_max/v) ∫₀¹ dx/√(1 − x^{5/2}) = 2 (δ_max/v) · (2/5) B(2/5, 1/2),
// with (2/5) B(2/5, 1/2) = (2/5) Γ(2/5) Γ(1/2)/Γ(9/10) = 1.47162…, so
//   t_c = 2.94325 δ_max/v = 2.94325 (15/16)^{2/5} (m*²/(R* E*² v))^{1/5}
//       = 2.86824 (m*²/(R* E*² v))^{1/5},
// the common "2.868" form (the exponent of R* is 1, not 2: (√R*)^{2/5} = R*^{1/5}).
inline double hertz_integral_constant() {
  return 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
}
inline double hertz_contact_time(double m_eff, double r_eff, double e_eff, double v) {
  return 2.0 * hertz_integral_constant() * hertz_max_overlap(m_eff, r_eff, e_eff, v) / v;
}

// The damping prefactor of DESIGN §2: γ_n = −2√(5/6) β √(S_n m*), β = ln e/√(ln² e + π²).
inline double damping_beta(double restitution) {
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

// Linear interpolation of the time at which a sampled signal crosses zero
// between samples (t0, s0) and (t1, s1) of opposite sign.
inline double zero_crossing(double t0, double s0, double t1, double s1) {
  return t0 + (t1 - t0) * s0 / (s0 - s1);
}

// State of a particle by id (the kernel reorders particles at rebuilds).
struct Body {
  Eigen::Vector3d x, v, w, f, t;
};
inline Body body(const Simulation& sim, std::int64_t id) {
  const auto& p = sim.particles();
  const std::int64_t index = sim.index_of(id);
  if (index < 0) throw std::out_of_range("no particle with id " + std::to_string(id));
  const auto q = static_cast<std::size_t>(index);
  return {{p.position_x[q], p.position_y[q], p.position_z[q]},
          {p.velocity_x[q], p.velocity_y[q], p.velocity_z[q]},
          {p.angular_velocity_x[q], p.angular_velocity_y[q], p.angular_velocity_z[q]},
          {p.force_x[q], p.force_y[q], p.force_z[q]},
          {p.torque_x[q], p.torque_y[q], p.torque_z[q]}};
}

}  // namespace gouge::test
