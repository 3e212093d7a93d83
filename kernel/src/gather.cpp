// Each particle's force and torque: its sum (its pairs in pair order, then the
// planar walls, both added by the force pass) plus its cross slots in a fixed
// order; and, for free grains, the second half of velocity Verlet in the same
// sweep, then the next step's first half (kick and drift) into the grain's
// record while its values are in registers (Simulation::grains_ahead_,
// gather_ahead.hpp). The order of every sum is fixed by the blocks, so a
// block's grains give the same bits whether they are gathered inside the force
// pass or after it.

#include <algorithm>

#include "gather_ahead.hpp"
#include "gouge/simulation.hpp"
#include "half_kick.hpp"

namespace gouge {

namespace {

// Particle q's force and torque: its own sum, then its cross slots (pairs of
// other blocks) in slot order (PairList::first_sum).
inline void sum_of(const ParticleSum* sums, const std::uint32_t* cross_begin,
                   const std::uint32_t* cross_sums, std::size_t q, double force[3],
                   double torque[3]) {
  const ParticleSum& own = sums[q];
  double fx = own.force_x, fy = own.force_y, fz = own.force_z;
  double tx = own.torque_x, ty = own.torque_y, tz = own.torque_z;
  for (std::uint32_t m = cross_begin[q]; m < cross_begin[q + 1]; ++m) {
    const ParticleSum& cross = sums[cross_sums[m]];
    fx += cross.force_x;
    fy += cross.force_y;
    fz += cross.force_z;
    tx += cross.torque_x;
    ty += cross.torque_y;
    tz += cross.torque_z;
  }
  force[0] = fx, force[1] = fy, force[2] = fz;
  torque[0] = tx, torque[1] = ty, torque[2] = tz;
}

inline void store_force(double* const force_out[3], double* const torque_out[3], std::size_t q,
                        const double force[3], const double torque[3]) {
  for (int axis = 0; axis < 3; ++axis) {
    force_out[axis][q] = force[axis];
    torque_out[axis][q] = torque[axis];
  }
}

}  // namespace

namespace detail {

double gather_ahead_scalar(const GatherArguments& a, std::size_t begin, std::size_t end,
                           double largest) {
  const double dt = a.time_step;
  const double half_step = 0.5 * dt;
  for (std::size_t q = begin; q < end; ++q) {
    double force[3], torque[3];
    sum_of(a.sums, a.cross_begin, a.cross_sums, q, force, torque);
    // This pass's record: x(t + dt) and the half-step velocities. Once q is
    // gathered no pair reads its record again this pass (q is gathered only
    // once every block that adds to it, so reads it, is done), so the next
    // step's first half can take its place.
    const Kinematics& record = a.records[q];
    const double x = record.position_x, y = record.position_y, z = record.position_z;
    const double radius = record.radius;
    const double inverse_mass = record.inverse_mass, inverse_inertia = record.inverse_inertia;
    const Velocities v = half_kick(record, half_step, force, torque);
    if (a.store_motion) {
      store_force(a.force, a.torque, q, force, torque);
      a.velocity[0][q] = v.vx, a.velocity[1][q] = v.vy, a.velocity[2][q] = v.vz;
      a.spin[0][q] = v.wx, a.spin[1][q] = v.wy, a.spin[2][q] = v.wz;
      a.position[0][q] = x, a.position[1][q] = y, a.position[2][q] = z;
    }
    // The next step's first half, ahead (integrate.cpp does the same from the store).
    const Kinematics next =
        first_half(v, x, y, z, radius, inverse_mass, inverse_inertia, dt, force, torque);
    largest = std::max(largest, squared_move(next.position_x, next.position_y, next.position_z,
                                             a.built[0][q], a.built[1][q], a.built[2][q]));
    store_record(a.records[q], next);
  }
  return largest;
}

}  // namespace detail

detail::GatherArguments Simulation::gather_arguments(bool store_motion) {
  ParticleStore& p = particles_;
  return {pairs_.sums.data(),
          pairs_.cross_begin.data(),
          pairs_.cross_sums.data(),
          {p.force_x.data(), p.force_y.data(), p.force_z.data()},
          {p.torque_x.data(), p.torque_y.data(), p.torque_z.data()},
          {p.velocity_x.data(), p.velocity_y.data(), p.velocity_z.data()},
          {p.angular_velocity_x.data(), p.angular_velocity_y.data(), p.angular_velocity_z.data()},
          {p.position_x.data(), p.position_y.data(), p.position_z.data()},
          {built_x_.data(), built_y_.data(), built_z_.data()},
          kinematics_.data(),
          settings_.time_step,
          store_motion};
}

void Simulation::gather_forces(std::size_t begin, std::size_t end) {
  ParticleStore& p = particles_;
  double* const force[3] = {p.force_x.data(), p.force_y.data(), p.force_z.data()};
  double* const torque[3] = {p.torque_x.data(), p.torque_y.data(), p.torque_z.data()};
  double f[3], t[3];
  for (std::size_t q = begin; q < end; ++q) {
    sum_of(pairs_.sums.data(), pairs_.cross_begin.data(), pairs_.cross_sums.data(), q, f, t);
    store_force(force, torque, q, f, t);
  }
}

}  // namespace gouge
