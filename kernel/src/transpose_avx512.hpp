#pragma once
// Eight rows of four doubles (one 32-byte quarter of a record or a ParticleSum
// per lane) to four columns of eight lanes, and back, for the AVX-512
// translation units only. Always inlined, so no out-of-line copy compiled for
// AVX-512 is left for other translation units to link against.

#if defined(__AVX512F__)
#include <immintrin.h>

namespace gouge::detail {

// Rows row(0) … row(7), each four doubles at a 32-byte-aligned address, to
// columns[0 … 3]. Two rows per register, paired (r0, r2), (r1, r3), (r4, r6),
// (r5, r7) so that the unpacks and 128-bit shuffles below leave the lanes in
// order: 8 shuffles and 4 inserts, against 20 shuffles for two four-record
// transposes joined (gouge-bench shear8k, medians of 5 in one run: force phase
// 27.5 -> 25.6 ns per grain-step at one thread; same bits).
template <class Row>
[[gnu::always_inline]] inline void rows_to_columns(Row row, __m512d* columns) {
  const auto rows = [&](int low, int high) {
    return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(row(low))),
                              _mm256_load_pd(row(high)), 1);
  };
  const __m512d r02 = rows(0, 2), r13 = rows(1, 3), r46 = rows(4, 6), r57 = rows(5, 7);
  // Fields a, c (unpacklo) and b, d (unpackhi) of lanes (0, 1 | 2, 3) and (4, 5 | 6, 7).
  const __m512d ac_low = _mm512_unpacklo_pd(r02, r13), bd_low = _mm512_unpackhi_pd(r02, r13);
  const __m512d ac_high = _mm512_unpacklo_pd(r46, r57), bd_high = _mm512_unpackhi_pd(r46, r57);
  // 128-bit pieces 0, 2 hold field a (or b), pieces 1, 3 field c (or d).
  columns[0] = _mm512_shuffle_f64x2(ac_low, ac_high, 0x88);
  columns[1] = _mm512_shuffle_f64x2(bd_low, bd_high, 0x88);
  columns[2] = _mm512_shuffle_f64x2(ac_low, ac_high, 0xDD);
  columns[3] = _mm512_shuffle_f64x2(bd_low, bd_high, 0xDD);
}

// The inverse: columns[0 … 3] to rows row(0) … row(7) (32-byte aligned), the
// same steps backwards: 4 two-source permutes, 4 unpacks, 8 stores.
template <class Row>
[[gnu::always_inline]] inline void columns_to_rows(const __m512d* columns, Row row) {
  // Fields a, c of lanes 0, 1 | 2, 3 (low) and 4, 5 | 6, 7 (high); b, d likewise.
  const __m512i low = _mm512_set_epi64(11, 10, 3, 2, 9, 8, 1, 0);
  const __m512i high = _mm512_set_epi64(15, 14, 7, 6, 13, 12, 5, 4);
  const __m512d ac_low = _mm512_permutex2var_pd(columns[0], low, columns[2]);
  const __m512d ac_high = _mm512_permutex2var_pd(columns[0], high, columns[2]);
  const __m512d bd_low = _mm512_permutex2var_pd(columns[1], low, columns[3]);
  const __m512d bd_high = _mm512_permutex2var_pd(columns[1], high, columns[3]);
  const auto store = [&](int low_lane, int high_lane, __m512d both) {
    _mm256_store_pd(row(low_lane), _mm512_castpd512_pd256(both));
    _mm256_store_pd(row(high_lane), _mm512_extractf64x4_pd(both, 1));
  };
  store(0, 2, _mm512_unpacklo_pd(ac_low, bd_low));
  store(1, 3, _mm512_unpackhi_pd(ac_low, bd_low));
  store(4, 6, _mm512_unpacklo_pd(ac_high, bd_high));
  store(5, 7, _mm512_unpackhi_pd(ac_high, bd_high));
}

}  // namespace gouge::detail
#endif
