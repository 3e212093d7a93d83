#pragma once
// Umbrella header of the embeddable kernel.
#include "gouge/boundaries.hpp"
#include "gouge/coefficients.hpp"
#include "gouge/contact_law.hpp"
#include "gouge/material.hpp"
#include "gouge/pairs.hpp"
#include "gouge/particles.hpp"
#include "gouge/simd.hpp"
#include "gouge/simulation.hpp"
#include "gouge/state.hpp"
