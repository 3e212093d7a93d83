#pragma once
// The pair loop written once for a lane type: double (the scalar reference) or
// an xsimd batch (SSE4.2, AVX2, AVX-512). Include only from the per-instruction-
// set translation units.

#include <cstdint>

#include "gouge/contact_law.hpp"
#include "pair_pass.hpp"

#if defined(GOUGE_PAIR_PASS_SIMD)
#include <xsimd/xsimd.hpp>
#endif

namespace gouge::detail {

template <class Real>
struct Lanes;

template <>
struct Lanes<double> {
  using Index = std::int64_t;
  static constexpr std::size_t width = 1;
  static double load(const double* p) { return *p; }
  static Index load_index(const std::int64_t* p) { return *p; }
  static double gather(const double* base, Index index) { return base[index]; }
  static void store(double* p, double value) { *p = value; }
  static bool none(bool mask) { return !mask; }
};

#if defined(GOUGE_PAIR_PASS_SIMD)
template <class Arch>
struct Lanes<xsimd::batch<double, Arch>> {
  using Real = xsimd::batch<double, Arch>;
  using Index = xsimd::batch<std::int64_t, Arch>;
  static constexpr std::size_t width = Real::size;
  static Real load(const double* p) { return Real::load_aligned(p); }
  static Index load_index(const std::int64_t* p) { return Index::load_aligned(p); }
  static Real gather(const double* base, const Index& index) { return Real::gather(base, index); }
  static void store(double* p, const Real& value) { value.store_aligned(p); }
  static bool none(const xsimd::batch_bool<double, Arch>& mask) { return xsimd::none(mask); }
};
#endif

template <class Real>
void pair_pass(const PairPassArguments& args, std::size_t begin, std::size_t end) {
  using L = Lanes<Real>;
  using lane::max;
  using lane::select;
  using lane::sqrt;
  PairList& pairs = *args.pairs;
  const ParticleStore& particles = *args.particles;
  const double* position_x = particles.position_x.data();
  const double* position_y = particles.position_y.data();
  const double* position_z = particles.position_z.data();
  const Real history_time_step(args.history_time_step);
  const Real zero(0.0);

  for (std::size_t k = begin; k < end; k += L::width) {
    const auto i = L::load_index(&pairs.first[k]);
    const auto j = L::load_index(&pairs.second[k]);
    // Separation x_j − x_i under the pair's periodic image.
    const Real dx = L::gather(position_x, j) - L::gather(position_x, i) + L::load(&pairs.shift_x[k]);
    const Real dy = L::gather(position_y, j) - L::gather(position_y, i);
    const Real dz = L::gather(position_z, j) - L::gather(position_z, i);
    const Real distance_squared = dx * dx + dy * dy + dz * dz;
    const Real radius_sum = L::load(&pairs.radius_sum[k]);
    const auto touching = distance_squared < radius_sum * radius_sum;

    if (L::none(touching)) {  // the common case for a batch of pairs within the skin only
      for (double* out : {&pairs.force_x[k], &pairs.force_y[k], &pairs.force_z[k], &pairs.torque_x[k],
                          &pairs.torque_y[k], &pairs.torque_z[k], &pairs.half_overlap[k]}) {
        L::store(out, zero);
      }
      if (args.store_history) {
        L::store(&pairs.spring_x[k], zero);
        L::store(&pairs.spring_y[k], zero);
        L::store(&pairs.spring_z[k], zero);
      }
      continue;
    }

    const Real distance = sqrt(max(distance_squared, Real(1e-300)));
    const Real inverse_distance = Real(1.0) / distance;
    ContactInput<Real> in;
    in.normal_x = dx * inverse_distance;
    in.normal_y = dy * inverse_distance;
    in.normal_z = dz * inverse_distance;
    in.overlap = radius_sum - distance;
    const Real half_overlap = select(touching, Real(0.5) * in.overlap, zero);

    // u = v_i − v_j + (r_i' ω_i + r_j' ω_j) × n, with lever arms r' = r − δ/2.
    const Real lever_i = L::gather(particles.radius.data(), i) - half_overlap;
    const Real lever_j = L::gather(particles.radius.data(), j) - half_overlap;
    const Real spin_x = lever_i * L::gather(particles.angular_velocity_x.data(), i) +
                        lever_j * L::gather(particles.angular_velocity_x.data(), j);
    const Real spin_y = lever_i * L::gather(particles.angular_velocity_y.data(), i) +
                        lever_j * L::gather(particles.angular_velocity_y.data(), j);
    const Real spin_z = lever_i * L::gather(particles.angular_velocity_z.data(), i) +
                        lever_j * L::gather(particles.angular_velocity_z.data(), j);
    in.velocity_x = L::gather(particles.velocity_x.data(), i) - L::gather(particles.velocity_x.data(), j) +
                    spin_y * in.normal_z - spin_z * in.normal_y;
    in.velocity_y = L::gather(particles.velocity_y.data(), i) - L::gather(particles.velocity_y.data(), j) +
                    spin_z * in.normal_x - spin_x * in.normal_z;
    in.velocity_z = L::gather(particles.velocity_z.data(), i) - L::gather(particles.velocity_z.data(), j) +
                    spin_x * in.normal_y - spin_y * in.normal_x;

    ContactCoefficients<Real> coefficients;
    coefficients.stiffness = L::load(&pairs.stiffness[k]);
    coefficients.damping = L::load(&pairs.damping[k]);
    coefficients.tangential_stiffness_ratio = L::load(&pairs.tangential_stiffness_ratio[k]);
    coefficients.tangential_damping_ratio = L::load(&pairs.tangential_damping_ratio[k]);
    coefficients.friction = L::load(&pairs.friction[k]);
    TangentialSpring<Real> spring{L::load(&pairs.spring_x[k]), L::load(&pairs.spring_y[k]),
                                  L::load(&pairs.spring_z[k])};

    const ContactOutput<Real> out = hertz_mindlin(in, coefficients, spring, history_time_step, touching);

    if (args.store_history) {
      L::store(&pairs.spring_x[k], spring.x);
      L::store(&pairs.spring_y[k], spring.y);
      L::store(&pairs.spring_z[k], spring.z);
    }
    L::store(&pairs.force_x[k], out.force_x);
    L::store(&pairs.force_y[k], out.force_y);
    L::store(&pairs.force_z[k], out.force_z);
    L::store(&pairs.torque_x[k], out.torque_x);
    L::store(&pairs.torque_y[k], out.torque_y);
    L::store(&pairs.torque_z[k], out.torque_z);
    L::store(&pairs.half_overlap[k], half_overlap);
  }
}

}  // namespace gouge::detail
