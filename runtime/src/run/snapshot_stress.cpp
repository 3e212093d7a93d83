// Snapshot stress buffers (snapshot_stress.hpp).

#include "run/snapshot_stress.hpp"

#include "gouge/breakage/potential_energy.hpp"

namespace gouge::run {

void SnapshotStress::compute(const Simulation& simulation) {
  simulation.wall_contacts(walls_);
  breakage::particle_stress(simulation, walls_, stress_);
  breakage::particle_potential_energy(simulation, walls_, energy_);
}

}  // namespace gouge::run
