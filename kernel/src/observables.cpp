// Read-only observables of the kernel state. Sums run serially in index order,
// so they are the same for any thread count.

#include <cmath>
#include <limits>

#include "gouge/simulation.hpp"

namespace gouge {

double Simulation::kinetic_energy() const {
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
  const ParticleStore& p = particles_;
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (std::size_t q = 0; q < p.size(); ++q) {
    if (p.group[q] >= 0) continue;
    total += Eigen::Vector3d(p.velocity_x[q], p.velocity_y[q], p.velocity_z[q]) / p.inverse_mass[q];
  }
  return total;
}

namespace {
// δ of pair k at the current positions.
double pair_overlap(const PairList& pairs, const ParticleStore& p, std::size_t k) {
  const auto i = static_cast<std::size_t>(pairs.first[k]),
             j = static_cast<std::size_t>(pairs.second[k]);
  const double dx = p.position_x[j] - p.position_x[i] + pairs.shift_x[k];
  const double dy = p.position_y[j] - p.position_y[i], dz = p.position_z[j] - p.position_z[i];
  return pairs.radius_sum[k] - std::sqrt(dx * dx + dy * dy + dz * dz);
}
}  // namespace

double Simulation::elastic_energy() const {
  const ParticleStore& p = particles_;
  double energy = 0.0;
  for (std::size_t k = 0; k < pairs_.count; ++k) {
    const double overlap = pair_overlap(pairs_, p, k);
    if (overlap <= 0.0) continue;
    const ContactCoefficients<double> c{pairs_.stiffness[k], pairs_.damping[k],
                                        pairs_.tangential_stiffness_ratio[k],
                                        pairs_.tangential_damping_ratio[k], pairs_.friction[k]};
    energy += contact_elastic_energy(
        c, overlap,
        TangentialSpring<double>{pairs_.spring_x[k], pairs_.spring_y[k], pairs_.spring_z[k]});
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const PlanarWall& wall = walls_[w];
    for (std::size_t q = 0; q < free_count_ && q < wall_coefficients_[w].size(); ++q) {
      const Eigen::Vector3d position(p.position_x[q], p.position_y[q], p.position_z[q]);
      const double overlap = p.radius[q] - (wall.normal.dot(position) - wall.offset);
      if (overlap <= 0.0) continue;
      const auto& fields = wall_springs_[w];
      energy += contact_elastic_energy(
          wall_coefficients_[w][q], overlap,
          TangentialSpring<double>{p.field(fields[0])[q], p.field(fields[1])[q],
                                   p.field(fields[2])[q]});
    }
  }
  return energy;
}

std::int64_t Simulation::contact_count() const {
  std::int64_t contacts = 0;
  for (std::size_t k = 0; k < pairs_.count; ++k)
    contacts += pair_overlap(pairs_, particles_, k) > 0.0 ? 1 : 0;
  return contacts;
}

}  // namespace gouge
