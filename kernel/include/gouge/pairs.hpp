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

struct PairList {
  std::size_t count = 0;   // real pairs; arrays are padded beyond it
  AlignedVector<std::int64_t> first, second;  // particle indices i < j
  AlignedVector<double> shift_x;  // periodic image: x_j − x_i + shift_x is the minimum image, m
  // Coefficients (ContactCoefficients) and the contact distance r_i + r_j.
  AlignedVector<double> radius_sum, stiffness, damping, tangential_stiffness_ratio,
      tangential_damping_ratio, friction;
  // Tangential spring ξ of i against j, m. Zero when the pair is apart.
  AlignedVector<double> spring_x, spring_y, spring_z;
  // Results of the force pass: the force on i (−force on j), n × F_t, and δ/2.
  AlignedVector<double> force_x, force_y, force_z, torque_x, torque_y, torque_z, half_overlap;

  // Per-particle views for the gather: pairs where particle p is i are
  // [first_begin[p], first_begin[p+1]); where it is j, second_pairs[second_begin[p] …].
  AlignedVector<std::uint32_t> first_begin, second_begin, second_pairs;

  std::size_t padded_count() const { return first.size(); }
  void resize(std::size_t real_count);  // allocates padded arrays, resets the padding
};

}  // namespace gouge
