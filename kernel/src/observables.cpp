// Read-only observables of the kernel state. Sums run serially in index order,
// so they are the same for any thread count.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "gouge/simulation.hpp"
#include "neighbour.hpp"

namespace gouge {

double Simulation::kinetic_energy() const {
  require_current_store("kinetic_energy()");
  const ParticleStore& p = particles_;
  double energy = 0.0;
  for (std::size_t q = 0; q < p.size(); ++q) {
    if (p.group[q] >= 0) continue;
    const double v2 = p.velocity_x[q] * p.velocity_x[q] + p.velocity_y[q] * p.velocity_y[q] +
                      p.velocity_z[q] * p.velocity_z[q];
    const double w2 = p.angular_velocity_x[q] * p.angular_velocity_x[q] +
                      p.angular_velocity_y[q] * p.angular_velocity_y[q] +
                      p.angular_velocity_z[q] * p.angular_velocity_z[q];
    energy += 0.5 * v2 / p.inverse_mass[q] + 0.5 * w2 / p.inverse_inertia[q];  // ½ m v² + ½ I ω²
  }
  return energy;
}

Eigen::Vector3d Simulation::momentum() const {
  require_current_store("momentum()");
  const ParticleStore& p = particles_;
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (std::size_t q = 0; q < p.size(); ++q) {
    if (p.group[q] >= 0) continue;
    total += Eigen::Vector3d(p.velocity_x[q], p.velocity_y[q], p.velocity_z[q]) / p.inverse_mass[q];
  }
  return total;
}

double Simulation::pair_overlap(std::size_t k) const {
  require_current_store("pair_overlap()");
  return overlap_of(k);
}

double Simulation::overlap_of(std::size_t k) const {
  return pairs_.radius_sum[k] - std::sqrt(detail::pair_distance_squared(pairs_, particles_, k));
}

std::span<const PairResult> Simulation::pair_results(const char* reader) const {
  if (!pair_results_current_) {
    throw std::logic_error(std::string(reader) +
                           ": the pair results are not those of the last force pass; call "
                           "run(), step() without PairResults::skip, or compute_forces() "
                           "(after a step that kept its results) first");
  }
  return {pairs_.results.data(), pairs_.count};
}

ContactEnergy<double> Simulation::stored_energy() const {
  require_current_store("elastic_energy()");
  const ParticleStore& p = particles_;
  ContactEnergy<double> total{0.0, 0.0};
  const auto add = [&](const ContactEnergy<double>& energy) {
    total.normal += energy.normal;
    total.tangential += energy.tangential;
  };
  for (std::size_t k = 0; k < pairs_.count; ++k) {
    const double overlap = overlap_of(k);
    if (overlap <= 0.0) continue;
    const ContactCoefficients<double> c{pairs_.stiffness[k], pairs_.damping[k],
                                        pairs_.tangential_stiffness_ratio[k],
                                        pairs_.tangential_damping_ratio[k], pairs_.friction[k]};
    add(contact_elastic_energy(
        c, overlap,
        TangentialSpring<double>{pairs_.spring_x[k], pairs_.spring_y[k], pairs_.spring_z[k]}));
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const PlanarWall& wall = walls_[w];
    for (std::size_t q = 0; q < free_count_ && q < wall_coefficients_[w].size(); ++q) {
      const Eigen::Vector3d position(p.position_x[q], p.position_y[q], p.position_z[q]);
      const double overlap = p.radius[q] - (wall.normal.dot(position) - wall.offset);
      if (overlap <= 0.0) continue;
      const auto& fields = wall_springs_[w];
      add(contact_elastic_energy(
          wall_coefficients_[w][q], overlap,
          TangentialSpring<double>{p.field(fields[0])[q], p.field(fields[1])[q],
                                   p.field(fields[2])[q]}));
    }
  }
  return total;
}

double Simulation::elastic_energy() const {
  const ContactEnergy<double> stored = stored_energy();
  return stored.normal + stored.tangential;
}

std::int64_t Simulation::contact_count() const {
  require_current_store("contact_count()");
  std::int64_t contacts = 0;
  for (std::size_t k = 0; k < pairs_.count; ++k)
    contacts += overlap_of(k) > 0.0 ? 1 : 0;
  return contacts;
}

EnergyBudget Simulation::energy_budget() const {
  require_current_store("energy_budget()");
  EnergyBudget budget;
  const ContactEnergy<double> stored = stored_energy();
  budget.kinetic = kinetic_energy();
  budget.elastic = stored.normal + stored.tangential;
  if (!settings_.track_energy) return budget;
  // The contacts took `work` from the motion in all; what they do not hold
  // now (beyond what they held at the start) they dissipated. Damping is
  // counted directly; friction is the rest, so the budget closes by
  // construction and its only error is velocity Verlet's own.
  double work = energy_totals_.work;
  budget.normal_damping = energy_totals_.normal;
  budget.tangential_damping = energy_totals_.tangential;
  for (std::size_t k = 0; k < pairs_.count; ++k) {
    budget.normal_damping += pairs_.dissipated_normal[k];
    budget.tangential_damping += pairs_.dissipated_tangential[k];
    work += pairs_.contact_work[k];
  }
  const ParticleStore& p = particles_;
  budget.boundary_work = energy_totals_.wall_work;
  for (std::size_t q = 0; q < p.size(); ++q) {
    budget.normal_damping += p.field(wall_energy_fields_[0])[q];
    budget.tangential_damping += p.field(wall_energy_fields_[1])[q];
    work += p.field(wall_energy_fields_[2])[q];
    budget.boundary_work += p.field(wall_energy_fields_[3])[q];
  }
  for (const RigidGroup& group : groups_)
    budget.boundary_work += group.work;
  const double stored_since_start = budget.elastic - initial_elastic_energy_;
  budget.friction = work - stored_since_start - budget.normal_damping - budget.tangential_damping;
  return budget;
}

}  // namespace gouge
