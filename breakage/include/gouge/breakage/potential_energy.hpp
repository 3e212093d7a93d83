#pragma once
// The potential energy of every particle (a snapshot field, DESIGN §4): half
// the elastic energy of each of its pair contacts and all of its wall contacts'
// (a wall has no half to take), with the kernel's expression for a contact's
// stored energy (contact_law.hpp, DESIGN §2):
//   U = 2/5 k_n δ² + ½ k_t |ξ|²,  k_n = 4/3 E* √(R* δ)  (the Hertz term is 8/15 E* √R* δ^{5/2}),
// δ from the current positions and ξ the stored tangential spring, exactly as
// Simulation::elastic_energy() evaluates them; so the particles' energies sum
// to it up to the rounding of the summation order. Read only.

#include <span>
#include <vector>

#include "gouge/simulation.hpp"

namespace gouge::breakage {

// Fills `energy` (J, one entry per particle, indexed like the simulation's
// particle arrays; resized, no allocation when the capacity suffices).
// `wall_contacts` are the simulation's (Simulation::wall_contacts) at the same
// state. Runs on simulation.threads() threads; bitwise the same for any count.
// Throws as particle_stress() does.
void particle_potential_energy(const Simulation& simulation,
                               std::span<const WallContact> wall_contacts,
                               std::vector<double>& energy);

}  // namespace gouge::breakage
