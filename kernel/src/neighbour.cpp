#include "neighbour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace gouge::detail {

namespace {

// Cells along an open axis spanning [low, high].
int open_axis_cells(double low, double high, double cutoff) {
  return std::max(1, static_cast<int>((high - low) / cutoff) + 1);
}

int clamp_cell(double coordinate, double origin, double inverse_size, int count) {
  const int cell = static_cast<int>((coordinate - origin) * inverse_size);
  return std::clamp(cell, 0, count - 1);
}

}  // namespace

int CellGrid::cell_of(double x, double y, double z) const {
  const int cx = clamp_cell(x, origin_x, inverse_size_x, count_x);
  const int cy = clamp_cell(y, origin_y, inverse_size_y, count_y);
  const int cz = clamp_cell(z, origin_z, inverse_size_z, count_z);
  return index(cx, cy, cz);
}

CellGrid make_grid(const ParticleStore& particles, const Box& box, double cutoff) {
  CellGrid grid;
  const std::size_t n = particles.size();
  if (n == 0) return grid;
  const auto [min_x, max_x] =
      std::minmax_element(particles.position_x.begin(), particles.position_x.end());
  const auto [min_y, max_y] =
      std::minmax_element(particles.position_y.begin(), particles.position_y.end());
  const auto [min_z, max_z] =
      std::minmax_element(particles.position_z.begin(), particles.position_z.end());

  grid.periodic_x = box.periodic_x;
  double size_x = cutoff;
  if (box.periodic_x) {
    grid.count_x = static_cast<int>(box.length_x / cutoff);
    if (grid.count_x < 3) {
      throw std::runtime_error(
          "periodic length_x = " + std::to_string(box.length_x) +
          " m is shorter than three contact cut-offs (3 x " + std::to_string(cutoff) +
          " m: largest diameter plus skin); enlarge the period or shrink the grains");
    }
    size_x = box.length_x / grid.count_x;
    grid.origin_x = 0.0;
  } else {
    grid.count_x = open_axis_cells(*min_x, *max_x, cutoff);
    grid.origin_x = *min_x;
  }
  grid.count_y = open_axis_cells(*min_y, *max_y, cutoff);
  grid.count_z = open_axis_cells(*min_z, *max_z, cutoff);
  grid.origin_y = *min_y;
  grid.origin_z = *min_z;
  double size_y = cutoff, size_z = cutoff;

  // A particle far from the rest must not make the grid huge: cells may be
  // larger than the cut-off (still correct), so coarsen y and z until the grid
  // has at most a few cells per particle.
  const std::int64_t limit = 8 * static_cast<std::int64_t>(n) + 64;
  while (grid.cell_count() > limit) {
    size_y *= 2.0;
    size_z *= 2.0;
    grid.count_y = open_axis_cells(*min_y, *max_y, size_y);
    grid.count_z = open_axis_cells(*min_z, *max_z, size_z);
    if (!box.periodic_x && grid.cell_count() > limit) {
      size_x *= 2.0;
      grid.count_x = open_axis_cells(*min_x, *max_x, size_x);
    }
  }
  grid.inverse_size_x = 1.0 / size_x;
  grid.inverse_size_y = 1.0 / size_y;
  grid.inverse_size_z = 1.0 / size_z;
  return grid;
}

void require_unique_ids(const ParticleStore& particles) {
  const auto& id = particles.id;
  if (id.empty()) return;
  // Ids dense enough (the usual case: given in order, and breakage appends):
  // one flag per id in their range instead of a sort, at every rebuild
  // (shear8k, 8726 ids: the sort was about 6% of a rebuild).
  const auto [lowest, highest] = std::minmax_element(id.begin(), id.end());
  const auto span = static_cast<std::uint64_t>(*highest) - static_cast<std::uint64_t>(*lowest);
  if (span < 4 * static_cast<std::uint64_t>(id.size())) {
    std::vector<std::uint8_t> seen(span + 1, 0);
    bool repeated = false;
    for (const std::int64_t value : id) {
      std::uint8_t& flag =
          seen[static_cast<std::uint64_t>(value) - static_cast<std::uint64_t>(*lowest)];
      repeated = repeated || flag != 0;
      flag = 1;
    }
    if (!repeated) return;
  }
  // Sparse ids, or a repeat: sorted, so that the message names the smallest repeated id.
  std::vector<std::int64_t> ids(id.begin(), id.end());
  std::sort(ids.begin(), ids.end());
  const auto twice = std::adjacent_find(ids.begin(), ids.end());
  if (twice != ids.end())
    throw std::invalid_argument("particle id = " + std::to_string(*twice) + " is used twice");
}

void wrap_positions(ParticleStore& particles, const Box& box) {
  if (!box.periodic_x) return;
  const double length = box.length_x;
  for (double& x : particles.position_x) {
    if (x >= 0.0 && x < length) continue;  // the usual case leaves the value bitwise untouched
    x -= length * std::floor(x / length);
    if (x >= length) x -= length;  // rounding of the line above
  }
}

std::vector<std::uint32_t> spatial_order(const ParticleStore& particles, const CellGrid& grid) {
  const std::size_t n = particles.size();
  const std::int64_t cells = grid.cell_count();
  std::vector<std::int64_t> key(n);
  for (std::size_t p = 0; p < n; ++p) {
    const std::int64_t cell =
        grid.cell_of(particles.position_x[p], particles.position_y[p], particles.position_z[p]);
    key[p] = (particles.group[p] >= 0 ? cells : 0) + cell;
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

void build_half_list(const ParticleStore& particles, const Box& box, const CellGrid& grid,
                     double skin, PairList& pairs, SearchScratch& scratch) {
  const std::size_t n = particles.size();
  const std::int64_t cells = grid.cell_count();

  // Cell list by counting sort; members of a cell stay in index order.
  std::vector<int>& cell = scratch.cell;
  std::vector<std::uint32_t>& cell_begin = scratch.cell_begin;
  std::vector<std::uint32_t>& cell_members = scratch.cell_members;
  cell.resize(n);
  cell_begin.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (std::size_t p = 0; p < n; ++p) {
    cell[p] =
        grid.cell_of(particles.position_x[p], particles.position_y[p], particles.position_z[p]);
    ++cell_begin[static_cast<std::size_t>(cell[p]) + 1];
  }
  std::partial_sum(cell_begin.begin(), cell_begin.end(), cell_begin.begin());
  cell_members.resize(n);
  scratch.fill.assign(cell_begin.begin(), cell_begin.end() - 1);
  for (std::size_t p = 0; p < n; ++p)
    cell_members[scratch.fill[static_cast<std::size_t>(cell[p])]++] = static_cast<std::uint32_t>(p);

  const double length = box.length_x;
  const double half_length = 0.5 * length;
  const bool periodic = box.periodic_x;
  const std::uint32_t* const members = cell_members.data();
  // The candidates of the particles of i's cell from `floor` = i on: in stencil
  // order (z, then y, then x offsets, as the list has always been ordered), each
  // cell's members above `floor`, in index order. Its particles j > i are i's
  // partners to test, so one flat list serves all of the cell's particles that
  // follow i in the chunk. Walking the 27 cells for every particle instead,
  // in loops of two or three members whose ends the branch predictor could
  // not learn, the search took 1.24-1.39 times as long on shear8k (one
  // thread; medians of two runs of 5 and 6 alternating probes, each the mean
  // of 40 rebuilds; the same pairs in the same order). Measured and not kept
  // (one thread, medians of 30 rebuilds): the candidates' positions copied
  // into the list beside their indices, 1.50 -> 1.89 ms a search; the test
  // below in AVX-512 lanes with gathered positions and compressed stores,
  // 1.52 -> 1.25 ms, 0.3% of a shear8k step at one rebuild in 450 steps.
  const auto list_candidates = [&](std::size_t floor, SearchScratch::ChunkPairs& mine) {
    std::vector<std::uint32_t>& candidates = mine.candidates;
    candidates.clear();
    const auto [cx, cy, cz] = grid.coordinates(cell[floor]);
    for (int oz = -1; oz <= 1; ++oz) {
      const int z = cz + oz;
      if (z < 0 || z >= grid.count_z) continue;
      for (int oy = -1; oy <= 1; ++oy) {
        const int y = cy + oy;
        if (y < 0 || y >= grid.count_y) continue;
        for (int ox = -1; ox <= 1; ++ox) {
          int x = cx + ox;
          if (x < 0 || x >= grid.count_x) {
            if (!periodic) continue;
            x += x < 0 ? grid.count_x : -grid.count_x;
          }
          const std::size_t c = static_cast<std::size_t>(grid.index(x, y, z));
          // A cell's members are in index order (the counting sort above), so
          // those above `floor` are a tail: none in most cells of lower index
          // than i's own (the grains are in cell order, the plate spheres after
          // them all), all in most of higher index.
          const std::uint32_t* m = members + cell_begin[c];
          const std::uint32_t* const members_end = members + cell_begin[c + 1];
          if (m == members_end || members_end[-1] <= floor) continue;
          while (*m <= floor)
            ++m;
          candidates.insert(candidates.end(), m, members_end);
        }
      }
    }
    mine.candidate_cell = cell[floor];
  };
  // Appends to `mine` every partner j > i of particle i within reach, in
  // stencil and cell order. Branch-free: every candidate is written and kept
  // (count advanced) only if it qualifies, since whether a candidate is within
  // reach follows no pattern the branch predictor could learn.
  const auto add_partners = [&](std::size_t i, SearchScratch::ChunkPairs& mine) {
    if (cell[i] != mine.candidate_cell) list_candidates(i, mine);
    const std::vector<std::uint32_t>& candidates = mine.candidates;
    const std::size_t room = mine.count + candidates.size();
    if (room > mine.second.size()) {
      mine.first.resize(2 * room);
      mine.second.resize(2 * room);
      mine.shift_x.resize(2 * room);
    }
    std::int32_t* const first = mine.first.data();
    std::int32_t* const second = mine.second.data();
    double* const shift_x = mine.shift_x.data();
    std::size_t count = mine.count;
    const double xi = particles.position_x[i], yi = particles.position_y[i],
                 zi = particles.position_z[i];
    const double ri = particles.radius[i];
    const bool member_i = particles.group[i] >= 0;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const std::size_t j = candidates[k];
      const double raw_dx = particles.position_x[j] - xi;
      const double shift = !periodic               ? 0.0
                           : raw_dx > half_length  ? -length
                           : raw_dx < -half_length ? length
                                                   : 0.0;
      const double dx = raw_dx + shift;
      const double dy = particles.position_y[j] - yi, dz = particles.position_z[j] - zi;
      const double reach = ri + particles.radius[j] + skin;
      // Partners above i only (the list's members above its first particle),
      // and rigid members never meet each other.
      const bool keep = (j > i) & !(member_i & (particles.group[j] >= 0)) &
                        (dx * dx + dy * dy + dz * dz < reach * reach);
      first[count] = static_cast<std::int32_t>(i);
      second[count] = static_cast<std::int32_t>(j);
      shift_x[count] = shift;
      count += keep ? 1 : 0;
    }
    mine.count = count;
  };

  // One search per particle: each fixed chunk of particles lists its pairs in
  // its own buffer, then the buffers are joined in chunk order, so the result
  // does not depend on how TBB schedules the chunks (and the search, the
  // rebuild's largest part, is not run twice to count and then fill).
  constexpr std::size_t chunk_particles = 256;
  const std::size_t chunks = (n + chunk_particles - 1) / chunk_particles;
  std::vector<SearchScratch::ChunkPairs>& found = scratch.found;
  if (found.size() < chunks) found.resize(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t chunk) {
    SearchScratch::ChunkPairs& mine = found[chunk];
    mine.count = 0;
    mine.candidate_cell = -1;  // the list of an earlier search is not this one's
    const std::size_t end = std::min(n, (chunk + 1) * chunk_particles);
    for (std::size_t i = chunk * chunk_particles; i < end; ++i)
      add_partners(i, mine);
  });
  std::vector<std::size_t>& chunk_begin = scratch.chunk_begin;
  chunk_begin.assign(chunks + 1, 0);
  for (std::size_t chunk = 0; chunk < chunks; ++chunk)
    chunk_begin[chunk + 1] = chunk_begin[chunk] + found[chunk].count;
  pairs.resize(chunk_begin[chunks], last_particle(n));
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t chunk) {
    const SearchScratch::ChunkPairs& mine = found[chunk];
    const auto at = static_cast<std::ptrdiff_t>(chunk_begin[chunk]);
    const auto count = static_cast<std::ptrdiff_t>(mine.count);
    std::copy(mine.first.begin(), mine.first.begin() + count, pairs.first.begin() + at);
    std::copy(mine.second.begin(), mine.second.begin() + count, pairs.second.begin() + at);
    std::copy(mine.shift_x.begin(), mine.shift_x.begin() + count, pairs.shift_x.begin() + at);
  });
  build_gather_lists(pairs, n);
}

void order_pairs_in_blocks(const ParticleStore& particles,
                           const std::vector<std::size_t>& grain_bounds, PairList& pairs,
                           PairOrderScratch& scratch) {
  const std::size_t count = pairs.count;
  const auto in_contact = [&](std::size_t k) {
    const double reach = particles.radius[static_cast<std::size_t>(pairs.first[k])] +
                         particles.radius[static_cast<std::size_t>(pairs.second[k])];
    return pair_distance_squared(pairs, particles, k) < reach * reach;
  };
  std::vector<std::uint32_t>& order = scratch.order;
  order.resize(count);
  std::iota(order.begin(), order.end(), 0u);
  // Blocks follow each other in the list (sorted by i); the last block also
  // takes any pair whose first particle is a member (none: members never pair
  // with each other and sort after the grains).
  std::size_t begin = 0;
  for (std::size_t b = 1; b < grain_bounds.size(); ++b) {
    std::size_t end = begin;
    if (b + 1 == grain_bounds.size()) {
      end = count;
    } else {
      while (end < count && static_cast<std::size_t>(pairs.first[end]) < grain_bounds[b])
        ++end;
    }
    std::stable_partition(order.begin() + static_cast<std::ptrdiff_t>(begin),
                          order.begin() + static_cast<std::ptrdiff_t>(end),
                          [&](std::uint32_t k) { return in_contact(k); });
    begin = end;
  }
  // The real pairs reordered, the padding kept.
  permute_through(pairs.first, order, scratch.indices);
  permute_through(pairs.second, order, scratch.indices);
  permute_through(pairs.shift_x, order, scratch.shifts);
  build_gather_lists(pairs, particles.size());
}

void build_gather_lists(PairList& pairs, std::size_t n) {
  // Each particle's pairs for the gather, in one list: first those where it is
  // i (pair order), then those where it is j (pair order); entry = 2k + role.
  std::vector<std::uint32_t> entries_of(n, 0);
  for (std::size_t k = 0; k < pairs.count; ++k) {
    ++entries_of[static_cast<std::size_t>(pairs.first[k])];
    ++entries_of[static_cast<std::size_t>(pairs.second[k])];
  }
  pairs.gather_begin.assign(n + 1, 0);
  std::partial_sum(entries_of.begin(), entries_of.end(), pairs.gather_begin.begin() + 1);
  assign_with_room(pairs.gather_entries, 2 * pairs.count, 0u);
  std::vector<std::uint32_t> fill(pairs.gather_begin.begin(), pairs.gather_begin.end() - 1);
  for (std::size_t k = 0; k < pairs.count; ++k)
    pairs.gather_entries[fill[static_cast<std::size_t>(pairs.first[k])]++] =
        static_cast<std::uint32_t>(2 * k);
  for (std::size_t k = 0; k < pairs.count; ++k)
    pairs.gather_entries[fill[static_cast<std::size_t>(pairs.second[k])]++] =
        static_cast<std::uint32_t>(2 * k + 1);
}

namespace {

// The order of the saved entries: by low id, then high id.
std::pair<std::int64_t, std::int64_t> history_key(const SavedHistory::Entry& entry) {
  return {entry.low_id, entry.high_id};
}

}  // namespace

void save_history(const PairList& pairs, const ParticleStore& particles, SavedHistory& history) {
  using Entry = SavedHistory::Entry;
  history.low_begin.clear();
  history.first_low_id = 0;
  // The pairs with something to keep, and the range of their low ids.
  AlignedVector<std::uint32_t>& kept = history.kept;
  assign_with_room(kept, pairs.count, 0u);
  std::size_t count = 0;
  std::int64_t lowest = std::numeric_limits<std::int64_t>::max();
  std::int64_t highest = std::numeric_limits<std::int64_t>::min();
  const auto ids_of = [&](std::size_t k) {
    return std::pair{particles.id[static_cast<std::size_t>(pairs.first[k])],
                     particles.id[static_cast<std::size_t>(pairs.second[k])]};
  };
  for (std::size_t k = 0; k < pairs.count; ++k) {
    if (pairs.spring_x[k] == 0.0 && pairs.spring_y[k] == 0.0 && pairs.spring_z[k] == 0.0 &&
        pairs.dissipated_normal[k] == 0.0 && pairs.dissipated_tangential[k] == 0.0 &&
        pairs.contact_work[k] == 0.0 && pairs.last_force_x[k] == 0.0 &&
        pairs.last_force_y[k] == 0.0 && pairs.last_force_z[k] == 0.0)
      continue;
    kept[count++] = static_cast<std::uint32_t>(k);
    const auto [a, b] = ids_of(k);
    lowest = std::min(lowest, std::min(a, b));
    highest = std::max(highest, std::min(a, b));
  }
  // Pair k's entry. ξ and the force are i's, against j: seen from the other
  // side they change sign.
  const auto entry_of = [&](std::size_t k) {
    const auto [a, b] = ids_of(k);
    const double sign = a < b ? 1.0 : -1.0;
    return Entry{std::min(a, b),
                 std::max(a, b),
                 sign * pairs.spring_x[k],
                 sign * pairs.spring_y[k],
                 sign * pairs.spring_z[k],
                 pairs.dissipated_normal[k],
                 pairs.dissipated_tangential[k],
                 pairs.contact_work[k],
                 sign * pairs.last_force_x[k],
                 sign * pairs.last_force_y[k],
                 sign * pairs.last_force_z[k]};
  };
  const auto by_key = [](const Entry& l, const Entry& r) {
    return history_key(l) < history_key(r);
  };
  // Written in place, not grown entry by entry: fresh memory is dear (on these
  // machines the first touch of a 4 kB page costs about 13 µs), and a growing
  // list and a second, sorted copy touched three times what the entries need
  // (the first rebuild with springs at 128k grains spent 279 ms here, now 76;
  // at shear8k 17 ms, now 6-8).
  assign_with_room(history.entries, count, Entry{});
  if (count == 0) return;
  const auto span = static_cast<std::uint64_t>(highest) - static_cast<std::uint64_t>(lowest) + 1;
  if (span > 4 * count + 1024) {
    for (std::size_t e = 0; e < count; ++e)
      history.entries[e] = entry_of(kept[e]);
    std::sort(history.entries.begin(), history.entries.end(), by_key);
    return;
  }
  // Ids dense enough (the usual case: ids are given in order, and breakage
  // appends): a counting sort by low id, each entry written straight to its
  // place, then each low id's few entries by high id, the same order as one
  // sort by key and a table for the lookup.
  history.first_low_id = lowest;
  std::vector<std::uint32_t>& begin = history.low_begin;
  begin.assign(span + 1, 0);
  const auto low_slot = [&](std::size_t k) {
    const auto [a, b] = ids_of(k);
    return static_cast<std::size_t>(std::min(a, b) - lowest);
  };
  for (std::size_t e = 0; e < count; ++e)
    ++begin[low_slot(kept[e]) + 1];
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
  history.fill.assign(begin.begin(), begin.end() - 1);
  for (std::size_t e = 0; e < count; ++e) {
    const std::size_t k = kept[e];
    history.entries[history.fill[low_slot(k)]++] = entry_of(k);
  }
  for (std::size_t l = 0; l < span; ++l)
    std::sort(history.entries.begin() + begin[l], history.entries.begin() + begin[l + 1], by_key);
}

namespace {

// The saved entry of pair (low, high), or null.
const SavedHistory::Entry* find_entry(const SavedHistory& history, std::int64_t low,
                                      std::int64_t high) {
  const auto& entries = history.entries;
  if (!history.low_begin.empty()) {
    const auto l =
        static_cast<std::uint64_t>(low) - static_cast<std::uint64_t>(history.first_low_id);
    if (low < history.first_low_id || l + 1 >= history.low_begin.size()) return nullptr;
    for (std::uint32_t e = history.low_begin[l]; e < history.low_begin[l + 1]; ++e)
      if (entries[e].high_id == high) return &entries[e];
    return nullptr;
  }
  const auto found = std::lower_bound(
      entries.begin(), entries.end(), std::pair{low, high},
      [](const SavedHistory::Entry& e, const std::pair<std::int64_t, std::int64_t>& key) {
        return history_key(e) < key;
      });
  if (found == entries.end() || found->low_id != low || found->high_id != high) return nullptr;
  return &*found;
}

}  // namespace

EnergyFlow restore_history(const SavedHistory& history, PairList& pairs,
                           const ParticleStore& particles) {
  EnergyFlow retired;
  if (history.entries.empty()) return retired;
  // Each entry matches at most one new pair (keys are unique), so the flags
  // are written without races.
  std::vector<std::uint8_t> matched(history.entries.size(), 0);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, pairs.count, 1024),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t k = range.begin(); k < range.end(); ++k) {
          const std::int64_t a = particles.id[static_cast<std::size_t>(pairs.first[k])];
          const std::int64_t b = particles.id[static_cast<std::size_t>(pairs.second[k])];
          const std::int64_t low = std::min(a, b), high = std::max(a, b);
          const SavedHistory::Entry* found = find_entry(history, low, high);
          if (found == nullptr) continue;
          matched[static_cast<std::size_t>(found - history.entries.data())] = 1;
          const double sign = a < b ? 1.0 : -1.0;
          pairs.spring_x[k] = sign * found->x;
          pairs.spring_y[k] = sign * found->y;
          pairs.spring_z[k] = sign * found->z;
          pairs.dissipated_normal[k] = found->normal;
          pairs.dissipated_tangential[k] = found->tangential;
          pairs.contact_work[k] = found->work;
          pairs.last_force_x[k] = sign * found->force_x;
          pairs.last_force_y[k] = sign * found->force_y;
          pairs.last_force_z[k] = sign * found->force_z;
        }
      });
  for (std::size_t e = 0; e < history.entries.size(); ++e) {
    if (matched[e] != 0) continue;
    retired.normal += history.entries[e].normal;
    retired.tangential += history.entries[e].tangential;
    retired.work += history.entries[e].work;
  }
  return retired;
}

}  // namespace gouge::detail
