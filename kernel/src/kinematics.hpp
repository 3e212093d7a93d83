#pragma once
// The per-particle data the pair pass reads, packed into one record per
// particle (array of structures) once per step. A batch of pairs then loads
// each partner with three 32-byte loads and a register transpose instead of
// ten scattered gathers (measured in gouge-bench contact_kernel).
//
// Within a step the records, not the store, hold the free grains' half-step
// velocities: the first half-kick writes them here only, and the gather
// finishes the kick from here into the store (Simulation::rebuild copies them
// back first if it runs in between), which saves the store's velocity arrays
// one write per step.

#include "gouge/aligned.hpp"

namespace gouge::detail {

struct alignas(32) Kinematics {
  double position_x, position_y, position_z, radius;  // m
  double velocity_x, velocity_y, velocity_z;          // m/s
  double inverse_mass;                                // 1/kg
  double spin_x, spin_y, spin_z;                      // rad/s
  double inverse_inertia;                             // 1/(kg m²)
};
static_assert(sizeof(Kinematics) == 96);

}  // namespace gouge::detail
