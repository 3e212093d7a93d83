#pragma once
// The half neighbour list as structure of arrays: one entry per pair (i < j by
// index) within r_i + r_j + skin, in the order of the blocks that own their
// first particles (Simulation::assign_slices); within a block, the pairs in
// contact at the build first, then the rest, each part sorted by i
// (detail::order_pairs_in_blocks). Each entry carries its
// precomputed law coefficients, its tangential spring (the contact history),
// where the force pass adds its contribution to the two particles, and, after a
// pass that keeps them, its result.

#include <cstdint>
#include <vector>

#include "gouge/aligned.hpp"

namespace gouge {

// Pairs are padded to a multiple of this many entries with inert entries, so
// every SIMD batch is full and no lane is handled by a scalar remainder loop.
inline constexpr std::size_t pair_padding = 8;
// The periodic image distance of a padding entry, m: far beyond any contact.
inline constexpr double padding_shift = 1e100;

struct alignas(64) PairResult {
  double force_x, force_y, force_z;  // N, force on i (−force on j)
  double torque_x, torque_y,
      torque_z;  // N, n × F_t; torque on i is (r_i − δ/2)(n × F_t), on j (r_j − δ/2)(n × F_t)
  double half_overlap;  // δ/2, m (0 when apart)
  double unused;
};

// What the pair pass adds up for one particle (or one cross slot, below): the
// sums of its pairs' forces and torques. One cache line, so a pair adds its
// contribution with one load, one add and one store of 8 doubles.
struct alignas(64) ParticleSum {
  double force_x, force_y, force_z;     // N
  double torque_x, torque_y, torque_z;  // N·m
  double unused[2];
};

// The sum `offset` bytes into `sums` (PairList::first_sum, second_sum).
inline ParticleSum& sum_at(ParticleSum* sums, std::uint32_t offset) {
  return *reinterpret_cast<ParticleSum*>(reinterpret_cast<char*>(sums) + offset);
}

// The index padding entries refer to: the last of n particles (0 when there are none).
inline std::int32_t last_particle(std::size_t n) {
  return n == 0 ? 0 : static_cast<std::int32_t>(n - 1);
}

struct PairList {
  std::size_t count = 0;  // real pairs; arrays are padded beyond it
  // Particle indices i < j, 32 bits.
  AlignedVector<std::int32_t> first, second;
  // The same particles as byte offsets into the pair pass's per-particle
  // records (index × the record's 96 bytes), which the pass streams every step
  // instead of `first` and `second`: an index cost two instructions more per
  // record, 32 per batch of eight pairs. Set with the sums' slots
  // (Simulation::assign_slices), so valid from then to the next change of the
  // particles, which always makes a rebuild due before the next pass.
  AlignedVector<std::uint32_t> first_record, second_record;
  // Periodic image: x_j − x_i + shift_x is the minimum image, m. One byte per
  // pair instead (an index into a table of 0, ±L and padding_shift, read by a
  // permute) was 1% faster at 16 tiles and 2% slower on shear8k (split probe,
  // one thread, 2026-12-18), so the pass streams the doubles.
  AlignedVector<double> shift_x;
  // Coefficients (ContactCoefficients) and the contact distance r_i + r_j.
  AlignedVector<double> radius_sum, stiffness, damping, tangential_stiffness_ratio,
      tangential_damping_ratio, friction;
  // The pair's materials, a·M + b for materials a (of i) and b (of j) of M: the
  // coefficients that depend on the materials alone (tangential ratios,
  // friction) come from a table by it (detail::MaterialPairTable) when there
  // are few material pairs, one byte per pair to stream instead of 24. Written
  // only when the table is in use (at most eight material pairs); all zero otherwise.
  AlignedVector<std::uint8_t> material_pair;
  // Tangential spring ξ of i against j, m. Zero when the pair is apart.
  AlignedVector<double> spring_x, spring_y, spring_z;
  // Energy budget of this pair as files written before the running totals
  // kept it, J (carried across rebuilds like the springs, joining the totals
  // when the pair leaves; zero in runs since, whose passes add the flows to
  // Simulation's totals instead): dissipated by normal and by tangential
  // damping, and the work the contact force took from the relative motion,
  // −∫ F·u dt by the trapezoid rule in F, which is what velocity Verlet's
  // kinetic energy actually loses to it.
  AlignedVector<double> dissipated_normal, dissipated_tangential, contact_work;
  // With energy tracked: the force on i of the last pass, N (the trapezoid's other end).
  AlignedVector<double> last_force_x, last_force_y, last_force_z;
  // Results of the force pass, one cache line per pair, for the observers
  // that read single contacts; written only by passes that keep them
  // (Simulation::PairResults, Simulation::pair_results_current()).
  AlignedVector<PairResult> results;

  // Where the pair pass adds each pair's two contributions (Newton's third
  // law: +F on i, −F on j): slots of `sums`. The pairs are cut into blocks
  // that do not depend on the thread count (Simulation::assign_slices); a
  // contribution to a particle of the pair's own block goes straight to that
  // particle's sum (slot = particle), one to a particle of another block to
  // the block's cross slot for that particle (slot ≥ particle count), which
  // only this block's pairs write. Padding entries point at the last sum, a
  // sink nobody reads. So no two threads write one sum, and every sum is added
  // up in pair order. Stored as byte offsets, slot × sizeof(ParticleSum)
  // (sum_at()), which the pass adds to the array's address as they are: 64 is
  // beyond the scale an x86 address takes, so a slot cost a shift more per sum.
  AlignedVector<std::uint32_t> first_sum, second_sum;
  // Particles, then cross slots, then the sink: scratch of the force pass (after
  // an AVX-512 gather a grain's own sum may hold its cross slots folded in).
  AlignedVector<ParticleSum> sums;
  // Particle p's cross slots (slot numbers, not byte offsets) are
  // cross_sums[cross_begin[p] … cross_begin[p+1]),
  // one per block that adds to it, in slot order (by each block's first pair
  // that does); the gather adds them to the particle's own sum.
  AlignedVector<std::uint32_t> cross_begin, cross_sums;

  // Each particle's pairs, for the per-particle observers (stress, potential
  // energy, the breakage pass): particle p's entries are
  // gather_entries[gather_begin[p] … gather_begin[p+1]), each 2k + role for pair k
  // (role 0: p is i, 1: p is j); first its i entries, then its j entries, each
  // in pair order.
  AlignedVector<std::uint32_t> gather_begin, gather_entries;

  std::size_t padded_count() const { return first.size(); }
  // Allocates padded arrays and resets the padding, which pairs padding_particle
  // with a far image of itself (the last particle: see pairs.cpp).
  void resize(std::size_t real_count, std::int32_t padding_particle);
};

// The free grains that may touch one planar wall before the next rebuild: at
// the last build, within the skin of the wall's plane (Simulation::
// assign_wall_candidates). Until the next rebuild no grain moves more than
// half the skin and the wall not more than half the skin along its normal, so
// no other grain can reach it. The pair pass evaluates the wall law on these
// alone, in SIMD batches, after each block's pairs.
struct WallCandidates {
  // Block b's candidates are entries [block_begin[b], block_begin[b + 1]), a
  // whole number of SIMD batches; those from block_real_end[b] on are padding
  // (copies of a real entry, whose lanes write nothing).
  AlignedVector<std::int32_t> particle;
  // The wall law's coefficients against each candidate (ContactCoefficients).
  AlignedVector<double> stiffness, damping, tangential_stiffness_ratio, tangential_damping_ratio,
      friction;
  std::vector<std::size_t> block_begin, block_real_end;
};

}  // namespace gouge
