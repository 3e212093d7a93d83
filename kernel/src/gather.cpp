// Per-particle sums of the pair results in a fixed order, the planar walls,
// and the second half of velocity Verlet.

#include <chrono>

#include <array>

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
// Not inlined: it is rare, and inlined it crowds the gather loop's registers
// (measured: the accumulators spilled to the stack, gather 30 → 39 ns per grain-step).
[[gnu::noinline]] void wall_contact(const WallView& wall, const ParticleStore& p, std::size_t q,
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
  const std::uint32_t* gather_begin = pairs_.gather_begin.data();
  const std::uint32_t* gather_entries = pairs_.gather_entries.data();
  const PairResult* results = pairs_.results.data();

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

  // Sum of particle q's pair results (force and torque) in its fixed entry order.
  // As i: +force, torque r_i' (n × F_t); as j: −force, torque r_j' (n × F_t),
  // the same sense (DESIGN §2). x + (−1)·F is x − F exactly.
  const auto sum_pairs = [&](std::size_t q, double force[3], double torque[3]) {
    const double radius = p.radius[q];
    // Scalar accumulators (registers); the walls take arrays.
    double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
    for (std::uint32_t m = gather_begin[q]; m < gather_begin[q + 1]; ++m) {
      const std::uint32_t entry = gather_entries[m];
      const PairResult& r = results[entry >> 1];
      // Arithmetic, not a branch: the role is unpredictable.
      const double sign = 1.0 - 2.0 * static_cast<double>(entry & 1u);
      const double lever = radius - r.half_overlap;
      fx += sign * r.force_x;
      fy += sign * r.force_y;
      fz += sign * r.force_z;
      tx += lever * r.torque_x;
      ty += lever * r.torque_y;
      tz += lever * r.torque_z;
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

  // A free grain: its pairs, its walls, and in a step the second half kick.
  const auto gather_free = [&](std::size_t q) {
    // The walls' overlaps first, so that the coefficients of a wall contact
    // (an array touched only at the walls, so rarely in cache) are fetched
    // while the pairs are summed.
    const double radius = p.radius[q];
    std::array<double, max_walls> overlaps;
    for (std::size_t w = 0; w < wall_count; ++w) {
      const WallView& wall = walls[w];
      overlaps[w] = radius - (wall.normal_x * p.position_x[q] + wall.normal_y * p.position_y[q] +
                              wall.normal_z * p.position_z[q] - wall.offset);
      if (overlaps[w] > 0.0) __builtin_prefetch(&wall.coefficients[q]);
    }
    double force[3], torque[3];
    sum_pairs(q, force, torque);
    for (std::size_t w = 0; w < wall_count; ++w) {
      const WallView& wall = walls[w];
      const double overlap = overlaps[w];
      const bool just_left =
          wall_energy.tracked && (wall.last_force_x[q] != 0.0 || wall.last_force_y[q] != 0.0 ||
                                  wall.last_force_z[q] != 0.0);
      if (overlap > 0.0 || just_left) {
        wall_contact(wall, p, q, overlap, history_time_step, finish_step, wall_energy, force,
                     torque);
      } else if (finish_step && wall.frictional) {
        // Apart: the wall's spring is forgotten.
        wall.spring_x[q] = wall.spring_y[q] = wall.spring_z[q] = 0.0;
      }
    }
    if (finish_step)
      detail::store_velocities(p, q, detail::half_kick(p, q, half_step, force, torque));
    store(q, force, torque);
  };

  for_each_slice([&](std::size_t index) {
    const Slice& slice = slices_[index];
    for (std::size_t q = slice.free_begin; q < slice.free_end; ++q)
      gather_free(q);
    // Rigid members: only their pair forces, which their groups sum.
    for (std::size_t q = slice.member_begin; q < slice.member_end; ++q) {
      double force[3], torque[3];
      sum_pairs(q, force, torque);
      store(q, force, torque);
    }
  });
  times_.gather += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gouge
