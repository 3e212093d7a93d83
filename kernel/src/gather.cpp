// Each particle's force and torque: its sum (its pairs in pair order, then the
// planar walls, both added by the force pass) plus its cross slots in a fixed
// order; and the second half of velocity Verlet, in the same sweep.

#include <chrono>

#include "gouge/simulation.hpp"
#include "half_kick.hpp"
#include "thread_arena.hpp"

namespace gouge {

void Simulation::gather_and_finish(bool finish_step) {
  const auto start = std::chrono::steady_clock::now();
  const double half_step = 0.5 * settings_.time_step;
  ParticleStore& p = particles_;
  const ParticleSum* sums = pairs_.sums.data();
  const std::uint32_t* cross_begin = pairs_.cross_begin.data();
  const std::uint32_t* cross_sums = pairs_.cross_sums.data();

  // Particle q's force and torque: its own sum, then its cross slots (pairs
  // of other blocks) in slot order (PairList::first_sum), stored.
  const auto sum_and_store = [&](std::size_t q, double force[3], double torque[3]) {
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
    p.force_x[q] = fx;
    p.force_y[q] = fy;
    p.force_z[q] = fz;
    p.torque_x[q] = tx;
    p.torque_y[q] = ty;
    p.torque_z[q] = tz;
  };

  for_each_slice([&](std::size_t index) {
    const Slice& slice = slices_[index];
    for (std::size_t q = slice.free_begin; q < slice.free_end; ++q) {
      double force[3], torque[3];
      sum_and_store(q, force, torque);
      if (finish_step)
        detail::store_velocities(p, q, detail::half_kick(p, q, half_step, force, torque));
    }
    // Rigid members take only their forces, which their groups sum.
    for (std::size_t q = slice.member_begin; q < slice.member_end; ++q) {
      double force[3], torque[3];
      sum_and_store(q, force, torque);
    }
  });
  times_.gather += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gouge
