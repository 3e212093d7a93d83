#pragma once
// Per-contact coefficients of the Hertz–Mindlin law from the two bodies' radii,
// inverse masses and the material pair (DESIGN §2). Computed once per pair at
// the neighbour build, not every step.

#include "gouge/contact_law.hpp"
#include "gouge/material.hpp"

namespace gouge {

// radius_j = +∞ stands for a flat wall (R* = r_i); inverse_mass 0 is an
// infinitely massive body (a plate sphere or a wall), so m* is the other mass.
ContactCoefficients<double> pair_coefficients(const PairMaterialConstants& material,
                                              double radius_i, double radius_j,
                                              double inverse_mass_i, double inverse_mass_j);

}  // namespace gouge
