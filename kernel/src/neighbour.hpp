#pragma once
// Neighbour search: a cell list sized to the largest contact distance plus the
// skin, particles sorted by cell for locality, and the half list built from it.

#include <array>
#include <cstdint>
#include <vector>

#include "gouge/boundaries.hpp"
#include "gouge/energy_flow.hpp"
#include "gouge/pairs.hpp"
#include "gouge/particles.hpp"

namespace gouge::detail {

struct CellGrid {
  int count_x = 1, count_y = 1, count_z = 1;
  double origin_x = 0.0, origin_y = 0.0, origin_z = 0.0;                    // m
  double inverse_size_x = 0.0, inverse_size_y = 0.0, inverse_size_z = 0.0;  // 1/m
  bool periodic_x = false;

  std::int64_t cell_count() const { return std::int64_t{count_x} * count_y * count_z; }
  int cell_of(double x, double y, double z) const;
  // x slowest: the particles sorted by cell (spatial_order) then fall into
  // slabs along x, the longest axis of a shear layer, so the threads' slices
  // (Simulation::assign_slices) share only the small y–z faces between slabs.
  int index(int cx, int cy, int cz) const { return (cx * count_y + cy) * count_z + cz; }
  // The inverse of index: {cx, cy, cz}.
  std::array<int, 3> coordinates(int cell) const {
    return {cell / (count_z * count_y), (cell / count_z) % count_y, cell % count_z};
  }
};

// A grid whose cells are at least `cutoff` wide in every direction and, in a
// periodic x, divide the period exactly. Throws std::runtime_error when the
// period is shorter than three cutoffs (minimum image would then be ambiguous).
CellGrid make_grid(const ParticleStore& particles, const Box& box, double cutoff);

// Throws std::invalid_argument naming the smallest id used twice.
void require_unique_ids(const ParticleStore& particles);

// Wraps x positions into [0, length_x) for a periodic box.
void wrap_positions(ParticleStore& particles, const Box& box);

// The permutation that sorts particles by cell, free grains (group < 0) first
// and rigid-group members after them; stable within a cell.
std::vector<std::uint32_t> spatial_order(const ParticleStore& particles, const CellGrid& grid);

// What a neighbour search works in, kept from one rebuild to the next: the
// cell list and each chunk's pairs. Fresh memory is dear (on these machines
// the first touch of a 4 kB page costs about 13 µs), and with buffers made
// anew each time the first rebuilds of a run took 2-4 times as long as later
// ones.
struct SearchScratch {
  std::vector<int> cell;
  std::vector<std::uint32_t> cell_begin, cell_members, fill;
  struct ChunkPairs {  // the first `count` entries are the chunk's pairs
    std::vector<std::int32_t> first, second;
    std::vector<double> shift_x;
    std::size_t count = 0;
    // The candidates of the cell it searches from now (build_half_list).
    std::vector<std::uint32_t> candidates;
    int candidate_cell = -1;
  };
  std::vector<ChunkPairs> found;
  std::vector<std::size_t> chunk_begin;
};

// Fills first, second, shift_x, gather_begin and gather_entries of
// `pairs` with every pair (i < j) closer than r_i + r_j + skin, excluding pairs
// of two rigid-group members. Deterministic and parallel (call inside an arena).
void build_half_list(const ParticleStore& particles, const Box& box, const CellGrid& grid,
                     double skin, PairList& pairs, SearchScratch& scratch);

// |x_j − x_i|² of pair k under its periodic image, m², from the particle arrays.
inline double pair_distance_squared(const PairList& pairs, const ParticleStore& particles,
                                    std::size_t k) {
  const auto i = static_cast<std::size_t>(pairs.first[k]);
  const auto j = static_cast<std::size_t>(pairs.second[k]);
  const double dx = particles.position_x[j] - particles.position_x[i] + pairs.shift_x[k];
  const double dy = particles.position_y[j] - particles.position_y[i];
  const double dz = particles.position_z[j] - particles.position_z[i];
  return dx * dx + dy * dy + dz * dz;
}

// Reorders a fresh half list (sorted by i, no history yet) block by block:
// the pairs whose first particle lies in [grain_bounds[b], grain_bounds[b + 1])
// stay together, those in contact now (d < r_i + r_j) first, then the rest,
// each part still sorted by i. Contacts last many steps, so the force pass
// then meets whole SIMD batches of pairs apart, which it skips (measured on
// shear8k at one thread, medians of 4 in one run: force phase 31.6 -> 27.1 ns
// per grain-step).
// Rebuilds the gather lists. `scratch` holds the permutation and a spare
// buffer per element type, kept for the next rebuild (see SearchScratch).
struct PairOrderScratch {
  std::vector<std::uint32_t> order;
  AlignedVector<std::int32_t> indices;
  AlignedVector<double> shifts;
};
void order_pairs_in_blocks(const ParticleStore& particles,
                           const std::vector<std::size_t>& grain_bounds, PairList& pairs,
                           PairOrderScratch& scratch);

// Fills gather_begin and gather_entries from first and second (n particles).
void build_gather_lists(PairList& pairs, std::size_t n);

// Contact history keyed by the particles' stable ids, so it survives reordering,
// rebuilds, insertion and removal of particles.
struct SavedHistory {
  struct Entry {
    std::int64_t low_id, high_id;      // ids of the pair, low_id < high_id
    double x, y, z;                    // ξ of the low-id particle against the high-id one
    double normal, tangential, work;   // J, the pair's budget from a file of before the totals
    double force_x, force_y, force_z;  // N, last force on the low-id particle (energy tracking)
  };
  AlignedVector<Entry> entries;  // sorted by (low_id, high_id)
  // Where each low id's entries begin, when the ids are dense enough for a
  // table (entries of low id l: [low_begin[l − first_low_id], low_begin[… + 1]));
  // empty otherwise, and then restore_history searches the sorted entries.
  std::int64_t first_low_id = 0;
  std::vector<std::uint32_t> low_begin;
  // The pairs that carry history, and the counting sort's cursors; kept, like
  // entries, for the next rebuild (see SearchScratch).
  AlignedVector<std::uint32_t> kept;
  std::vector<std::uint32_t> fill;
};
// Saves the history of `pairs` into `history`, replacing what it held.
void save_history(const PairList& pairs, const ParticleStore& particles, SavedHistory& history);
// Gives the new pairs their history; returns what the pairs that are gone had
// kept of the budget (files of before the running totals: PairList), summed in
// key order, so the same for any thread count; its wall work is zero.
EnergyFlow restore_history(const SavedHistory& history, PairList& pairs,
                           const ParticleStore& particles);

// Everything a rebuild keeps for the next one.
struct RebuildScratch {
  SavedHistory history;
  SearchScratch search;
  PairOrderScratch pair_order;
};

}  // namespace gouge::detail
