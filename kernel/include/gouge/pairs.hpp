#pragma once
// The half neighbour list as structure of arrays: one entry per pair (i < j by
// index) within r_i + r_j + skin, sorted by i. Each entry carries its
// precomputed law coefficients, its tangential spring (the contact history)
// and, after the force pass, its contribution to the two particles.

#include <cstdint>

#include "gouge/aligned.hpp"

namespace gouge {

// Pairs are padded to a multiple of this many entries with inert entries, so
// every SIMD batch is full and no lane is handled by a scalar remainder loop.
inline constexpr std::size_t pair_padding = 8;

struct alignas(64) PairResult {
  double force_x, force_y, force_z;  // N, force on i (−force on j)
  double torque_x, torque_y,
      torque_z;  // N, n × F_t; torque on i is (r_i − δ/2)(n × F_t), on j (r_j − δ/2)(n × F_t)
  double half_overlap;  // δ/2, m (0 when apart)
  double unused;
};

struct PairList {
  std::size_t count = 0;                      // real pairs; arrays are padded beyond it
  AlignedVector<std::int64_t> first, second;  // particle indices i < j
  AlignedVector<double> shift_x;  // periodic image: x_j − x_i + shift_x is the minimum image, m
  // Coefficients (ContactCoefficients) and the contact distance r_i + r_j.
  AlignedVector<double> radius_sum, stiffness, damping, tangential_stiffness_ratio,
      tangential_damping_ratio, friction;
  // Tangential spring ξ of i against j, m. Zero when the pair is apart.
  AlignedVector<double> spring_x, spring_y, spring_z;
  // Energy budget of this pair, J (accumulated when the simulation tracks
  // energy; carried across rebuilds like the springs): dissipated by normal
  // and by tangential damping, and the work the contact force took from the
  // relative motion, −∫ F·u dt by the trapezoid rule in F, which is what
  // velocity Verlet's kinetic energy actually loses to it.
  AlignedVector<double> dissipated_normal, dissipated_tangential, contact_work;
  // With energy tracked: the force on i of the last pass, N (the trapezoid's other end).
  AlignedVector<double> last_force_x, last_force_y, last_force_z;
  // Results of the force pass, one cache line per pair: the gather reads each
  // pair's result once for each partner, in an order that jumps around the
  // list, so one line per pair beats seven separate arrays (measured: gouge-bench).
  AlignedVector<PairResult> results;

  // Per-particle list for the gather: particle p's entries are
  // gather_entries[gather_begin[p] … gather_begin[p+1]), each 2k + role for pair k
  // (role 0: p is i, 1: p is j); first its i entries, then its j entries, each
  // in pair order. One list means one loop, so one mispredicted exit per particle.
  AlignedVector<std::uint32_t> gather_begin, gather_entries;

  std::size_t padded_count() const { return first.size(); }
  void resize(std::size_t real_count);  // allocates padded arrays, resets the padding
};

}  // namespace gouge
