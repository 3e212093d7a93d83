#pragma once
// The per-particle data the pair pass reads, packed into one record per
// particle (array of structures) once per step. A batch of pairs then loads
// each partner with three 32-byte loads and a register transpose instead of
// ten scattered gathers (measured in gouge-bench contact_kernel).

#include "gouge/aligned.hpp"

namespace gouge::detail {

struct alignas(32) Kinematics {
  double position_x, position_y, position_z, radius;           // m
  double velocity_x, velocity_y, velocity_z, unused_velocity;  // m/s
  double spin_x, spin_y, spin_z, unused_spin;                  // rad/s
};
static_assert(sizeof(Kinematics) == 96);

}  // namespace gouge::detail
