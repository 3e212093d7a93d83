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

  // Free grains: v += ½ dt F/m, ω += ½ dt τ/I (into the records), x += dt v, unless the
  // last step's gather did it ahead (grains_ahead_). Rigid members take their group's
  // velocity. The records of the pair pass (kernel/src/kinematics.hpp) are packed
  // while the values are in registers, and the largest squared displacement since
  // the last build found (max is exact, so the result does not depend on the slicing).
  if (kinematics_.size() != p.size()) kinematics_.resize(p.size());
  detail::Kinematics* records = kinematics_.data();
  const auto drift_members = [&](std::size_t begin, std::size_t end, double& largest) {
    for (std::size_t q = begin; q < end; ++q) {
      const Eigen::Vector3d& v = groups_[static_cast<std::size_t>(p.group[q])].velocity;
      const double x = p.position_x[q] + dt * v.x();
      const double y = p.position_y[q] + dt * v.y();
      const double z = p.position_z[q] + dt * v.z();
      const double radius = p.radius[q];
      largest =
          std::max(largest, detail::squared_move(x, y, z, built_x_[q], built_y_[q], built_z_[q]));
      p.velocity_x[q] = v.x();
      p.velocity_y[q] = v.y();
      p.velocity_z[q] = v.z();
      p.position_x[q] = x;
      p.position_y[q] = y;
      p.position_z[q] = z;
      detail::store_record(records[q], {x, y, z, radius, v.x(), v.y(), v.z(), p.inverse_mass[q],
                                        0.0, 0.0, 0.0, p.inverse_inertia[q]});
    }
  };
  // Each slice its own grains (unless the last gather did them ahead and left
  // their largest move in slice_largest_) and its own plate spheres: on one
  // thread, the plate spheres took longer, their data in the other core's cache
  // (shear8k at two threads, medians of 6: 30.6 against 28.9 ns per grain-step).
  // Measured and not kept (2026-12-18): leaving the plate spheres' drift to
  // the force pass's fork, each thread drifting its own before its pairs and
  // this thread the ones other threads' pairs read (the late members), with
  // a bound on their move deciding whether that may wait, so as to save this
  // fork: split probe, two threads, 14.67 -> 14.56 and 15.11 -> 15.15 ns per
  // grain-step (8 and 5 runs alternating). At two threads the drift's record
  // stores are what is dear, not the fork: this fork took 8 µs a step against
  // 3 at one thread, the main thread's drift 6.4 µs of it, 1.1 without the
  // record stores.
  const bool grains_done = grains_ahead_;
  for_each_slice([&](std::size_t index) {
    const Slice& slice = slices_[index];
    double slice_largest = grains_done ? slice_largest_[index] : 0.0;
    const std::size_t grains_end = grains_done ? slice.free_begin : slice.free_end;
    for (std::size_t q = slice.free_begin; q < grains_end; ++q) {
      // Everything is read into locals first: the stores below may alias
      // any double array as far as the compiler knows.
      const double force[3] = {p.force_x[q], p.force_y[q], p.force_z[q]};
      const double torque[3] = {p.torque_x[q], p.torque_y[q], p.torque_z[q]};
      const detail::Kinematics record = detail::first_half(
          detail::stored_velocities(p, q), p.position_x[q], p.position_y[q], p.position_z[q],
          p.radius[q], p.inverse_mass[q], p.inverse_inertia[q], dt, force, torque);
      slice_largest =
          std::max(slice_largest,
                   detail::squared_move(record.position_x, record.position_y, record.position_z,
                                        built_x_[q], built_y_[q], built_z_[q]));
      p.position_x[q] = record.position_x;
      p.position_y[q] = record.position_y;
      p.position_z[q] = record.position_z;
      // The half-step velocities go to the record only (kinematics.hpp).
      detail::store_record(records[q], record);
    }
    drift_members(slice.member_begin, slice.member_end, slice_largest);
    slice_largest_[index] = slice_largest;
  });
  // Ahead, the largest move of the late grains left to the last slice to finish.
  double largest = grains_done ? late_largest_ : 0.0;
  for (double value : slice_largest_)
    largest = std::max(largest, value);
  kinematics_current_ = true;
  const double half_skin = 0.5 * settings_.skin;
  if (largest > half_skin * half_skin) rebuild_due_ = true;
  times_.integrate +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gouge
