// First half of velocity Verlet and the rigid groups' drift; checks whether the
// neighbour list is still valid.

#include <algorithm>
#include <chrono>

#include "gouge/simulation.hpp"
#include "half_kick.hpp"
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

  // Free grains: v += ½ dt F/m, ω += ½ dt τ/I (into the records), x += dt v. Rigid members
  // take their group's velocity. Each slice also packs the pair pass's records
  // (kernel/src/kinematics.hpp) while the values are in registers, and finds its
  // largest squared displacement since the last build (max is exact, so the
  // result does not depend on the slicing).
  if (kinematics_.size() != p.size()) kinematics_.resize(p.size());
  detail::Kinematics* records = kinematics_.data();
  for_each_slice([&](std::size_t index) {
    const Slice& slice = slices_[index];
    double largest = 0.0;
    const auto moved = [&](std::size_t q, double x, double y, double z) {
      const double dx = x - built_x_[q], dy = y - built_y_[q], dz = z - built_z_[q];
      const double squared = dx * dx + dy * dy + dz * dz;
      largest = squared > largest ? squared : largest;
    };
    for (std::size_t q = slice.free_begin; q < slice.free_end; ++q) {
      // Everything is read into locals first: the stores below may alias
      // any double array as far as the compiler knows.
      const double force[3] = {p.force_x[q], p.force_y[q], p.force_z[q]};
      const double torque[3] = {p.torque_x[q], p.torque_y[q], p.torque_z[q]};
      const detail::Velocities kicked = detail::half_kick(p, q, half_step, force, torque);
      const double vx = kicked.vx, vy = kicked.vy, vz = kicked.vz;
      const double x = p.position_x[q] + dt * vx;
      const double y = p.position_y[q] + dt * vy;
      const double z = p.position_z[q] + dt * vz;
      const double radius = p.radius[q];
      moved(q, x, y, z);
      p.position_x[q] = x;
      p.position_y[q] = y;
      p.position_z[q] = z;
      // The half-step velocities go to the record only (kinematics.hpp).
      records[q] = detail::Kinematics{x,         y,         z,         radius,
                                      vx,        vy,        vz,        p.inverse_mass[q],
                                      kicked.wx, kicked.wy, kicked.wz, p.inverse_inertia[q]};
    }
    for (std::size_t q = slice.member_begin; q < slice.member_end; ++q) {
      const Eigen::Vector3d& v = groups_[static_cast<std::size_t>(p.group[q])].velocity;
      const double x = p.position_x[q] + dt * v.x();
      const double y = p.position_y[q] + dt * v.y();
      const double z = p.position_z[q] + dt * v.z();
      const double radius = p.radius[q];
      moved(q, x, y, z);
      p.velocity_x[q] = v.x();
      p.velocity_y[q] = v.y();
      p.velocity_z[q] = v.z();
      p.position_x[q] = x;
      p.position_y[q] = y;
      p.position_z[q] = z;
      records[q] = detail::Kinematics{x,     y,     z,     radius,
                                      v.x(), v.y(), v.z(), p.inverse_mass[q],
                                      0.0,   0.0,   0.0,   p.inverse_inertia[q]};
    }
    slice_largest_[index] = largest;
  });
  double largest = 0.0;
  for (double value : slice_largest_)
    largest = value > largest ? value : largest;
  kinematics_current_ = true;
  const double half_skin = 0.5 * settings_.skin;
  if (largest > half_skin * half_skin) rebuild_due_ = true;
  times_.integrate +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gouge
