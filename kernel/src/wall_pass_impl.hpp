#pragma once
// The wall loop written once for a lane type, like the pair loop beside it
// (pair_pass_impl.hpp, whose partner loads and sums it shares). Include only
// from the per-instruction-set translation units.
//
// Each lane is one grain against one wall, evaluated exactly as the scalar
// expressions of wall_input.hpp and wall_law() (the wall is body j, a flat,
// infinitely massive plane, n from the grain to the wall is −(wall normal)),
// so every instruction set gives the bits Simulation::wall_contacts reports.
// Moved here from the gather, where a branchy sweep over every grain per wall
// listed the touching ones and a scalar law followed (measured: about two
// thirds of the gather's time on shear8k).

#include <algorithm>

#include "pair_pass_impl.hpp"
#include "wall_pass.hpp"

namespace gouge::detail {

// Per-particle values of the lanes' grains.
template <class Real>
[[gnu::always_inline]] inline Real gather_lanes(const double* values, const std::int32_t* index) {
  if constexpr (std::is_same_v<Real, double>) {
    return values[*index];
  } else {
    alignas(simd_alignment) double lanes[Real::size];
    for (std::size_t lane = 0; lane < Real::size; ++lane)
      lanes[lane] = values[index[lane]];
    return Real::load_aligned(lanes);
  }
}

// The lanes' indices 0, 1, …, as values.
template <class Real>
[[gnu::always_inline]] inline Real lane_index() {
  alignas(simd_alignment) static constexpr double index[pair_padding] = {0.0, 1.0, 2.0, 3.0,
                                                                         4.0, 5.0, 6.0, 7.0};
  return Lanes<Real>::load(index);
}

// Whether the last pass left no wall force on any grain of the batch (energy
// budget only; padding lanes repeat a real grain).
template <class Real>
[[gnu::always_inline]] inline bool no_last_wall_force(const WallPassWall& wall,
                                                      const std::int32_t* particle) {
  const Real zero(0.0);
  return Lanes<Real>::none((gather_lanes<Real>(wall.last_force_x, particle) != zero) |
                           (gather_lanes<Real>(wall.last_force_y, particle) != zero) |
                           (gather_lanes<Real>(wall.last_force_z, particle) != zero));
}

// Lanes to a value per lane, through the stack.
template <class Real>
struct Unpacked {
  alignas(simd_alignment) double lane[Lanes<Real>::width];
  explicit Unpacked(const Real& value) { Lanes<Real>::store(lane, value); }
  double operator[](std::size_t index) const { return lane[index]; }
};

template <class Real, class Mask>
[[gnu::always_inline]] inline ContactOutput<Real> select_output(const Mask& mask,
                                                                const ContactOutput<Real>& a,
                                                                const ContactOutput<Real>& b) {
  using lane::select;
  return {select(mask, a.force_x, b.force_x),
          select(mask, a.force_y, b.force_y),
          select(mask, a.force_z, b.force_z),
          select(mask, a.torque_x, b.torque_x),
          select(mask, a.torque_y, b.torque_y),
          select(mask, a.torque_z, b.torque_z),
          select(mask, a.normal_force, b.normal_force),
          select(mask, a.normal_damping_power, b.normal_damping_power),
          select(mask, a.tangential_damping_power, b.tangential_damping_power)};
}

template <class Real>
EnergyFlow wall_pass(const PairPassArguments& args, const WallPassWall& wall, std::size_t begin,
                     std::size_t end, std::size_t real_end) {
  ParticleSum* const sums = args.pairs->sums.data();
  using L = Lanes<Real>;
  using lane::all;
  using lane::select;
  const WallCandidates& candidates = *wall.candidates;
  const Real zero(0.0);
  const Real wall_normal_x(wall.normal_x), wall_normal_y(wall.normal_y),
      wall_normal_z(wall.normal_z), offset(wall.offset);
  const Real wall_velocity_x(wall.velocity_x), wall_velocity_y(wall.velocity_y),
      wall_velocity_z(wall.velocity_z);
  const Real normal_x(-wall.normal_x), normal_y(-wall.normal_y), normal_z(-wall.normal_z);
  const Real history_time_step(args.history_time_step);
  const Real time_step(args.time_step);
  const bool accumulate_energy = args.store_history && args.track_energy;
  EnergySums<Real> energy;

  for (std::size_t k = begin; k < end; k += L::width) {
    const std::int32_t* particle = &candidates.particle[k];
    const std::size_t valid = real_end > k ? std::min(L::width, real_end - k) : 0;
    const RecordsByIndex records{args.kinematics, particle};
    const PartnerPositions<Real> grain = L::positions(records);
    // δ = r − (n·x − offset), the expression wall_contacts() reports.
    const Real overlap = grain.radius - (wall_normal_x * grain.x + wall_normal_y * grain.y +
                                         wall_normal_z * grain.z - offset);
    const auto touching = overlap > zero;
    // Nobody in contact: nothing to add, and a frictional wall's springs are
    // forgotten. With energy tracked the law still runs for the force of a
    // contact that has just ended, so the batch is skipped only if none of its
    // grains touched the wall in the last pass either (as for pairs,
    // pair_pass_impl.hpp: the law would add zero everywhere).
    if (L::none(touching) && (!args.track_energy || no_last_wall_force<Real>(wall, particle))) {
      for (std::size_t lane = 0; lane < valid; ++lane) {
        const auto q = static_cast<std::size_t>(particle[lane]);
        if (wall.frictional && args.store_history)
          wall.spring_x[q] = wall.spring_y[q] = wall.spring_z[q] = 0.0;
        if (args.track_energy)  // ±0 stored as +0, as the law would
          wall.last_force_x[q] = wall.last_force_y[q] = wall.last_force_z[q] = 0.0;
      }
      continue;
    }

    const PartnerMotion<Real> motion = L::motion(records);
    // wall_contact_input(): lever r − δ/2, u = v − v_wall + (r' ω) × n.
    const Real lever = grain.radius - Real(0.5) * select(touching, overlap, zero);
    const Real spin_x = lever * motion.spin_x, spin_y = lever * motion.spin_y,
               spin_z = lever * motion.spin_z;
    ContactInput<Real> in;
    in.normal_x = normal_x;
    in.normal_y = normal_y;
    in.normal_z = normal_z;
    in.overlap = overlap;
    in.velocity_x = motion.velocity_x - wall_velocity_x + spin_y * normal_z - spin_z * normal_y;
    in.velocity_y = motion.velocity_y - wall_velocity_y + spin_z * normal_x - spin_x * normal_z;
    in.velocity_z = motion.velocity_z - wall_velocity_z + spin_x * normal_y - spin_y * normal_x;
    const ContactCoefficients<Real> coefficients = load_coefficients<Real>(candidates, k);

    // wall_law(): grains with μ = 0 take the normal-only law and keep a zero
    // spring; the others Hertz–Mindlin with their spring.
    ContactOutput<Real> out = hertz_frictionless(in, coefficients, touching);
    if (wall.frictional) {
      const auto smooth = coefficients.friction == zero;
      TangentialSpring<Real> spring{zero, zero, zero};
      if (!all(smooth)) {
        spring = {gather_lanes<Real>(wall.spring_x, particle),
                  gather_lanes<Real>(wall.spring_y, particle),
                  gather_lanes<Real>(wall.spring_z, particle)};
        out = select_output(smooth, out,
                            hertz_mindlin(in, coefficients, spring, history_time_step, touching));
        spring = {select(smooth, zero, spring.x), select(smooth, zero, spring.y),
                  select(smooth, zero, spring.z)};
      }
      if (args.store_history) {
        const Unpacked<Real> x(spring.x), y(spring.y), z(spring.z);
        for (std::size_t lane = 0; lane < valid; ++lane) {
          const auto q = static_cast<std::size_t>(particle[lane]);
          wall.spring_x[q] = x[lane];
          wall.spring_y[q] = y[lane];
          wall.spring_z[q] = z[lane];
        }
      }
    }

    if (args.track_energy) {
      // As for pairs (pair_pass_impl.hpp): the dissipations, −½ (F_last + F)·u dt,
      // and the work ½ (F_last + F)·v_wall dt a moving wall does on the grain,
      // of the batch's real grains (the padding repeats the last one).
      if (accumulate_energy) {
        const auto real = lane_index<Real>() < Real(static_cast<double>(valid));
        const Real sum_x = gather_lanes<Real>(wall.last_force_x, particle) + out.force_x;
        const Real sum_y = gather_lanes<Real>(wall.last_force_y, particle) + out.force_y;
        const Real sum_z = gather_lanes<Real>(wall.last_force_z, particle) + out.force_z;
        const Real power = sum_x * in.velocity_x + sum_y * in.velocity_y + sum_z * in.velocity_z;
        const Real wall_power =
            sum_x * wall_velocity_x + sum_y * wall_velocity_y + sum_z * wall_velocity_z;
        energy.normal.add(k, begin, select(real, out.normal_damping_power * time_step, zero));
        energy.tangential.add(k, begin,
                              select(real, out.tangential_damping_power * time_step, zero));
        energy.work.subtract(k, begin, select(real, Real(0.5) * power * time_step, zero));
        energy.wall_work.add(k, begin, select(real, Real(0.5) * wall_power * time_step, zero));
      }
      const Unpacked<Real> force_x(out.force_x), force_y(out.force_y), force_z(out.force_z);
      for (std::size_t lane = 0; lane < valid; ++lane) {
        const auto q = static_cast<std::size_t>(particle[lane]);
        wall.last_force_x[q] = force_x[lane];
        wall.last_force_y[q] = force_y[lane];
        wall.last_force_z[q] = force_z[lane];
      }
    }

    // F and r' (n × F_t) onto the grain's own sum, after its pairs.
    const Real columns[6] = {out.force_x,          out.force_y,          out.force_z,
                             lever * out.torque_x, lever * out.torque_y, lever * out.torque_z};
    L::add_to_own_sums(sums, particle, columns, valid);
  }
  return accumulate_energy ? energy.flow() : EnergyFlow{};
}

}  // namespace gouge::detail
