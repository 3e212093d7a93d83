// Snapshots (snapshot.hpp).

#include "run/snapshot.hpp"

#include <cstdint>
#include <vector>

#include "run/contact_forces.hpp"
#include "run/shear_cell.hpp"

namespace gouge::run {

int write_snapshot(output::RunFile& file, const Simulation& simulation,
                   const ParticleStressView& stress) {
  const ParticleStore& particles = simulation.particles();
  const std::size_t n = particles.size();
  std::vector<std::int32_t> generation(n);
  const AlignedVector<double>& generation_values =
      particles.field(particles.field_index(generation_field));
  for (std::size_t p = 0; p < n; ++p)
    generation[p] = static_cast<std::int32_t>(generation_values[p]);

  std::vector<std::int64_t> pair_ids;
  std::vector<double> normal_force, tangential_force;
  for_each_contact(simulation, [&](const ContactForce& contact) {
    pair_ids.push_back(particles.id[contact.first]);
    pair_ids.push_back(particles.id[contact.second]);
    normal_force.push_back(contact.normal_force);
    tangential_force.insert(tangential_force.end(), {contact.tangential.x(), contact.tangential.y(),
                                                     contact.tangential.z()});
  });

  output::SnapshotView view;
  view.time = simulation.time();
  view.step = simulation.step_count();
  view.id = {particles.id.data(), n};
  view.position.x = {particles.position_x.data(), n};
  view.position.y = {particles.position_y.data(), n};
  view.position.z = {particles.position_z.data(), n};
  view.radius = {particles.radius.data(), n};
  view.velocity.x = {particles.velocity_x.data(), n};
  view.velocity.y = {particles.velocity_y.data(), n};
  view.velocity.z = {particles.velocity_z.data(), n};
  view.generation = generation;
  view.strength = {particles.field(particles.field_index(strength_field)).data(), n};
  view.octahedral_stress = stress.octahedral_stress;
  view.potential_energy = stress.potential_energy;
  view.material = {particles.material.data(), n};
  view.pair = pair_ids;
  view.normal_force = normal_force;
  view.tangential_force = tangential_force;
  view.tangential_components = 3;
  return file.write_snapshot(view);
}

}  // namespace gouge::run
