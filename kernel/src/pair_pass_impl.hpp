#pragma once
// The pair loop written once for a lane type: double (the scalar reference) or
// an xsimd batch (SSE4.2, AVX2, AVX-512). Include only from the per-instruction-
// set translation units.

#include <algorithm>
#include <cstdint>
#include <type_traits>

#include "gouge/contact_law.hpp"
#include "pair_pass.hpp"

#if defined(GOUGE_PAIR_PASS_SIMD)
#include <xsimd/xsimd.hpp>

#include "transpose_avx512.hpp"
#endif

namespace gouge::detail {

// One partner of each pair in a batch, as lanes: where it is, and how it
// moves, loaded separately, since a batch with no pair in contact needs only the first.
template <class Real>
struct PartnerPositions {
  Real x, y, z, radius;  // m
};
template <class Real>
struct PartnerMotion {
  Real velocity_x, velocity_y, velocity_z;
  Real spin_x, spin_y, spin_z;
};

// Where a batch's records are, lane by lane: lane l's is records[index[l]]
// (the grains of a wall, by particle index) or `offset[l]` bytes into records
// (the particles of a pair, PairList::first_record): a pair's offsets are
// stored, so that reading a record costs no multiply by the record's 96 bytes.
struct RecordsByIndex {
  const Kinematics* records;
  const std::int32_t* index;
  const Kinematics& operator[](std::size_t lane) const { return records[index[lane]]; }
};
struct RecordsByOffset {
  const Kinematics* records;
  const std::uint32_t* offset;
  const Kinematics& operator[](std::size_t lane) const {
    return *reinterpret_cast<const Kinematics*>(reinterpret_cast<const char*>(records) +
                                                offset[lane]);
  }
};

// What one pair adds to its particles: +F and r_i' (n × F_t) to i, −F and
// r_j' (n × F_t) to j (DESIGN §2), N and N·m.
template <class Real>
struct Contribution {
  Real force_x, force_y, force_z;
  Real torque_i_x, torque_i_y, torque_i_z;
  Real torque_j_x, torque_j_y, torque_j_z;
};

// One body's contribution (force, torque) added to its sum, as add_pair does for i.
[[gnu::always_inline]] inline void add_row(ParticleSum& sum, double fx, double fy, double fz,
                                           double tx, double ty, double tz) {
  sum.force_x += fx;
  sum.force_y += fy;
  sum.force_z += fz;
  sum.torque_x += tx;
  sum.torque_y += ty;
  sum.torque_z += tz;
}

// One pair's contribution, added to i's sum and then j's; x − F is x + (−F)
// exactly, so every path (scalar, lanes through the stack, AVX-512 rows) gives
// the same bits as long as it adds pair by pair in pair order.
[[gnu::always_inline]] inline void add_pair(ParticleSum& i, ParticleSum& j, double fx, double fy,
                                            double fz, double tix, double tiy, double tiz,
                                            double tjx, double tjy, double tjz) {
  add_row(i, fx, fy, fz, tix, tiy, tiz);
  j.force_x -= fx;
  j.force_y -= fy;
  j.force_z -= fz;
  j.torque_x += tjx;
  j.torque_y += tjy;
  j.torque_z += tjz;
}

template <class Real>
struct Lanes;

template <>
struct Lanes<double> {
  static constexpr std::size_t width = 1;
  static double load(const double* p) { return *p; }
  static void store(double* p, double value) { *p = value; }
  static bool none(bool mask) { return !mask; }
  template <class Records>
  [[gnu::always_inline]] static PartnerPositions<double> positions(const Records& records) {
    const Kinematics& k = records[0];
    return {k.position_x, k.position_y, k.position_z, k.radius};
  }
  template <class Records>
  [[gnu::always_inline]] static PartnerMotion<double> motion(const Records& records) {
    const Kinematics& k = records[0];
    return {k.velocity_x, k.velocity_y, k.velocity_z, k.spin_x, k.spin_y, k.spin_z};
  }
  static void store_results(PairResult* out, double fx, double fy, double fz, double tx, double ty,
                            double tz, double half_overlap) {
    *out = PairResult{fx, fy, fz, tx, ty, tz, half_overlap, 0.0};
  }
  static void add_to_sums(ParticleSum* sums, const std::uint32_t* first_sum,
                          const std::uint32_t* second_sum, const Contribution<double>& c) {
    add_pair(sum_at(sums, *first_sum), sum_at(sums, *second_sum), c.force_x, c.force_y, c.force_z,
             c.torque_i_x, c.torque_i_y, c.torque_i_z, c.torque_j_x, c.torque_j_y, c.torque_j_z);
  }
  static void add_to_own_sums(ParticleSum* sums, const std::int32_t* particle,
                              const double* columns, std::size_t valid) {
    if (valid != 0)
      add_row(sums[*particle], columns[0], columns[1], columns[2], columns[3], columns[4],
              columns[5]);
  }
};

#if defined(GOUGE_PAIR_PASS_SIMD)
// Any instruction set: the records' fields `field` through the stack to `into`.
template <class Real, std::size_t count, class Records>
[[gnu::always_inline]] inline void load_fields(const Records& records,
                                               double Kinematics::*const (&field)[count],
                                               Real* const (&into)[count]) {
  constexpr std::size_t width = Real::size;
  alignas(simd_alignment) double columns[count][width];
  for (std::size_t lane = 0; lane < width; ++lane)
    for (std::size_t c = 0; c < count; ++c)
      columns[c][lane] = records[lane].*field[c];
  for (std::size_t c = 0; c < count; ++c)
    *into[c] = Real::load_aligned(columns[c]);
}

// Whether load_quarter below transposes records for instruction set Arch.
template <class Arch>
inline constexpr bool has_record_transpose = false;

#if defined(__AVX2__)
// Four rows of four doubles (one 32-byte quarter of a record per lane) to four
// columns: the classic unpack + permute transpose.
[[gnu::always_inline]] inline void transpose4(__m256d r0, __m256d r1, __m256d r2, __m256d r3,
                                              __m256d* columns) {
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  columns[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  columns[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  columns[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  columns[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// Quarter `quarter` (0: x, y, z, r; 1: vx, vy, vz, 1/m; 2: ωx, ωy, ωz, 1/I) of
// four records, as four columns.
template <class Records>
[[gnu::always_inline]] inline void load_quarter(const Records& records, int quarter,
                                                __m256d* columns, xsimd::avx2) {
  const auto row = [&](int lane) {
    return _mm256_load_pd(reinterpret_cast<const double*>(&records[lane]) + 4 * quarter);
  };
  transpose4(row(0), row(1), row(2), row(3), columns);
}
template <>
inline constexpr bool has_record_transpose<xsimd::avx2> = true;
#endif

#if defined(__AVX512F__)
// The same for eight records, as columns of eight lanes (transpose_avx512.hpp).
template <class Records>
[[gnu::always_inline]] inline void load_quarter(const Records& records, int quarter,
                                                __m512d* columns, xsimd::avx512f) {
  rows_to_columns(
      [&](int lane) { return reinterpret_cast<const double*>(&records[lane]) + 4 * quarter; },
      columns);
}
template <>
inline constexpr bool has_record_transpose<xsimd::avx512f> = true;
#endif

// A partner's position and radius: the records' first quarter.
template <class Real, class Arch, class Records>
[[gnu::always_inline]] inline PartnerPositions<Real> load_positions(const Records& records, Arch) {
  if constexpr (has_record_transpose<Arch>) {
    typename Real::register_type c[4];
    load_quarter(records, 0, c, Arch{});
    return {c[0], c[1], c[2], c[3]};
  } else {
    PartnerPositions<Real> p;
    double Kinematics::*const fields[4] = {&Kinematics::position_x, &Kinematics::position_y,
                                           &Kinematics::position_z, &Kinematics::radius};
    Real* const into[4] = {&p.x, &p.y, &p.z, &p.radius};
    load_fields(records, fields, into);
    return p;
  }
}

// A partner's velocity and spin: the records' second and third quarters.
template <class Real, class Arch, class Records>
[[gnu::always_inline]] inline PartnerMotion<Real> load_motion(const Records& records, Arch) {
  if constexpr (has_record_transpose<Arch>) {
    typename Real::register_type c[8];
    load_quarter(records, 1, c, Arch{});
    load_quarter(records, 2, c + 4, Arch{});
    return {c[0], c[1], c[2], c[4], c[5], c[6]};
  } else {
    PartnerMotion<Real> m;
    double Kinematics::*const fields[6] = {&Kinematics::velocity_x, &Kinematics::velocity_y,
                                           &Kinematics::velocity_z, &Kinematics::spin_x,
                                           &Kinematics::spin_y,     &Kinematics::spin_z};
    Real* const into[6] = {&m.velocity_x, &m.velocity_y, &m.velocity_z,
                           &m.spin_x,     &m.spin_y,     &m.spin_z};
    load_fields(records, fields, into);
    return m;
  }
}

// Any instruction set: the lanes through the stack, then pair by pair.
template <class Real, class Arch>
[[gnu::always_inline]] inline void add_lanes_to_sums(ParticleSum* sums,
                                                     const std::uint32_t* first_sum,
                                                     const std::uint32_t* second_sum,
                                                     const Contribution<Real>& c, Arch) {
  constexpr std::size_t width = Real::size;
  alignas(simd_alignment) double lanes[9][width];
  const Real* columns[9] = {&c.force_x,    &c.force_y,    &c.force_z,
                            &c.torque_i_x, &c.torque_i_y, &c.torque_i_z,
                            &c.torque_j_x, &c.torque_j_y, &c.torque_j_z};
  for (int column = 0; column < 9; ++column)
    columns[column]->store_aligned(lanes[column]);
  for (std::size_t lane = 0; lane < width; ++lane) {
    add_pair(sum_at(sums, first_sum[lane]), sum_at(sums, second_sum[lane]), lanes[0][lane],
             lanes[1][lane], lanes[2][lane], lanes[3][lane], lanes[4][lane], lanes[5][lane],
             lanes[6][lane], lanes[7][lane], lanes[8][lane]);
  }
}

// Any instruction set: the first `valid` lanes' rows (force, torque) added to
// their particles' own sums, through the stack.
template <class Real, class Arch>
[[gnu::always_inline]] inline void add_lanes_to_own_sums(ParticleSum* sums,
                                                         const std::int32_t* particle,
                                                         const Real* columns, std::size_t valid,
                                                         Arch) {
  constexpr std::size_t width = Real::size;
  alignas(simd_alignment) double lanes[6][width];
  for (int column = 0; column < 6; ++column)
    columns[column].store_aligned(lanes[column]);
  for (std::size_t lane = 0; lane < valid; ++lane) {
    add_row(sums[particle[lane]], lanes[0][lane], lanes[1][lane], lanes[2][lane], lanes[3][lane],
            lanes[4][lane], lanes[5][lane]);
  }
}

#if defined(__AVX512F__)
// Eight columns of eight lanes to eight rows (one ParticleSum per lane), the
// last two columns zero: unpack pairs of columns, interleave 128-bit pieces,
// then join 256-bit halves (22 shuffles).
[[gnu::always_inline]] inline void transpose_to_rows(const __m512d* column, __m512d* row) {
  const __m512d zero = _mm512_setzero_pd();
  const __m512d t0 = _mm512_unpacklo_pd(column[0], column[1]);
  const __m512d t1 = _mm512_unpackhi_pd(column[0], column[1]);
  const __m512d t2 = _mm512_unpacklo_pd(column[2], column[3]);
  const __m512d t3 = _mm512_unpackhi_pd(column[2], column[3]);
  const __m512d t4 = _mm512_unpacklo_pd(column[4], column[5]);
  const __m512d t5 = _mm512_unpackhi_pd(column[4], column[5]);
  // t(2m + e) holds columns 2m, 2m+1 of lanes e, e+2, e+4, e+6, one lane per
  // 128-bit piece. Pieces 0, 1 of a and b, then 2, 3: columns 0–3 of two lanes.
  const __m512i low = _mm512_set_epi64(11, 10, 3, 2, 9, 8, 1, 0);
  const __m512i high = _mm512_set_epi64(15, 14, 7, 6, 13, 12, 5, 4);
  const __m512d u0 = _mm512_permutex2var_pd(t0, low, t2);    // lanes 0, 2: columns 0–3
  const __m512d u1 = _mm512_permutex2var_pd(t0, high, t2);   // lanes 4, 6
  const __m512d u2 = _mm512_permutex2var_pd(t1, low, t3);    // lanes 1, 3
  const __m512d u3 = _mm512_permutex2var_pd(t1, high, t3);   // lanes 5, 7
  const __m512d v0 = _mm512_permutex2var_pd(t4, low, zero);  // lanes 0, 2: columns 4–7
  const __m512d v1 = _mm512_permutex2var_pd(t4, high, zero);
  const __m512d v2 = _mm512_permutex2var_pd(t5, low, zero);
  const __m512d v3 = _mm512_permutex2var_pd(t5, high, zero);
  // 256-bit half 0 of u and v, then half 1.
  row[0] = _mm512_shuffle_f64x2(u0, v0, 0x44);
  row[2] = _mm512_shuffle_f64x2(u0, v0, 0xEE);
  row[4] = _mm512_shuffle_f64x2(u1, v1, 0x44);
  row[6] = _mm512_shuffle_f64x2(u1, v1, 0xEE);
  row[1] = _mm512_shuffle_f64x2(u2, v2, 0x44);
  row[3] = _mm512_shuffle_f64x2(u2, v2, 0xEE);
  row[5] = _mm512_shuffle_f64x2(u3, v3, 0x44);
  row[7] = _mm512_shuffle_f64x2(u3, v3, 0xEE);
}

// AVX-512: each lane's contribution as one row of 8 doubles, added to its
// particle's sum with one load, one add and one store.
template <class Real>
[[gnu::always_inline]] inline void add_lanes_to_sums(ParticleSum* sums,
                                                     const std::uint32_t* first_sum,
                                                     const std::uint32_t* second_sum,
                                                     const Contribution<Real>& c, xsimd::avx512f) {
  const __m512d i_columns[6] = {c.force_x,    c.force_y,    c.force_z,
                                c.torque_i_x, c.torque_i_y, c.torque_i_z};
  const __m512d j_columns[6] = {-c.force_x,   -c.force_y,   -c.force_z,
                                c.torque_j_x, c.torque_j_y, c.torque_j_z};
  __m512d i_rows[8], j_rows[8];
  transpose_to_rows(i_columns, i_rows);
  transpose_to_rows(j_columns, j_rows);
  // The pairs in contact are sorted by i, so consecutive lanes often share it
  // (on shear8k 2.7 pairs in contact per grain). Adding lane by lane
  // through memory, each such lane loads the sum the lane before has just
  // stored: a chain of store-to-load forwards. A run of lanes with the same
  // i slot instead keeps its sum in a register, loaded at the run's first lane
  // and stored at every lane: the same adds in the same order,
  // ((s + a) + b) + c, so the same bits. The j adds between leave that sum
  // alone, since a pair's two slots differ (its particles differ, i < j, and
  // both slots are its own block's); only padding lanes, whose two slots are
  // both the sink nobody reads, add differently.
  // Without a branch: a lane that continues a run loads a row of zeros that
  // nothing stores to (so its load waits on no store) and keeps the register.
  // A branch on the run instead was as fast on shear8k but slower tiled
  // (gouge-bench, one thread, medians of 4 in one run, from the lane-by-lane
  // adds with slot indices to a branch and to this, both with byte offsets:
  // shear8k_step 25.23 -> 24.22 and 24.19 ns per grain-step; scaling 4 tiles
  // 28.23 -> 29.92 and 26.67; 16 tiles 35.22 -> 37.35 and 35.00): it
  // mispredicts, and the more the pass waits on memory, the dearer that is.
  // The optimiser is kept from turning the select back into a branch by
  // hiding the mask from it.
  alignas(64) static constexpr double zero_row[8] = {};
  __m512d running = _mm512_setzero_pd();
  for (int lane = 0; lane < 8; ++lane) {
    double* i = &sum_at(sums, first_sum[lane]).force_x;
    std::uintptr_t continues =
        lane > 0 && first_sum[lane] == first_sum[lane - 1] ? ~std::uintptr_t{0} : 0;
    __asm__("" : "+r"(continues));
    const auto start =
        reinterpret_cast<const double*>((reinterpret_cast<std::uintptr_t>(i) & ~continues) |
                                        (reinterpret_cast<std::uintptr_t>(zero_row) & continues));
    const auto keep = static_cast<__mmask8>(continues);
    running =
        _mm512_add_pd(_mm512_mask_blend_pd(keep, _mm512_load_pd(start), running), i_rows[lane]);
    _mm512_store_pd(i, running);
    double* j = &sum_at(sums, second_sum[lane]).force_x;
    _mm512_store_pd(j, _mm512_add_pd(_mm512_load_pd(j), j_rows[lane]));
  }
}

template <class Real>
[[gnu::always_inline]] inline void add_lanes_to_own_sums(ParticleSum* sums,
                                                         const std::int32_t* particle,
                                                         const Real* columns, std::size_t valid,
                                                         xsimd::avx512f) {
  const __m512d as_registers[6] = {columns[0], columns[1], columns[2],
                                   columns[3], columns[4], columns[5]};
  __m512d rows[8];
  transpose_to_rows(as_registers, rows);
  for (std::size_t lane = 0; lane < valid; ++lane) {
    double* sum = &sums[particle[lane]].force_x;
    _mm512_store_pd(sum, _mm512_add_pd(_mm512_load_pd(sum), rows[lane]));
  }
}
#endif

template <class Arch>
struct Lanes<xsimd::batch<double, Arch>> {
  using Real = xsimd::batch<double, Arch>;
  static constexpr std::size_t width = Real::size;
  static Real load(const double* p) { return Real::load_aligned(p); }
  static void store(double* p, const Real& value) { value.store_aligned(p); }
  static bool none(const xsimd::batch_bool<double, Arch>& mask) { return xsimd::none(mask); }
  template <class Records>
  [[gnu::always_inline]] static PartnerPositions<Real> positions(const Records& records) {
    return load_positions<Real>(records, Arch{});
  }
  template <class Records>
  [[gnu::always_inline]] static PartnerMotion<Real> motion(const Records& records) {
    return load_motion<Real>(records, Arch{});
  }

  static void add_to_sums(ParticleSum* sums, const std::uint32_t* first_sum,
                          const std::uint32_t* second_sum, const Contribution<Real>& c) {
    add_lanes_to_sums<Real>(sums, first_sum, second_sum, c, Arch{});
  }
  static void add_to_own_sums(ParticleSum* sums, const std::int32_t* particle, const Real* columns,
                              std::size_t valid) {
    add_lanes_to_own_sums<Real>(sums, particle, columns, valid, Arch{});
  }

  // Lanes to records: through the stack, which the compiler keeps in L1.
  static void store_results(PairResult* out, const Real& fx, const Real& fy, const Real& fz,
                            const Real& tx, const Real& ty, const Real& tz,
                            const Real& half_overlap) {
    alignas(simd_alignment) double lanes[7][width];
    fx.store_aligned(lanes[0]);
    fy.store_aligned(lanes[1]);
    fz.store_aligned(lanes[2]);
    tx.store_aligned(lanes[3]);
    ty.store_aligned(lanes[4]);
    tz.store_aligned(lanes[5]);
    half_overlap.store_aligned(lanes[6]);
    for (std::size_t lane = 0; lane < width; ++lane) {
      out[lane] = PairResult{lanes[0][lane], lanes[1][lane], lanes[2][lane], lanes[3][lane],
                             lanes[4][lane], lanes[5][lane], lanes[6][lane], 0.0};
    }
  }
};
#endif

// Entries k … k + width of the coefficient arrays of a PairList or WallCandidates.
template <class Real, class Entries>
[[gnu::always_inline]] inline ContactCoefficients<Real> load_coefficients(const Entries& entries,
                                                                          std::size_t k) {
  using L = Lanes<Real>;
  return {L::load(&entries.stiffness[k]), L::load(&entries.damping[k]),
          L::load(&entries.tangential_stiffness_ratio[k]),
          L::load(&entries.tangential_damping_ratio[k]), L::load(&entries.friction[k])};
}

// A pair pass's entries k … k + width: stiffness and damping from the pair's
// arrays; the coefficients of the materials alone from the table by material
// pair (MaterialPairTable) where it is in use and the lanes are scalar or
// AVX-512 (a permute of one register per coefficient), else from the arrays
// too, which hold the same values.
template <class Real>
[[gnu::always_inline]] inline ContactCoefficients<Real> load_pair_coefficients(
    const PairList& pairs, const MaterialPairTable& table, std::size_t k) {
  if (table.usable) {
    if constexpr (std::is_same_v<Real, double>) {
      const std::size_t m = pairs.material_pair[k];
      return {pairs.stiffness[k], pairs.damping[k], table.tangential_stiffness_ratio[m],
              table.tangential_damping_ratio[m], table.friction[m]};
    }
#if defined(GOUGE_PAIR_PASS_SIMD) && defined(__AVX512F__)
    if constexpr (std::is_same_v<Real, xsimd::batch<double, xsimd::avx512f>>) {
      const __m512i index = _mm512_cvtepu8_epi64(
          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(&pairs.material_pair[k])));
      const auto lookup = [&](const double* column) {
        return Real(_mm512_permutexvar_pd(index, _mm512_load_pd(column)));
      };
      return {Real::load_aligned(&pairs.stiffness[k]), Real::load_aligned(&pairs.damping[k]),
              lookup(table.tangential_stiffness_ratio), lookup(table.tangential_damping_ratio),
              lookup(table.friction)};
    }
#endif
  }
  return load_coefficients<Real>(pairs, k);
}

// Eight partial sums of an energy flow, one per entry index modulo 8 (the
// block's entries k, from a multiple of 8), whatever the lane width: one
// register of eight lanes, two of four, four of two or eight doubles. total()
// joins them in lane order. Every instruction set thus adds the same numbers
// in the same order (EnergyFlow, gouge/energy_flow.hpp), and the pass keeps them in
// registers instead of adding into an array entry per pair (and, for walls,
// per grain): gouge-bench shear8k_step/simd_energy, 31.08 -> 30.02 ns per
// grain-step at one thread, 20.94 -> 19.99 at two (medians of 5 in one run).
template <class Real>
struct LaneSums {
  static constexpr std::size_t width = Lanes<Real>::width, slots = pair_padding / width;
  static_assert(pair_padding % Lanes<Real>::width == 0);
  Real sums[slots];
  LaneSums() {
    for (Real& sum : sums)
      sum = Real(0.0);
  }
  // Entry k's batch (k − begin a multiple of the width) adds `value`, or takes it away.
  [[gnu::always_inline]] void add(std::size_t k, std::size_t begin, const Real& value) {
    Real& sum = sums[(k - begin) / width % slots];
    sum = sum + value;
  }
  [[gnu::always_inline]] void subtract(std::size_t k, std::size_t begin, const Real& value) {
    Real& sum = sums[(k - begin) / width % slots];
    sum = sum - value;
  }
  double total() const {
    alignas(simd_alignment) double lanes[pair_padding];
    for (std::size_t slot = 0; slot < slots; ++slot)
      Lanes<Real>::store(lanes + slot * width, sums[slot]);
    double sum = 0.0;
    for (double lane : lanes)
      sum += lane;
    return sum;
  }
};

// A pass's four energy flows (EnergyFlow) as LaneSums; a pair pass leaves the
// walls' work at zero.
template <class Real>
struct EnergySums {
  LaneSums<Real> normal, tangential, work, wall_work;
  EnergyFlow flow() const {
    return {normal.total(), tangential.total(), work.total(), wall_work.total()};
  }
};

// Whether the last pass left every pair of batch k without a force (so none
// of them touched then), read from the energy budget's PairList::last_force.
template <class Real>
[[gnu::always_inline]] inline bool no_last_force(const PairList& pairs, std::size_t k) {
  using L = Lanes<Real>;
  const Real zero(0.0);
  return L::none((L::load(&pairs.last_force_x[k]) != zero) |
                 (L::load(&pairs.last_force_y[k]) != zero) |
                 (L::load(&pairs.last_force_z[k]) != zero));
}

// How far ahead of a batch's first particle i the pass prefetches records, in
// records. A pair's j lies ahead of i (j > i; on shear8k and its tilings j − i
// has a median of 14 and a 90th percentile of 129), so the pass reads most
// records first as some j, ahead of the sequential run of i, at addresses the
// hardware prefetcher does not guess. Fetching them this far ahead of i
// (18 kB) puts them in cache before that first read; once the records no longer
// fit in cache, the pass waited on those reads. gouge-bench scaling, 16 tiles,
// one thread, force phase in ns per grain-step: 53.2 -> 34.0 with 160 records
// and 54.8 with 64 (medians of 3, four lines a batch); 61.3 -> 38.5 with this
// setting (medians of 5). Prefetching the pair arrays themselves, which stream
// in order, did not help.
inline constexpr std::size_t record_lookahead = 192;

// The records `record_lookahead` beyond particle i, as many cache lines as a
// batch of `width` pairs advances i by: at most 40 bytes of records per pair
// (the pairs in contact come first, about 2.7 per grain), so 48 bytes per pair.
// i's record is `i_offset` bytes into the records (PairList::first_record).
template <std::size_t width>
[[gnu::always_inline]] inline void prefetch_records_ahead(const PairPassArguments& args,
                                                          std::uint32_t i_offset) {
  constexpr std::size_t line = 64;
  constexpr std::size_t lines = (width * 48 + line - 1) / line;
  const std::size_t ahead = std::min(std::size_t{i_offset} + record_lookahead * sizeof(Kinematics),
                                     (args.particle_count - 1) * sizeof(Kinematics));
  const char* record = reinterpret_cast<const char*>(args.kinematics) + ahead;
  for (std::size_t l = 0; l < lines; ++l)
    __builtin_prefetch(record + l * line);
}

// One batch of pairs in contact (some lane touching, or, with the energy
// budget, a force left from the last pass), from the pass's first stage to its
// second: the contact's geometry and kinematics and the lever arms r' = r − δ/2.
// Which lanes touch (Mask) and where the batch's entries start travel beside it.
template <class Real>
struct StagedBatch {
  using Mask = decltype(Real(0.0) < Real(0.0));
  ContactInput<Real> in;
  Real lever_i, lever_j;  // m
};

// How many batches the pass's first stage takes before the second runs over
// them (StagedBatch, about 9 kB with AVX-512, kept in L1). The pass is split
// in two because one batch's work is one long chain of dependent latencies
// (record loads, transposes, three square roots and a division, the law, the
// transposes and adds into the sums), about 600 instructions: more than the
// core's reorder window holds, so a batch hardly overlapped the one before.
// Split, each stage's batches are independent and short enough to overlap.
// Probe on shear8k's fixed state, one thread, AVX-512, built as the kernel is,
// same bits: 20.8 -> 19.5 ns per grain for the pass (with the budget's test
// fixed at compile time in both, below). A third stage for the sums, or a
// first for the positions alone, was slower than two; 8, 16 or 32 batches the
// same; moving the law's two roots of δ into the first stage no faster.
inline constexpr std::size_t staged_batches = 16;

// The pass's first stage for the batch at entry k: the positions, then, if any
// pair touches (or, with the energy budget, kept a force), the motion and the
// contact's geometry into `staged`, returning true. A batch with none needs no
// more: on shear8k 765 of its 3666 batches of eight. It stores what the law
// would have and returns false.
template <class Real, bool track_energy>
[[gnu::always_inline]] inline bool stage_geometry(
    const PairPassArguments& args, std::size_t k, StagedBatch<Real>& staged,
    typename StagedBatch<Real>::Mask& staged_touching) {
  using L = Lanes<Real>;
  using lane::max;
  using lane::select;
  using lane::sqrt;
  PairList& pairs = *args.pairs;
  const Real zero(0.0);
  prefetch_records_ahead<L::width>(args, pairs.first_record[k]);
  const RecordsByOffset i_records{args.kinematics, &pairs.first_record[k]};
  const RecordsByOffset j_records{args.kinematics, &pairs.second_record[k]};
  const PartnerPositions<Real> i_position = L::positions(i_records);
  const PartnerPositions<Real> j_position = L::positions(j_records);
  // Separation x_j − x_i under the pair's periodic image.
  const Real dx = j_position.x - i_position.x + L::load(&pairs.shift_x[k]);
  const Real dy = j_position.y - i_position.y;
  const Real dz = j_position.z - i_position.z;
  const Real distance_squared = dx * dx + dy * dy + dz * dz;
  // r_i + r_j from the records, as refresh_coefficients() stores it in
  // PairList::radius_sum for the observers: same operands, same bits, and
  // 8 bytes per pair less to stream.
  const Real radius_sum = i_position.radius + j_position.radius;
  const auto touching = distance_squared < radius_sum * radius_sum;

  // Pairs only within the skin need nothing more, unless the energy budget
  // must see the force of a contact that has just ended: with it tracked, a
  // batch is skipped only if no pair of it touched in the last pass either.
  // The law would then add nothing anywhere: zero forces, zero dissipation,
  // and −½ (F_last + F)·u dt = 0 to the work (sums that start at +0 and so
  // are never −0, on which adding a zero would show), so skipping keeps
  // every bit. gouge-bench shear8k_step/simd_energy, one thread, with the
  // walls skipped alike: 37.97 -> 32.89 ns per grain-step (medians of 5 in
  // one run); every gouge run tracks the budget.
  if (L::none(touching) && (!track_energy || no_last_force<Real>(pairs, k))) {
    if (args.store_results) {
      for (std::size_t lane = 0; lane < L::width; ++lane)
        pairs.results[k + lane] = PairResult{};
    }
    if (args.store_history) {
      L::store(&pairs.spring_x[k], zero);
      L::store(&pairs.spring_y[k], zero);
      L::store(&pairs.spring_z[k], zero);
    }
    if (track_energy) {  // ±0 stored as +0, as the law would
      L::store(&pairs.last_force_x[k], zero);
      L::store(&pairs.last_force_y[k], zero);
      L::store(&pairs.last_force_z[k], zero);
    }
    return false;
  }

  const PartnerMotion<Real> i_motion = L::motion(i_records);
  const PartnerMotion<Real> j_motion = L::motion(j_records);
  const Real distance = sqrt(max(distance_squared, Real(1e-300)));
  const Real inverse_distance = Real(1.0) / distance;
  ContactInput<Real>& in = staged.in;
  in.normal_x = dx * inverse_distance;
  in.normal_y = dy * inverse_distance;
  in.normal_z = dz * inverse_distance;
  in.overlap = radius_sum - distance;
  const Real half_overlap = select(touching, Real(0.5) * in.overlap, zero);

  // u = v_i − v_j + (r_i' ω_i + r_j' ω_j) × n, with lever arms r' = r − δ/2.
  const Real lever_i = i_position.radius - half_overlap;
  const Real lever_j = j_position.radius - half_overlap;
  const Real spin_x = lever_i * i_motion.spin_x + lever_j * j_motion.spin_x;
  const Real spin_y = lever_i * i_motion.spin_y + lever_j * j_motion.spin_y;
  const Real spin_z = lever_i * i_motion.spin_z + lever_j * j_motion.spin_z;
  in.velocity_x =
      i_motion.velocity_x - j_motion.velocity_x + spin_y * in.normal_z - spin_z * in.normal_y;
  in.velocity_y =
      i_motion.velocity_y - j_motion.velocity_y + spin_z * in.normal_x - spin_x * in.normal_z;
  in.velocity_z =
      i_motion.velocity_z - j_motion.velocity_z + spin_x * in.normal_y - spin_y * in.normal_x;
  staged.lever_i = lever_i;
  staged.lever_j = lever_j;
  staged_touching = touching;
  return true;
}

// The pass's second stage for one staged batch: the law, the springs, the
// budget, and the contributions added to the particles' sums.
template <class Real, bool track_energy>
[[gnu::always_inline]] inline void apply_law(const PairPassArguments& args,
                                             const StagedBatch<Real>& staged,
                                             typename StagedBatch<Real>::Mask touching,
                                             std::size_t k, std::size_t begin,
                                             EnergySums<Real>& energy) {
  using L = Lanes<Real>;
  using lane::select;
  PairList& pairs = *args.pairs;
  const ContactInput<Real>& in = staged.in;
  const Real time_step(args.time_step);
  const ContactCoefficients<Real> coefficients =
      load_pair_coefficients<Real>(pairs, *args.materials, k);
  TangentialSpring<Real> spring{L::load(&pairs.spring_x[k]), L::load(&pairs.spring_y[k]),
                                L::load(&pairs.spring_z[k])};

  const ContactOutput<Real> out =
      hertz_mindlin(in, coefficients, spring, Real(args.history_time_step), touching);

  if (args.store_history) {
    L::store(&pairs.spring_x[k], spring.x);
    L::store(&pairs.spring_y[k], spring.y);
    L::store(&pairs.spring_z[k], spring.z);
  }
  // With energy tracked, every pass records each pair's force (the trapezoid's
  // next end); a pass that advances history also accumulates the budget.
  if (track_energy && args.store_history) {
    energy.normal.add(k, begin, out.normal_damping_power * time_step);
    energy.tangential.add(k, begin, out.tangential_damping_power * time_step);
    // −½ (F_last + F) · u dt: the energy the contact takes from the motion this step.
    const Real last_x = L::load(&pairs.last_force_x[k]), last_y = L::load(&pairs.last_force_y[k]),
               last_z = L::load(&pairs.last_force_z[k]);
    const Real power = (last_x + out.force_x) * in.velocity_x +
                       (last_y + out.force_y) * in.velocity_y +
                       (last_z + out.force_z) * in.velocity_z;
    energy.work.subtract(k, begin, Real(0.5) * power * time_step);
  }
  if (track_energy) {
    L::store(&pairs.last_force_x[k], out.force_x);
    L::store(&pairs.last_force_y[k], out.force_y);
    L::store(&pairs.last_force_z[k], out.force_z);
  }
  if (args.store_results) {
    const Real half_overlap = select(touching, Real(0.5) * in.overlap, Real(0.0));
    L::store_results(&pairs.results[k], out.force_x, out.force_y, out.force_z, out.torque_x,
                     out.torque_y, out.torque_z, half_overlap);
  }
  const Contribution<Real> contribution{out.force_x,
                                        out.force_y,
                                        out.force_z,
                                        staged.lever_i * out.torque_x,
                                        staged.lever_i * out.torque_y,
                                        staged.lever_i * out.torque_z,
                                        staged.lever_j * out.torque_x,
                                        staged.lever_j * out.torque_y,
                                        staged.lever_j * out.torque_z};
  // The caller zeroed this block's sums.
  L::add_to_sums(pairs.sums.data(), &pairs.first_sum[k], &pairs.second_sum[k], contribution);
}

// The pass with the energy budget tracked or not, fixed at compile time. The
// run-time test in the first stage's skip, though never true without the
// budget, cost the staged pass 9% (probe as above: 20.5 against 18.7 ns per
// grain), the pass before the split 2% (21.3 against 20.8). gouge-bench
// shear8k_step, both changes, medians of 5 in one run: 28.99 -> 27.50 ns per
// grain-step at one thread (force 24.08 -> 22.56), 21.22 -> 20.21 at two,
// 31.38 -> 29.43 with the budget at one.
template <class Real, bool track_energy>
EnergyFlow pair_pass_tracking(const PairPassArguments& args, std::size_t begin, std::size_t end) {
  constexpr std::size_t width = Lanes<Real>::width;
  EnergySums<Real> energy;
  StagedBatch<Real> staged[staged_batches];
  typename StagedBatch<Real>::Mask touching[staged_batches];
  std::size_t entry[staged_batches];
  for (std::size_t chunk = begin; chunk < end; chunk += staged_batches * width) {
    const std::size_t chunk_end = std::min(end, chunk + staged_batches * width);
    std::size_t count = 0;
    for (std::size_t k = chunk; k < chunk_end; k += width) {
      entry[count] = k;
      count += stage_geometry<Real, track_energy>(args, k, staged[count], touching[count]);
    }
    // In entry order, so that every sum takes its pairs in the same order.
    for (std::size_t b = 0; b < count; ++b)
      apply_law<Real, track_energy>(args, staged[b], touching[b], entry[b], begin, energy);
  }
  return track_energy && args.store_history ? energy.flow() : EnergyFlow{};
}

template <class Real>
EnergyFlow pair_pass(const PairPassArguments& args, std::size_t begin, std::size_t end) {
  return args.track_energy ? pair_pass_tracking<Real, true>(args, begin, end)
                           : pair_pass_tracking<Real, false>(args, begin, end);
}

}  // namespace gouge::detail
