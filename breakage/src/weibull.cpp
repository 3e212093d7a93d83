// The Weibull strength law (weibull.hpp) and uniform rotations (random.hpp).

#include "gouge/breakage/weibull.hpp"

#include <cmath>
#include <limits>

#include "gouge/breakage/random.hpp"

namespace gouge::breakage {

double survival_probability(const WeibullLaw& law, double diameter, double stress) {
  if (std::isinf(law.critical_strength)) return 1.0;
  const double size = std::pow(diameter / law.characteristic_diameter, 3.0);
  return std::exp(-size * std::pow(stress / law.critical_strength, law.modulus));
}

double draw_strength(const WeibullLaw& law, double diameter, std::mt19937_64& random) {
  const double u = 1.0 - uniform_unit(random);  // in (0, 1]: −ln U is finite
  if (std::isinf(law.critical_strength)) return std::numeric_limits<double>::infinity();
  return law.critical_strength *
         std::pow(law.characteristic_diameter / diameter, 3.0 / law.modulus) *
         std::pow(-std::log(u), 1.0 / law.modulus);
}

Eigen::Matrix3d random_rotation(std::mt19937_64& random) {
  constexpr double two_pi = 6.283185307179586;
  const double u1 = uniform_unit(random), u2 = uniform_unit(random), u3 = uniform_unit(random);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const Eigen::Quaterniond rotation(a * std::sin(two_pi * u2), a * std::cos(two_pi * u2),
                                    b * std::sin(two_pi * u3), b * std::cos(two_pi * u3));
  return rotation.normalized().toRotationMatrix();
}

}  // namespace gouge::breakage
