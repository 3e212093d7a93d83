#pragma once
// Grain strength: the size-dependent Weibull law of the paper (Eq. 1; DESIGN §5):
//   P_s(d, q0) = exp(−(d/d0)³ (q0/q_crit)^m),
// the probability that a grain of diameter d survives an octahedral shear
// stress q0. A grain's strength is drawn once, at its creation, by inverting
// it with a uniform U in (0, 1]:
//   q0 = q_crit (d0/d)^{3/m} (−ln U)^{1/m},
// so smaller grains are stronger (the median scales as d^{−3/m}).

#include <random>

namespace gouge::breakage {

struct WeibullLaw {
  double critical_strength = 0.0;        // q_crit, Pa; +inf: unbreakable
  double modulus = 2.17;                 // m
  double characteristic_diameter = 0.0;  // d0, m
};

// The survival probability P_s of a grain of diameter d (m) at stress q (Pa).
double survival_probability(const WeibullLaw& law, double diameter, double stress);

// One strength draw, Pa (+inf when q_crit is +inf). Consumes one number of
// the engine whatever q_crit is, so the sequence of later draws does not
// depend on it.
double draw_strength(const WeibullLaw& law, double diameter, std::mt19937_64& random);

}  // namespace gouge::breakage
