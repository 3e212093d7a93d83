#pragma once
// Hertz–Mindlin contact with tangential history and restitution damping, as
// LIGGGHTS `model hertz tangential history` (DESIGN §2). The law is a pure
// function of one contact's geometry, coefficients and spring; the loops that
// feed it (pairs, walls; scalar or SIMD; threaded) live elsewhere.
//
// Real is double or an xsimd batch of doubles, Mask is bool or the batch's mask.

#include "gouge/lane_math.hpp"

// Forces inlining where the compiler has a way to say so (GCC, Clang); elsewhere plain inline.
#if defined(__GNUC__)
#define GOUGE_ALWAYS_INLINE [[gnu::always_inline]] inline
#else
#define GOUGE_ALWAYS_INLINE inline
#endif

namespace gouge {

// Geometry and kinematics of one contact between body i and body j.
template <class Real>
struct ContactInput {
  Real normal_x, normal_y, normal_z;        // n, unit vector from i to j
  Real overlap;                             // δ = r_i + r_j − |x_j − x_i|, m (> 0 in contact)
  Real velocity_x, velocity_y, velocity_z;  // u, velocity of i's contact point relative to j's, m/s
};

// Per-contact coefficients, precomputed from radii, masses and materials
// (see pair_coefficients()):
//   k_n = stiffness √δ                      (k_n = 4/3 E* √(R* δ))
//   γ_n = damping δ^{1/4}                   (γ_n = −2√(5/6) β √(S_n m*), S_n = 3/2 k_n)
//   k_t = tangential_stiffness_ratio k_n   (k_t = S_t = 8 G* √(R* δ))
//   γ_t = tangential_damping_ratio γ_n     (γ_t = −2√(5/6) β √(S_t m*))
template <class Real>
struct ContactCoefficients {
  Real stiffness;                   // 4/3 E* √R*, Pa·m^½
  Real damping;                     // −2√(5/6) β √(2 E* √R* m*), kg·s⁻¹·m^-¼
  Real tangential_stiffness_ratio;  // 6 G*/E*
  Real tangential_damping_ratio;    // 2 √(G*/E*)
  Real friction;                    // μ
};

// The tangential spring ξ (accumulated tangential displacement of i against j), m.
template <class Real>
struct TangentialSpring {
  Real x, y, z;
};

template <class Real>
struct ContactOutput {
  Real force_x, force_y, force_z;  // total force on i, N; −force acts on j
  Real torque_x, torque_y,
      torque_z;       // n × F_t, N; the torque on i is r_i' (n × F_t), on j r_j' (n × F_t)
  Real normal_force;  // F_n, N (positive is repulsive)
  // Where the energy goes, for the energy budget (zero out of contact):
  Real normal_damping_power;      // γ_n (u·n)², W, dissipated by normal damping
  Real tangential_damping_power;  // γ_t |u_t|², W, by tangential damping (sticking only)
};

// Elastic energy of the contact, J: U = 2/5 k_n δ² + ½ k_t |ξ|², as its
// normal (Hertz, 2/5 k_n δ² = 8/15 E* √R* δ^{5/2}) and tangential parts.
template <class Real>
struct ContactEnergy {
  Real normal, tangential;
};
template <class Real>
ContactEnergy<Real> contact_elastic_energy(const ContactCoefficients<Real>& k, Real overlap,
                                           const TangentialSpring<Real>& spring) {
  using lane::sqrt;
  const Real normal_stiffness = k.stiffness * sqrt(overlap);
  const Real tangential_stiffness = k.tangential_stiffness_ratio * normal_stiffness;
  const Real spring_squared = spring.x * spring.x + spring.y * spring.y + spring.z * spring.z;
  return {Real(0.4) * normal_stiffness * overlap * overlap,
          Real(0.5) * tangential_stiffness * spring_squared};
}

// Evaluates the law and advances the spring by history_time_step (the time
// step, or 0 for a force evaluation that must not advance history).
// Lanes where `touching` is false return zero force and a zeroed spring.
// Always inlined: GCC kept it a call from the pair pass, with the batches
// passed through memory (measured, gouge-bench in one run: contact_kernel/avx512
// 9.54 → 8.38 ns per pair, shear8k_step force phase 37.2 → 30.6 ns per
// grain-step at one thread; same bits).
template <class Real, class Mask>
GOUGE_ALWAYS_INLINE ContactOutput<Real> hertz_mindlin(const ContactInput<Real>& in,
                                                      const ContactCoefficients<Real>& k,
                                                      TangentialSpring<Real>& spring,
                                                      Real history_time_step, Mask touching) {
  using lane::abs;
  using lane::any;
  using lane::max;
  using lane::select;
  using lane::sqrt;
  const Real zero(0.0);

  // Lanes out of contact are evaluated with δ = 0 so that nothing below is NaN.
  const Real overlap = select(touching, in.overlap, zero);
  const Real root_overlap = sqrt(overlap);
  const Real normal_stiffness = k.stiffness * root_overlap;    // k_n, N/m
  const Real normal_damping = k.damping * sqrt(root_overlap);  // γ_n, kg/s

  // Normal: F_n = k_n δ + γ_n (u·n). Like LIGGGHTS it is not clamped at zero, so
  // a separating, strongly damped contact may pull briefly (attractive F_n).
  const Real approach =
      in.velocity_x * in.normal_x + in.velocity_y * in.normal_y + in.velocity_z * in.normal_z;
  const Real normal_force = normal_stiffness * overlap + normal_damping * approach;

  // Tangential relative velocity u_t = u − (u·n) n.
  const Real slide_x = in.velocity_x - approach * in.normal_x;
  const Real slide_y = in.velocity_y - approach * in.normal_y;
  const Real slide_z = in.velocity_z - approach * in.normal_z;

  // ξ += u_t dt, then ξ loses its normal component (projection only, no rescaling).
  Real spring_x = spring.x + slide_x * history_time_step;
  Real spring_y = spring.y + slide_y * history_time_step;
  Real spring_z = spring.z + slide_z * history_time_step;
  const Real spring_normal =
      spring_x * in.normal_x + spring_y * in.normal_y + spring_z * in.normal_z;
  spring_x = spring_x - spring_normal * in.normal_x;
  spring_y = spring_y - spring_normal * in.normal_y;
  spring_z = spring_z - spring_normal * in.normal_z;

  const Real tangential_stiffness = k.tangential_stiffness_ratio * normal_stiffness;  // k_t
  const Real tangential_damping = k.tangential_damping_ratio * normal_damping;        // γ_t

  // Sticking: F_t = −k_t ξ − γ_t u_t.
  Real tangential_x = -tangential_stiffness * spring_x - tangential_damping * slide_x;
  Real tangential_y = -tangential_stiffness * spring_y - tangential_damping * slide_y;
  Real tangential_z = -tangential_stiffness * spring_z - tangential_damping * slide_z;

  // Sliding when the spring force k_t|ξ| exceeds μ|F_n|: F_t = −μ|F_n| ξ/|ξ|
  // with no damping term, and ξ is reset to −F_t/k_t = (μ|F_n|/(k_t|ξ|)) ξ.
  // Compared squared, (k_t|ξ|)² > (μF_n)², so that the root and the division
  // are paid only when some lane slides.
  const Real spring_squared = spring_x * spring_x + spring_y * spring_y + spring_z * spring_z;
  const Real limit = k.friction * abs(normal_force);
  const Mask sliding = tangential_stiffness * tangential_stiffness * spring_squared > limit * limit;
  if (any(sliding)) {
    const Real spring_force = tangential_stiffness * sqrt(spring_squared);
    const Real scale = limit / max(spring_force, Real(1e-300));
    tangential_x = select(sliding, -scale * tangential_stiffness * spring_x, tangential_x);
    tangential_y = select(sliding, -scale * tangential_stiffness * spring_y, tangential_y);
    tangential_z = select(sliding, -scale * tangential_stiffness * spring_z, tangential_z);
    spring_x = select(sliding, scale * spring_x, spring_x);
    spring_y = select(sliding, scale * spring_y, spring_y);
    spring_z = select(sliding, scale * spring_z, spring_z);
  }

  // Out of contact: no force and the spring is forgotten.
  spring.x = select(touching, spring_x, zero);
  spring.y = select(touching, spring_y, zero);
  spring.z = select(touching, spring_z, zero);
  tangential_x = select(touching, tangential_x, zero);
  tangential_y = select(touching, tangential_y, zero);
  tangential_z = select(touching, tangential_z, zero);
  const Real normal = select(touching, normal_force, zero);

  ContactOutput<Real> out;
  out.force_x = tangential_x - normal * in.normal_x;
  out.force_y = tangential_y - normal * in.normal_y;
  out.force_z = tangential_z - normal * in.normal_z;
  out.torque_x = in.normal_y * tangential_z - in.normal_z * tangential_y;
  out.torque_y = in.normal_z * tangential_x - in.normal_x * tangential_z;
  out.torque_z = in.normal_x * tangential_y - in.normal_y * tangential_x;
  out.normal_force = normal;
  const Real slide_squared = slide_x * slide_x + slide_y * slide_y + slide_z * slide_z;
  out.normal_damping_power = select(touching, normal_damping * approach * approach, zero);
  out.tangential_damping_power =
      select(touching, select(sliding, zero, tangential_damping * slide_squared), zero);
  return out;
}

// The law for a frictionless contact (μ = 0, e.g. the smooth side walls of a
// shear cell): the normal part of hertz_mindlin alone, F = −(k_n δ + γ_n u·n) n,
// with no tangential force, no torque and the spring left at zero. It is
// hertz_mindlin's result for μ = 0 (which slides at every advancing step with
// a zero force and a reset spring) at two square roots instead of three and no
// division; it also keeps |F_t| ≤ μ|F_n| = 0 in evaluations that do not
// advance history, where hertz_mindlin would leave a tangential damping force.
template <class Real, class Mask>
ContactOutput<Real> hertz_frictionless(const ContactInput<Real>& in,
                                       const ContactCoefficients<Real>& k, Mask touching) {
  using lane::select;
  using lane::sqrt;
  const Real zero(0.0);
  const Real overlap = select(touching, in.overlap, zero);
  const Real root_overlap = sqrt(overlap);
  const Real normal_stiffness = k.stiffness * root_overlap;
  const Real normal_damping = k.damping * sqrt(root_overlap);
  const Real approach =
      in.velocity_x * in.normal_x + in.velocity_y * in.normal_y + in.velocity_z * in.normal_z;
  const Real normal =
      select(touching, normal_stiffness * overlap + normal_damping * approach, zero);
  ContactOutput<Real> out;
  out.force_x = zero - normal * in.normal_x;
  out.force_y = zero - normal * in.normal_y;
  out.force_z = zero - normal * in.normal_z;
  out.torque_x = out.torque_y = out.torque_z = zero;
  out.normal_force = normal;
  out.normal_damping_power = select(touching, normal_damping * approach * approach, zero);
  out.tangential_damping_power = zero;
  return out;
}

}  // namespace gouge
