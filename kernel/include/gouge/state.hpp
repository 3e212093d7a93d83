#pragma once
// The complete dynamic state of a Simulation: what a checkpoint stores so that
// a resumed run continues bitwise identically to an uninterrupted one.
// Everything else the kernel holds (law coefficients, gather lists, packed
// records, thread slices) is derived from this deterministically.

#include <cstdint>
#include <vector>

#include "gouge/aligned.hpp"
#include "gouge/boundaries.hpp"
#include "gouge/particles.hpp"

namespace gouge {

struct KernelState {
  ParticleStore particles;  // in the kernel's current order, extra fields included
  // The neighbour list as built, with its contact history: pair order decides
  // the order of every force sum, so it is part of the state.
  AlignedVector<std::int64_t> pair_first, pair_second;  // particle indices, i < j
  AlignedVector<double> pair_shift_x;                   // m, periodic image
  AlignedVector<double> spring_x, spring_y, spring_z;   // m, tangential springs ξ
  // J, the budget each pair kept in files written before the running totals (below); zero since
  AlignedVector<double> dissipated_normal, dissipated_tangential, contact_work;
  AlignedVector<double> last_force_x, last_force_y, last_force_z;  // N, force on i of the last pass
  // J, the energy budget's running totals (Simulation::energy_totals_): dissipated by
  // normal and tangential damping, the contacts' work, the walls' work. (Named for
  // what they first held, the share of pairs and particles that are gone, when the
  // flows were kept per pair: files of then still read, their arrays above.)
  double retired_normal = 0.0, retired_tangential = 0.0, retired_work = 0.0,
         retired_wall_work = 0.0;
  double initial_elastic_energy = 0.0;  // J, when the budget started
  bool budget_started = false;
  AlignedVector<double> built_x, built_y, built_z;  // m, positions at the last build
  std::vector<PlanarWall> walls;
  // The walls at the last build: how far they moved since decides the next rebuild.
  std::vector<PlanarWall> built_walls;
  std::vector<RigidGroup> groups;
  double time = 0.0;        // s
  std::int64_t step = 0;    // steps taken
  double time_step = 0.0;   // s
  bool rebuild_due = true;  // the next step rebuilds the neighbour list first
  bool forces_due = true;   // the next step recomputes forces first
};

}  // namespace gouge
