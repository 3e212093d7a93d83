// The planar walls' contacts with the free grains at the current state, read
// only (Simulation::wall_contacts): what a grain's stress (paper Eq. 3) and its
// potential energy need of the walls, which, unlike pairs, leave no per-contact
// result behind in the force pass.
//
// The wall is body j, a flat, infinitely massive plane (R* = r, m* = m), with the
// coefficients the force pass uses (wall_coefficients_, refreshed at rebuilds) and
// the law itself (detail::wall_law), evaluated with history_time_step = 0 on a copy
// of the spring so that nothing of the state changes.

#include <stdexcept>

#include "gouge/contact_law.hpp"
#include "gouge/simulation.hpp"
#include "wall_input.hpp"

namespace gouge {

void Simulation::wall_contacts(std::vector<WallContact>& contacts) const {
  require_current_store("wall_contacts()");
  if (forces_due_) {
    throw std::logic_error(
        "Simulation::wall_contacts: particles or walls changed since the last force pass; "
        "call compute_forces() first");
  }
  contacts.clear();
  const ParticleStore& p = particles_;
  for (std::size_t q = 0; q < free_count_; ++q) {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      if (q >= wall_coefficients_[w].size()) continue;
      const PlanarWall& wall = walls_[w];
      const Eigen::Vector3d position(p.position_x[q], p.position_y[q], p.position_z[q]);
      // δ as elastic_energy() computes it (observables.cpp): the same contacts,
      // and the same energy bits, as the total it reports.
      const double overlap = p.radius[q] - (wall.normal.dot(position) - wall.offset);
      if (overlap <= 0.0) continue;
      const ContactCoefficients<double>& coefficients = wall_coefficients_[w][q];
      const auto& fields = wall_springs_[w];
      const TangentialSpring<double> stored{p.field(fields[0])[q], p.field(fields[1])[q],
                                            p.field(fields[2])[q]};
      const ContactEnergy<double> energy = contact_elastic_energy(coefficients, overlap, stored);

      // The force exactly as the wall pass evaluates it (wall_pass_impl.hpp):
      // its δ expression and the input and law of wall_input.hpp.
      const double force_overlap =
          p.radius[q] - (wall.normal.x() * p.position_x[q] + wall.normal.y() * p.position_y[q] +
                         wall.normal.z() * p.position_z[q] - wall.offset);
      const double normal[3] = {wall.normal.x(), wall.normal.y(), wall.normal.z()};
      const double velocity[3] = {wall.velocity.x(), wall.velocity.y(), wall.velocity.z()};
      double lever = 0.0;
      const ContactInput<double> in =
          detail::wall_contact_input(normal, velocity, p, q, force_overlap, lever);
      TangentialSpring<double> spring = stored;  // a copy: history is not advanced
      const ContactOutput<double> out =
          detail::wall_law(in, coefficients, spring, 0.0, force_overlap > 0.0);

      WallContact contact;
      contact.particle = q;
      contact.wall = static_cast<int>(w);
      contact.overlap = overlap;
      contact.force = Eigen::Vector3d(out.force_x, out.force_y, out.force_z);
      contact.contact_point =
          position + lever * Eigen::Vector3d(in.normal_x, in.normal_y, in.normal_z);
      contact.elastic_energy = energy.normal + energy.tangential;
      contacts.push_back(contact);
    }
  }
}

}  // namespace gouge
