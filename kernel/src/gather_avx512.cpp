// The end of a step and the next step's first half (gather_ahead.hpp) for
// eight grains at a time in AVX-512 registers: their sums and records
// transposed to columns, the kicks and drift as in half_kick.hpp, operation
// for operation (no FMA contraction, so the same bits as the scalar gather),
// then the records transposed back; a grain's cross slots are folded into
// its own sum first. The tail goes the scalar way. This file is compiled with AVX-512 enabled.

#include <immintrin.h>

#include <algorithm>

#include "gather_ahead.hpp"
#include "transpose_avx512.hpp"

namespace gouge::detail {

#if defined(__AVX512F__)
double gather_ahead_avx512(const GatherArguments& arguments, std::size_t begin, std::size_t end,
                           double largest) {
  // A copy whose address no store can reach, so that its pointers need not be
  // read again after every store through a double* (shear8k at one thread,
  // rounds alternating with the reference, median ratios 0.996 and 0.992).
  const GatherArguments a = arguments;
  constexpr std::size_t width = 8;
  const __m512d dt = _mm512_set1_pd(a.time_step);
  const __m512d half_step = _mm512_set1_pd(0.5 * a.time_step);
  __m512d largest_lanes = _mm512_setzero_pd();  // m², squared moves are ≥ 0
  std::size_t q = begin;
  for (; q + width <= end; q += width) {
    // cross_begin is a prefix sum: equal ends mean no grain of the batch has
    // a cross slot. A grain that has folds them into its own sum first, whole
    // rows in slot order, which adds each component in the scalar gather's
    // order (against the batch the scalar way: gouge-bench shear8k in one
    // process, rounds of 200 steps alternating, median ratio of 20 pairs:
    // 0.983 at one thread, 0.995 at two).
    if (a.cross_begin[q + width] != a.cross_begin[q]) {
      for (std::size_t lane = 0; lane < width; ++lane) {
        const std::uint32_t first = a.cross_begin[q + lane], last = a.cross_begin[q + lane + 1];
        if (first == last) continue;
        double* own = &a.sums[q + lane].force_x;
        __m512d row = _mm512_load_pd(own);
        for (std::uint32_t m = first; m < last; ++m)
          row = _mm512_add_pd(row, _mm512_load_pd(&a.sums[a.cross_sums[m]].force_x));
        _mm512_store_pd(own, row);
      }
    }
    // Sums: force x, y, z, torque x | torque y, z (and two unused) per lane.
    __m512d sum[8];
    rows_to_columns([&](int lane) { return &a.sums[q + lane].force_x; }, sum);
    rows_to_columns([&](int lane) { return &a.sums[q + lane].force_x + 4; }, sum + 4);
    // Records: x, y, z, r | v x, y, z, 1/m | ω x, y, z, 1/I (kinematics.hpp).
    __m512d record[12];
    for (int quarter = 0; quarter < 3; ++quarter)
      rows_to_columns(
          [&](int lane) {
            return reinterpret_cast<const double*>(&a.records[q + lane]) + 4 * quarter;
          },
          record + 4 * quarter);
    const __m512d force[3] = {sum[0], sum[1], sum[2]};
    const __m512d torque[3] = {sum[3], sum[4], sum[5]};
    const __m512d inverse_mass = record[7], inverse_inertia = record[11];
    __m512d next[12];
    for (int axis = 0; axis < 3; ++axis) {
      if (a.store_motion) {
        _mm512_storeu_pd(a.force[axis] + q, force[axis]);
        _mm512_storeu_pd(a.torque[axis] + q, torque[axis]);
        _mm512_storeu_pd(a.position[axis] + q, record[axis]);
      }
      // ½ dt F/m and ½ dt τ/I, evaluated as half_kick does: (½ dt · F) · (1/m).
      const __m512d kick = _mm512_mul_pd(_mm512_mul_pd(half_step, force[axis]), inverse_mass);
      const __m512d turn = _mm512_mul_pd(_mm512_mul_pd(half_step, torque[axis]), inverse_inertia);
      // v(t + dt) from the half-step record, then the next half-step velocities.
      const __m512d velocity = _mm512_add_pd(record[4 + axis], kick);
      const __m512d spin = _mm512_add_pd(record[8 + axis], turn);
      if (a.store_motion) {
        _mm512_storeu_pd(a.velocity[axis] + q, velocity);
        _mm512_storeu_pd(a.spin[axis] + q, spin);
      }
      next[4 + axis] = _mm512_add_pd(velocity, kick);
      next[8 + axis] = _mm512_add_pd(spin, turn);
      next[axis] = _mm512_add_pd(record[axis], _mm512_mul_pd(dt, next[4 + axis]));
    }
    next[3] = record[3];
    next[7] = inverse_mass;
    next[11] = inverse_inertia;
    // |x' − x_built|² as squared_move adds it: (dx² + dy²) + dz².
    __m512d moved[3];
    for (int axis = 0; axis < 3; ++axis) {
      const __m512d d = _mm512_sub_pd(next[axis], _mm512_loadu_pd(a.built[axis] + q));
      moved[axis] = _mm512_mul_pd(d, d);
    }
    const __m512d squared = _mm512_add_pd(_mm512_add_pd(moved[0], moved[1]), moved[2]);
    // max(squared, largest): a NaN move keeps largest, as std::max(largest, move) does.
    largest_lanes = _mm512_max_pd(squared, largest_lanes);
    for (int quarter = 0; quarter < 3; ++quarter)
      columns_to_rows(next + 4 * quarter, [&](int lane) {
        return reinterpret_cast<double*>(&a.records[q + lane]) + 4 * quarter;
      });
  }
  // The maximum is exact, so the lanes' order does not matter.
  alignas(64) double lanes[width];
  _mm512_store_pd(lanes, largest_lanes);
  for (double value : lanes)
    largest = std::max(largest, value);
  return gather_ahead_scalar(arguments, q, end, largest);
}
#else
// Built without AVX-512 (GOUGE_NATIVE on a processor that lacks it): never chosen.
double gather_ahead_avx512(const GatherArguments& a, std::size_t begin, std::size_t end,
                           double largest) {
  return gather_ahead_scalar(a, begin, end, largest);
}
#endif

}  // namespace gouge::detail
