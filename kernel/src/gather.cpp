// Each particle's force and torque: its pair sum (written by the pair pass)
// plus its cross slots in a fixed order, then the planar walls; and the second
// half of velocity Verlet.

#include <chrono>

#include <array>
#include <utility>

#include "gouge/simulation.hpp"
#include "half_kick.hpp"
#include "thread_arena.hpp"
#include "wall_input.hpp"

namespace gouge {

namespace {

// What the gather needs of one wall, copied out of the Simulation so that the
// compiler sees no aliasing between the wall's data and the particle arrays.
struct WallView {
  double normal_x, normal_y, normal_z, offset;  // plane n·x = offset, n into the domain
  double velocity_x, velocity_y, velocity_z;    // m/s
  double* spring_x;                             // ξ of each particle against this wall, m
  double* spring_y;
  double* spring_z;
  double* last_force_x;  // with energy tracked: the wall's last force on each particle, N
  double* last_force_y;
  double* last_force_z;
  const ContactCoefficients<double>* coefficients;  // per free particle
  bool frictional;                                  // whether any spring can be non-zero
};

// Per-particle energy accumulators shared by all walls (J), when tracked.
struct WallEnergy {
  double* normal;        // dissipated by normal damping
  double* tangential;    // by tangential damping
  double* contact_work;  // taken from the motion by the wall's contact force
  double* work;          // done on the particle by moving walls
  bool tracked;
  double time_step;  // s
};

// The wall as body j: a flat, infinitely massive plane moving with its velocity.
// Called for a particle that overlaps the wall (δ > 0), or, with energy
// tracked, that has just left it. Adds the force and torque.
// Inline again now that it runs in its own loop over the listed grains (when
// it sat in the loop over all grains, inlining spilled that loop's accumulators:
// gather 30 → 39 ns per grain-step); measured in one run, shear8k gather 14.4 →
// 12.0 ns per grain-step at one thread, 8.9 → 7.8 at two, same bits.
inline void wall_contact(const WallView& wall, const ParticleStore& p, std::size_t q,
                         double overlap, double history_time_step, bool store_history,
                         const WallEnergy& energy, double force[3], double torque[3]) {
  const double normal[3] = {wall.normal_x, wall.normal_y, wall.normal_z};
  const double velocity[3] = {wall.velocity_x, wall.velocity_y, wall.velocity_z};
  double lever = 0.0;
  const ContactInput<double> in =
      detail::wall_contact_input(normal, velocity, p, q, overlap, lever);
  // A frictionless wall's springs stay zero: they are neither read nor written
  // (measured: the loads of these rarely touched arrays were most of the cost
  // of a wall contact).
  TangentialSpring<double> spring{0.0, 0.0, 0.0};
  if (wall.frictional) spring = {wall.spring_x[q], wall.spring_y[q], wall.spring_z[q]};
  const ContactOutput<double> out =
      detail::wall_law(in, wall.coefficients[q], spring, history_time_step, overlap > 0.0);
  if (store_history && wall.frictional) {
    wall.spring_x[q] = spring.x;
    wall.spring_y[q] = spring.y;
    wall.spring_z[q] = spring.z;
  }
  if (energy.tracked) {
    if (store_history) {
      const double dt = energy.time_step;
      energy.normal[q] += out.normal_damping_power * dt;
      energy.tangential[q] += out.tangential_damping_power * dt;
      // −½ (F_last + F) · u dt, as for pairs (pair_pass_impl.hpp).
      energy.contact_work[q] -= 0.5 *
                                ((wall.last_force_x[q] + out.force_x) * in.velocity_x +
                                 (wall.last_force_y[q] + out.force_y) * in.velocity_y +
                                 (wall.last_force_z[q] + out.force_z) * in.velocity_z) *
                                dt;
      // A moving wall does F·v_wall on the particle.
      energy.work[q] += 0.5 *
                        ((wall.last_force_x[q] + out.force_x) * wall.velocity_x +
                         (wall.last_force_y[q] + out.force_y) * wall.velocity_y +
                         (wall.last_force_z[q] + out.force_z) * wall.velocity_z) *
                        dt;
    }
    wall.last_force_x[q] = out.force_x;
    wall.last_force_y[q] = out.force_y;
    wall.last_force_z[q] = out.force_z;
  }
  force[0] += out.force_x;
  force[1] += out.force_y;
  force[2] += out.force_z;
  torque[0] += lever * out.torque_x;
  torque[1] += lever * out.torque_y;
  torque[2] += lever * out.torque_z;
}

}  // namespace

void Simulation::gather_and_finish(bool finish_step) {
  const auto start = std::chrono::steady_clock::now();
  const double history_time_step = finish_step ? settings_.time_step : 0.0;
  const double half_step = 0.5 * settings_.time_step;
  ParticleStore& p = particles_;

  const WallEnergy wall_energy{p.field(wall_energy_fields_[0]).data(),
                               p.field(wall_energy_fields_[1]).data(),
                               p.field(wall_energy_fields_[2]).data(),
                               p.field(wall_energy_fields_[3]).data(),
                               settings_.track_energy,
                               settings_.time_step};
  std::array<WallView, max_walls> walls{};
  const std::size_t wall_count = walls_.size();
  for (std::size_t w = 0; w < wall_count; ++w) {
    const PlanarWall& wall = walls_[w];
    const auto& fields = wall_springs_[w];
    const auto& last = wall_last_forces_[w];
    walls[w] = WallView{wall.normal.x(),           wall.normal.y(),
                        wall.normal.z(),           wall.offset,
                        wall.velocity.x(),         wall.velocity.y(),
                        wall.velocity.z(),         p.field(fields[0]).data(),
                        p.field(fields[1]).data(), p.field(fields[2]).data(),
                        p.field(last[0]).data(),   p.field(last[1]).data(),
                        p.field(last[2]).data(),   wall_coefficients_[w].data(),
                        wall_frictional_[w]};
  }

  // Particle q's pair forces and torques: its own sum, then its cross slots
  // (pairs of other blocks), in a fixed order (PairList::first_sum).
  const ParticleSum* sums = pairs_.sums.data();
  const std::uint32_t* cross_begin = pairs_.cross_begin.data();
  const std::uint32_t* cross_sums = pairs_.cross_sums.data();
  const auto sum_pairs = [&](std::size_t q, double force[3], double torque[3]) {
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
  };
  const auto store = [&](std::size_t q, const double force[3], const double torque[3]) {
    p.force_x[q] = force[0];
    p.force_y[q] = force[1];
    p.force_z[q] = force[2];
    p.torque_x[q] = torque[0];
    p.torque_y[q] = torque[1];
    p.torque_z[q] = torque[2];
  };

  // Per slice, in three sweeps: the pair sums of every particle; each wall's
  // contacts (the grains it touches are listed first without a branch, so the
  // sweep over all grains has no unpredictable jump, then only they are
  // visited); the second half kick. Each grain's force is its pairs, then
  // wall 0, wall 1, …, whatever the slicing.
  for_each_slice([&](std::size_t index) {
    const Slice& slice = slices_[index];
    // Rigid members take only their pair forces, which their groups sum.
    for (const auto& [begin, end] : {std::pair{slice.free_begin, slice.free_end},
                                     std::pair{slice.member_begin, slice.member_end}}) {
      for (std::size_t q = begin; q < end; ++q) {
        double force[3], torque[3];
        sum_pairs(q, force, torque);
        store(q, force, torque);
      }
    }
    std::uint32_t* listed = slice_wall_lists_[index].data();
    for (std::size_t w = 0; w < wall_count; ++w) {
      const WallView& wall = walls[w];
      const auto overlap_of = [&](std::size_t q) {
        return p.radius[q] - (wall.normal_x * p.position_x[q] + wall.normal_y * p.position_y[q] +
                              wall.normal_z * p.position_z[q] - wall.offset);
      };
      std::size_t count = 0;
      for (std::size_t q = slice.free_begin; q < slice.free_end; ++q) {
        const bool just_left =
            wall_energy.tracked && (wall.last_force_x[q] != 0.0 || wall.last_force_y[q] != 0.0 ||
                                    wall.last_force_z[q] != 0.0);
        const bool contact = overlap_of(q) > 0.0 || just_left;
        listed[count] = static_cast<std::uint32_t>(q);
        count += contact ? 1 : 0;
        if (finish_step && wall.frictional && !contact) {
          // Apart: the wall's spring is forgotten.
          wall.spring_x[q] = wall.spring_y[q] = wall.spring_z[q] = 0.0;
        }
      }
      for (std::size_t c = 0; c < count; ++c) {
        const std::size_t q = listed[c];
        double force[3] = {p.force_x[q], p.force_y[q], p.force_z[q]};
        double torque[3] = {p.torque_x[q], p.torque_y[q], p.torque_z[q]};
        wall_contact(wall, p, q, overlap_of(q), history_time_step, finish_step, wall_energy, force,
                     torque);
        store(q, force, torque);
      }
    }
    if (!finish_step) return;
    for (std::size_t q = slice.free_begin; q < slice.free_end; ++q) {
      const double force[3] = {p.force_x[q], p.force_y[q], p.force_z[q]};
      const double torque[3] = {p.torque_x[q], p.torque_y[q], p.torque_z[q]};
      detail::store_velocities(p, q, detail::half_kick(p, q, half_step, force, torque));
    }
  });
  times_.gather += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gouge
