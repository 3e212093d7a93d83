// First half of velocity Verlet and the rigid groups' drift; checks whether the
// neighbour list is still valid.

#include <chrono>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "gouge/simulation.hpp"
#include "kinematics.hpp"
#include "thread_arena.hpp"

namespace gouge {

void Simulation::integrate_first_half() {
  const auto start = std::chrono::steady_clock::now();
  const double dt = settings_.time_step;
  const double half_step = 0.5 * dt;
  ParticleStore& p = particles_;

  // Rigid groups: v += ½ dt (F_contact + F_external)/M on the free axes; drift.
  for (auto& group : groups_) {
    if (group.motion == RigidGroup::Motion::force_driven) {
      const Eigen::Vector3d acceleration =
          (group.contact_force + group.external_force) / group.mass;
      for (int axis = 0; axis < 3; ++axis)
        if (group.free_axes[static_cast<std::size_t>(axis)])
          group.velocity[axis] += half_step * acceleration[axis];
    }
    group.displacement += dt * group.velocity;
  }

  // Free grains: v += ½ dt F/m, ω += ½ dt τ/I, x += dt v. Rigid members
  // take their group's velocity. Both loops return the largest squared
  // displacement since the last build (max is exact, so the reduction is the
  // same for any split of the work).
  const auto largest_of = [](double a, double b) { return a > b ? a : b; };
  double largest = 0.0;
  // The pair pass's packed records are written here too, while the values are
  // in registers (kernel/src/kinematics.hpp).
  if (kinematics_.size() != p.size()) kinematics_.resize(p.size());
  detail::Kinematics* records = kinematics_.data();
  run_in_arena([&] {
    const double free_largest = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, free_count_, 2048), 0.0,
        [&](const tbb::blocked_range<std::size_t>& range, double running) {
          for (std::size_t q = range.begin(); q < range.end(); ++q) {
            const double inverse_mass = p.inverse_mass[q], inverse_inertia = p.inverse_inertia[q];
            p.velocity_x[q] += half_step * p.force_x[q] * inverse_mass;
            p.velocity_y[q] += half_step * p.force_y[q] * inverse_mass;
            p.velocity_z[q] += half_step * p.force_z[q] * inverse_mass;
            p.angular_velocity_x[q] += half_step * p.torque_x[q] * inverse_inertia;
            p.angular_velocity_y[q] += half_step * p.torque_y[q] * inverse_inertia;
            p.angular_velocity_z[q] += half_step * p.torque_z[q] * inverse_inertia;
            p.position_x[q] += dt * p.velocity_x[q];
            p.position_y[q] += dt * p.velocity_y[q];
            p.position_z[q] += dt * p.velocity_z[q];
            records[q] = detail::Kinematics{p.position_x[q],         p.position_y[q],
                                            p.position_z[q],         p.radius[q],
                                            p.velocity_x[q],         p.velocity_y[q],
                                            p.velocity_z[q],         0.0,
                                            p.angular_velocity_x[q], p.angular_velocity_y[q],
                                            p.angular_velocity_z[q], 0.0};
            const double dx = p.position_x[q] - built_x_[q], dy = p.position_y[q] - built_y_[q],
                         dz = p.position_z[q] - built_z_[q];
            running = largest_of(running, dx * dx + dy * dy + dz * dz);
          }
          return running;
        },
        largest_of);
    largest = free_largest;
  });
  for (std::size_t q = free_count_; q < p.size(); ++q) {
    const Eigen::Vector3d& v = groups_[static_cast<std::size_t>(p.group[q])].velocity;
    p.velocity_x[q] = v.x();
    p.velocity_y[q] = v.y();
    p.velocity_z[q] = v.z();
    p.position_x[q] += dt * v.x();
    p.position_y[q] += dt * v.y();
    p.position_z[q] += dt * v.z();
    records[q] = detail::Kinematics{p.position_x[q],
                                    p.position_y[q],
                                    p.position_z[q],
                                    p.radius[q],
                                    v.x(),
                                    v.y(),
                                    v.z(),
                                    0.0,
                                    0.0,
                                    0.0,
                                    0.0,
                                    0.0};
    const double dx = p.position_x[q] - built_x_[q], dy = p.position_y[q] - built_y_[q],
                 dz = p.position_z[q] - built_z_[q];
    largest = largest_of(largest, dx * dx + dy * dy + dz * dz);
  }
  kinematics_current_ = true;
  const double half_skin = 0.5 * settings_.skin;
  if (largest > half_skin * half_skin) rebuild_due_ = true;
  times_.integrate +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gouge
