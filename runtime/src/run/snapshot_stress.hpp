#pragma once
// The per-particle octahedral shear stress and potential energy a snapshot
// stores, computed with the breakage library into buffers kept between
// snapshots.

#include <vector>

#include "gouge/breakage/particle_stress.hpp"
#include "gouge/simulation.hpp"
#include "run/snapshot.hpp"

namespace gouge::run {

class SnapshotStress {
 public:
  // At the simulation's current state (after a step).
  void compute(const Simulation& simulation);
  ParticleStressView view() const { return {stress_.octahedral_shear, energy_}; }

 private:
  std::vector<WallContact> walls_;
  breakage::ParticleStress stress_;
  std::vector<double> energy_;
};

}  // namespace gouge::run
