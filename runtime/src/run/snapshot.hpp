#pragma once
// A snapshot of every particle and contact into the run file (DESIGN §4):
// positions, radii, velocities, generation, strength, octahedral shear stress,
// potential energy and material per particle; ids, normal and tangential
// force per contact (pairs with δ > 0, walls excluded).

#include <span>

#include "gouge/simulation.hpp"
#include "output/run_file.hpp"

namespace gouge::run {

// Per-particle values computed by the caller (breakage/particle_stress), in
// the simulation's particle order.
struct ParticleStressView {
  std::span<const double> octahedral_stress;  // Pa
  std::span<const double> potential_energy;   // J
};

// Writes /snapshots/NNNNNN and flushes; returns the index.
int write_snapshot(output::RunFile& file, const Simulation& simulation,
                   const ParticleStressView& stress);

}  // namespace gouge::run
