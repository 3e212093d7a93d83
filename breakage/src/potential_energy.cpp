#include "gouge/breakage/potential_energy.hpp"

#include <cmath>
#include <cstdint>

#include "gouge/contact_law.hpp"
#include "particle_loop.hpp"

namespace gouge::breakage {

void particle_potential_energy(const Simulation& simulation,
                               std::span<const WallContact> wall_contacts,
                               std::vector<double>& energy) {
  constexpr const char* caller = "breakage::particle_potential_energy";
  detail::require_current_pairs(simulation, caller);
  detail::require_wall_particles(simulation, wall_contacts, caller);
  const ParticleStore& p = simulation.particles();
  const PairList& pairs = simulation.pairs();
  const std::size_t count = p.size();
  energy.resize(count);
  double* const out = energy.data();

  // Pairs: each particle takes half of each contact's U, so the two halves add
  // up to U exactly (½ is a power of two). Each pair's U is evaluated twice,
  // once per partner, with the same operations, so both halves are the same bits.
  detail::for_each_particle_range(simulation, count, [&](std::size_t begin, std::size_t end) {
    for (std::size_t q = begin; q < end; ++q) {
      double sum = 0.0;
      for (std::uint32_t m = pairs.gather_begin[q]; m < pairs.gather_begin[q + 1]; ++m) {
        const std::size_t k = pairs.gather_entries[m] >> 1;
        const auto i = static_cast<std::size_t>(pairs.first[k]);
        const auto j = static_cast<std::size_t>(pairs.second[k]);
        // δ at the current positions, written as Simulation::elastic_energy()
        // writes it (observables.cpp, pair_overlap), for the same bits.
        const double dx = p.position_x[j] - p.position_x[i] + pairs.shift_x[k];
        const double dy = p.position_y[j] - p.position_y[i], dz = p.position_z[j] - p.position_z[i];
        const double overlap = pairs.radius_sum[k] - std::sqrt(dx * dx + dy * dy + dz * dz);
        if (overlap <= 0.0) continue;
        const ContactCoefficients<double> coefficients{
            pairs.stiffness[k], pairs.damping[k], pairs.tangential_stiffness_ratio[k],
            pairs.tangential_damping_ratio[k], pairs.friction[k]};
        const ContactEnergy<double> contact = contact_elastic_energy(
            coefficients, overlap,
            TangentialSpring<double>{pairs.spring_x[k], pairs.spring_y[k], pairs.spring_z[k]});
        sum += 0.5 * (contact.normal + contact.tangential);
      }
      out[q] = sum;
    }
  });

  // Walls: all of it, serially in the given order.
  for (const WallContact& contact : wall_contacts)
    out[contact.particle] += contact.elastic_energy;
}

}  // namespace gouge::breakage
