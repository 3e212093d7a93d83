#include "gouge/coefficients.hpp"

#include <cmath>

namespace gouge {

ContactCoefficients<double> pair_coefficients(const PairMaterialConstants& material,
                                              double radius_i, double radius_j,
                                              double inverse_mass_i, double inverse_mass_j) {
  // R* = r_i r_j/(r_i + r_j), → r_i for a wall (r_j = ∞).
  const double effective_radius =
      std::isinf(radius_j) ? radius_i : radius_i * radius_j / (radius_i + radius_j);
  // m* = m_i m_j/(m_i + m_j) = 1/(1/m_i + 1/m_j); an infinitely massive partner leaves m_i.
  const double effective_mass = 1.0 / (inverse_mass_i + inverse_mass_j);
  const double youngs = material.effective_youngs_modulus;
  const double shear = material.effective_shear_modulus;
  const double root_radius = std::sqrt(effective_radius);

  ContactCoefficients<double> k;
  k.stiffness = 4.0 / 3.0 * youngs * root_radius;  // k_n = 4/3 E* √(R* δ)
  // γ_n = D √(S_n m*) with S_n = 2 E* √(R* δ): D √(2 E* √R* m*) δ^{1/4}.
  k.damping = material.damping_factor * std::sqrt(2.0 * youngs * root_radius * effective_mass);
  k.tangential_stiffness_ratio = 6.0 * shear / youngs;           // S_t/k_n = 8G*/(4/3 E*)
  k.tangential_damping_ratio = 2.0 * std::sqrt(shear / youngs);  // √(S_t/S_n) = √(4G*/E*)
  k.friction = material.friction;
  return k;
}

}  // namespace gouge
