// Each particle's force and torque: its sum (its pairs in pair order, then the
// planar walls, both added by the force pass) plus its cross slots in a fixed
// order; and, for free grains, the second half of velocity Verlet in the same
// sweep, then the next step's first half (kick and drift) into the grain's
// record while its values are in registers (Simulation::grains_ahead_). The
// order of every sum is fixed by the blocks, so a block's grains give the same
// bits whether they are gathered inside the force pass or after it.

#include <algorithm>

#include "gouge/simulation.hpp"
#include "half_kick.hpp"

namespace gouge {

namespace {

// Particle q's force and torque: its own sum, then its cross slots (pairs of
// other blocks) in slot order (PairList::first_sum), stored.
inline void sum_and_store(const PairList& pairs, ParticleStore& p, std::size_t q, double force[3],
                          double torque[3]) {
  const ParticleSum* sums = pairs.sums.data();
  const ParticleSum& own = sums[q];
  double fx = own.force_x, fy = own.force_y, fz = own.force_z;
  double tx = own.torque_x, ty = own.torque_y, tz = own.torque_z;
  for (std::uint32_t m = pairs.cross_begin[q]; m < pairs.cross_begin[q + 1]; ++m) {
    const ParticleSum& cross = sums[pairs.cross_sums[m]];
    fx += cross.force_x;
    fy += cross.force_y;
    fz += cross.force_z;
    tx += cross.torque_x;
    ty += cross.torque_y;
    tz += cross.torque_z;
  }
  force[0] = fx, force[1] = fy, force[2] = fz;
  torque[0] = tx, torque[1] = ty, torque[2] = tz;
  p.force_x[q] = fx;
  p.force_y[q] = fy;
  p.force_z[q] = fz;
  p.torque_x[q] = tx;
  p.torque_y[q] = ty;
  p.torque_z[q] = tz;
}

}  // namespace

void Simulation::gather_grains(std::size_t begin, std::size_t end, bool finish_step,
                               double& largest_move) {
  const double dt = settings_.time_step;
  const double half_step = 0.5 * dt;
  ParticleStore& p = particles_;
  // This pass's records: x(t + dt) and the half-step velocities. Once q is gathered
  // no pair reads its record again this pass (it is not late), so the next step's
  // first half can take its place.
  detail::Kinematics* records = kinematics_.data();
  double largest = largest_move;  // a local: the stores below may alias the reference
  for (std::size_t q = begin; q < end; ++q) {
    double force[3], torque[3];
    sum_and_store(pairs_, p, q, force, torque);
    if (!finish_step) continue;
    const detail::Kinematics& record = records[q];
    const double x = record.position_x, y = record.position_y, z = record.position_z;
    const double radius = record.radius;
    const double inverse_mass = record.inverse_mass, inverse_inertia = record.inverse_inertia;
    const detail::Velocities velocities = detail::half_kick(record, half_step, force, torque);
    detail::store_velocities(p, q, velocities);
    p.position_x[q] = x;
    p.position_y[q] = y;
    p.position_z[q] = z;
    // The next step's first half, ahead (integrate.cpp does the same from the store).
    const detail::Kinematics next = detail::first_half(velocities, x, y, z, radius, inverse_mass,
                                                       inverse_inertia, dt, force, torque);
    largest =
        std::max(largest, detail::squared_move(next.position_x, next.position_y, next.position_z,
                                               built_x_[q], built_y_[q], built_z_[q]));
    detail::store_record(records[q], next);
  }
  largest_move = largest;
}

void Simulation::gather_members(std::size_t begin, std::size_t end) {
  // Rigid members take only their forces, which their groups sum.
  for (std::size_t q = begin; q < end; ++q) {
    double force[3], torque[3];
    sum_and_store(pairs_, particles_, q, force, torque);
  }
}

}  // namespace gouge
