#pragma once
// The pair contacts of a simulation (δ > 0, walls excluded) with their force
// split into normal and tangential parts, for the series and the snapshots.

#include <cstddef>
#include <span>

#include <Eigen/Core>

#include "gouge/simulation.hpp"

namespace gouge::run {

struct ContactForce {
  std::size_t first = 0, second = 0;  // particle indices (valid until the next rebuild)
  Eigen::Vector3d normal;             // unit, from first to second (minimum image)
  double normal_force = 0.0;          // N, > 0 in compression: −F·n with F the force on first
  Eigen::Vector3d tangential;         // N, the tangential part of the force on first
};

// Calls visit(const ContactForce&) for every pair in contact, in pair order.
// Needs the last force pass's pair results (Simulation::pair_results() throws otherwise).
template <class Visit>
void for_each_contact(const Simulation& simulation, Visit&& visit) {
  const std::span<const PairResult> results = simulation.pair_results("for_each_contact");
  const ParticleStore& p = simulation.particles();
  const PairList& pairs = simulation.pairs();
  for (std::size_t k = 0; k < results.size(); ++k) {
    const PairResult& result = results[k];
    if (!(result.half_overlap > 0.0)) continue;
    ContactForce contact;
    contact.first = static_cast<std::size_t>(pairs.first[k]);
    contact.second = static_cast<std::size_t>(pairs.second[k]);
    const std::size_t i = contact.first, j = contact.second;
    contact.normal =
        Eigen::Vector3d{p.position_x[j] - p.position_x[i] + pairs.shift_x[k],
                        p.position_y[j] - p.position_y[i], p.position_z[j] - p.position_z[i]}
            .normalized();
    const Eigen::Vector3d force{result.force_x, result.force_y, result.force_z};
    contact.normal_force = -force.dot(contact.normal);
    contact.tangential = force + contact.normal_force * contact.normal;
    visit(contact);
  }
}

}  // namespace gouge::run
