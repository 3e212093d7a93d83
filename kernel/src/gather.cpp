// Each particle's force and torque: its sum (its pairs in pair order, then the
// planar walls, both added by the force pass) plus its cross slots in a fixed
// order; and, for free grains, the second half of velocity Verlet in the same
// sweep. The order of every sum is fixed by the blocks, so a block's grains
// give the same bits whether they are gathered inside the force pass or after it.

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

void Simulation::gather_grains(std::size_t begin, std::size_t end, bool finish_step) {
  const double half_step = 0.5 * settings_.time_step;
  ParticleStore& p = particles_;
  const detail::Kinematics* records = kinematics_.data();  // this pass's: half-step velocities
  for (std::size_t q = begin; q < end; ++q) {
    double force[3], torque[3];
    sum_and_store(pairs_, p, q, force, torque);
    if (finish_step)
      detail::store_velocities(p, q, detail::half_kick(records[q], half_step, force, torque));
  }
}

void Simulation::gather_members(std::size_t begin, std::size_t end) {
  // Rigid members take only their forces, which their groups sum.
  for (std::size_t q = begin; q < end; ++q) {
    double force[3], torque[3];
    sum_and_store(pairs_, particles_, q, force, torque);
  }
}

}  // namespace gouge
