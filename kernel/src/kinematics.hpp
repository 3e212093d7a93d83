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
// one write per step. Between steps a grain's record usually holds the next
// step's first half already (Simulation::grains_ahead_): the gather did it
// while the grain's force and velocities were in registers.

#include <cstddef>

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

// The most particles a simulation holds: the pair pass finds a pair's records
// by 32-bit byte offsets (PairList::first_record), index × 96 < 2^32.
inline constexpr std::size_t largest_particle_count = 0xFFFFFFFFu / sizeof(Kinematics);

// Stores a record computed in registers field by field: an aggregate copy
// (`records[q] = record`) went through the stack, whose wide loads of narrow
// stores stall store forwarding.
inline void store_record(Kinematics& to, const Kinematics& from) {
  to.position_x = from.position_x;
  to.position_y = from.position_y;
  to.position_z = from.position_z;
  to.radius = from.radius;
  to.velocity_x = from.velocity_x;
  to.velocity_y = from.velocity_y;
  to.velocity_z = from.velocity_z;
  to.inverse_mass = from.inverse_mass;
  to.spin_x = from.spin_x;
  to.spin_y = from.spin_y;
  to.spin_z = from.spin_z;
  to.inverse_inertia = from.inverse_inertia;
}

}  // namespace gouge::detail
