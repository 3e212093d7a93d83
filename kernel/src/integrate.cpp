// First half of velocity Verlet and the rigid groups' drift; checks whether the
// neighbour list is still valid.

#include <chrono>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "gouge/simulation.hpp"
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
      const Eigen::Vector3d acceleration = (group.contact_force + group.external_force) / group.mass;
      for (int axis = 0; axis < 3; ++axis)
        if (group.free_axes[static_cast<std::size_t>(axis)]) group.velocity[axis] += half_step * acceleration[axis];
    }
    group.displacement += dt * group.velocity;
  }

  // The largest squared displacement since the last build (max is exact, so
  // the reduction is the same for any split of the work).
  const auto moved_squared = [&](std::size_t q) {
    const double dx = p.position_x[q] - built_x_[q], dy = p.position_y[q] - built_y_[q], dz = p.position_z[q] - built_z_[q];
    return dx * dx + dy * dy + dz * dz;
  };
  double largest = 0.0;
  run_in_arena([&] {
    largest = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, p.size(), 1024), 0.0,
        [&](const tbb::blocked_range<std::size_t>& range, double running) {
          for (std::size_t q = range.begin(); q < range.end(); ++q) {
            if (q < free_count_) {
              p.velocity_x[q] += half_step * p.force_x[q] * p.inverse_mass[q];
              p.velocity_y[q] += half_step * p.force_y[q] * p.inverse_mass[q];
              p.velocity_z[q] += half_step * p.force_z[q] * p.inverse_mass[q];
              p.angular_velocity_x[q] += half_step * p.torque_x[q] * p.inverse_inertia[q];
              p.angular_velocity_y[q] += half_step * p.torque_y[q] * p.inverse_inertia[q];
              p.angular_velocity_z[q] += half_step * p.torque_z[q] * p.inverse_inertia[q];
            } else {
              const Eigen::Vector3d& v = groups_[static_cast<std::size_t>(p.group[q])].velocity;
              p.velocity_x[q] = v.x();
              p.velocity_y[q] = v.y();
              p.velocity_z[q] = v.z();
            }
            p.position_x[q] += dt * p.velocity_x[q];
            p.position_y[q] += dt * p.velocity_y[q];
            p.position_z[q] += dt * p.velocity_z[q];
            const double moved = moved_squared(q);
            running = moved > running ? moved : running;
          }
          return running;
        },
        [](double a, double b) { return a > b ? a : b; });
  });
  const double half_skin = 0.5 * settings_.skin;
  if (largest > half_skin * half_skin) rebuild_due_ = true;
  times_.integrate += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gouge
