// Who computes what: the blocks (cut by the particles and their pairs, never by
// the thread count) that fix the
// order of every force sum, the threads' slices (runs of whole blocks), and
// where the pair pass adds each pair's two contributions.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "gouge/simulation.hpp"
#include "kinematics.hpp"
#include "thread_arena.hpp"

namespace gouge {

namespace {

// Free grains per block, at least: blocks are a power of two in number, so
// that 1, 2, 4, … threads start with equal shares (the thread balance may then
// move blocks, thread_balance.hpp). Smaller blocks mean more pairs
// across blocks, whose j (or i) contribution takes the cross-slot detour.
// Since the gather runs inside the force pass, 512 beats 256 (gouge-bench
// shear8k, fastest of 7 interleaved: 40.5 -> 38.4 ns per grain-step at one
// thread, two unchanged; 1024 no better). Measured again with one cross slot
// per block and particle (2026-12-18, per-step medians, alternating): 256 gave
// the thread balance a finer cut, which helped while one core ran slower than
// the other, but cost one thread 1.6% (23.80 against 23.42, six runs, CPU 0)
// and two threads 3% with the cores close (13.88/13.56/13.38 against
// 13.24/13.29/13.02), and nothing with them far apart.
constexpr std::size_t grains_per_block = 512;
constexpr std::size_t largest_block_count = 64;
// Particles per aligned group whose per-particle array entries share a cache line.
constexpr std::size_t late_group = 8;

std::size_t block_count(std::size_t free_grains) {
  std::size_t count = 1;
  while (2 * count <= largest_block_count && 2 * count * grains_per_block <= free_grains)
    count *= 2;
  return count;
}

// Blocks per thread in proportion to its share (finite, >= 0, not all 0; no
// shares: `threads` equal ones), by largest remainder (ties to the lower
// thread). The shares are scaled by the largest first, so that no sum or
// product of them overflows.
std::vector<std::size_t> blocks_by_share(std::size_t blocks, std::vector<double> shares,
                                         std::size_t threads) {
  if (shares.empty()) shares.assign(threads, 1.0);
  const double largest_share = *std::max_element(shares.begin(), shares.end());
  double total = 0.0;
  for (double share : shares)
    total += share / largest_share;
  std::vector<std::size_t> counts(shares.size(), 0);
  std::vector<double> remainder(shares.size(), 0.0);
  std::size_t given = 0;
  for (std::size_t t = 0; t < shares.size(); ++t) {
    const double exact = static_cast<double>(blocks) * (shares[t] / largest_share / total);
    counts[t] = static_cast<std::size_t>(exact);
    remainder[t] = exact - static_cast<double>(counts[t]);
    given += counts[t];
  }
  for (; given < blocks; ++given) {
    const auto largest = std::max_element(remainder.begin(), remainder.end());
    ++counts[static_cast<std::size_t>(largest - remainder.begin())];
    *largest = -1.0;
  }
  return counts;
}

// How often the threads' cut is reconsidered, in steps (thread_balance.hpp).
constexpr int balance_interval = 64;

}  // namespace

std::vector<std::size_t> Simulation::block_grain_bounds() const {
  // Equal work per block: each particle costs about its gather entries (its
  // pairs as i and as j) plus one for its integration. The grains are split by
  // that work.
  const std::size_t n = particles_.size();
  const std::size_t free_count = std::min(free_count_, n);
  const std::size_t count = block_count(free_count);
  const bool built = pairs_.gather_begin.size() == n + 1;
  const auto work_before = [&](std::size_t q) -> double {
    return static_cast<double>(q) + (built ? static_cast<double>(pairs_.gather_begin[q]) : 0.0);
  };
  std::vector<std::size_t> bounds(count + 1, free_count);
  bounds[0] = 0;
  std::size_t q = 0;
  for (std::size_t b = 1; b < count; ++b) {
    const double target =
        work_before(free_count) * static_cast<double>(b) / static_cast<double>(count);
    while (q < free_count && work_before(q) < target)
      ++q;
    bounds[b] = q;
  }
  return bounds;
}

void Simulation::assign_slices() {
  // The members (the plates) are split in the same proportion as the grains,
  // which puts the plate spheres of a block next to its grains (both runs are
  // in x order), so few pairs cross blocks.
  const std::size_t n = particles_.size();
  const std::size_t free_count = std::min(free_count_, n);
  const std::size_t members = n - free_count;
  const std::vector<std::size_t> free_bounds = block_grain_bounds();
  const std::size_t count = free_bounds.size() - 1;
  const bool built = pairs_.gather_begin.size() == n + 1;
  // A block's pairs are those whose first particle it owns (the pair list
  // holds them together, detail::order_pairs_in_blocks), rounded to whole SIMD
  // batches; the few pairs of the next block that the rounding gives it add
  // their i part through a cross slot.
  const std::size_t real_pairs = built ? pairs_.count : 0;
  std::vector<std::size_t> first_before(n + 1, 0);  // pairs whose first particle is below p
  for (std::size_t k = 0; k < real_pairs; ++k)
    ++first_before[static_cast<std::size_t>(pairs_.first[k]) + 1];
  for (std::size_t p = 0; p < n; ++p)
    first_before[p + 1] += first_before[p];
  const auto first_pair_of = [&](std::size_t particle) -> std::size_t {
    return std::min(pairs_.padded_count(),
                    (first_before[particle] + pair_padding - 1) / pair_padding * pair_padding);
  };
  blocks_.assign(count, Slice{});
  block_energy_.assign(count, {});
  std::size_t member = free_count, pair = 0;
  for (std::size_t b = 0; b < count; ++b) {
    Slice& block = blocks_[b];
    block.free_begin = free_bounds[b];
    block.free_end = free_bounds[b + 1];
    block.member_begin = member;
    member = b + 1 == count
                 ? n
                 : free_count + (free_count == 0 ? members * (b + 1) / count
                                                 : members * free_bounds[b + 1] / free_count);
    block.member_end = member;
    block.pair_begin = pair;
    pair = b + 1 == count ? (built ? pairs_.padded_count() : 0) : first_pair_of(free_bounds[b + 1]);
    block.pair_end = pair;
    block.block_begin = b;
    block.block_end = b + 1;
  }

  // Where each pair's contributions go: its own block's particles directly,
  // any other particle through the block's cross slot for it, one per block
  // and particle, numbered in the order of the block's first pair that adds
  // to it (the pair pass adds a block's pairs into it in pair order).
  std::vector<std::uint32_t> owner(n, 0);
  for (std::size_t b = 0; b < count; ++b) {
    std::fill(owner.begin() + static_cast<std::ptrdiff_t>(blocks_[b].free_begin),
              owner.begin() + static_cast<std::ptrdiff_t>(blocks_[b].free_end),
              static_cast<std::uint32_t>(b));
    std::fill(owner.begin() + static_cast<std::ptrdiff_t>(blocks_[b].member_begin),
              owner.begin() + static_cast<std::ptrdiff_t>(blocks_[b].member_end),
              static_cast<std::uint32_t>(b));
  }
  const std::size_t padded = built ? pairs_.padded_count() : 0;
  assign_with_room(pairs_.first_sum, padded, 0u);
  assign_with_room(pairs_.second_sum, padded, 0u);
  std::vector<std::uint32_t> slot_particle;  // the particle each cross slot belongs to
  // One slot per block and particle, not one per pair: on shear8k 700 slots
  // instead of 1549, so fewer lines to zero, to gather and, where the blocks
  // of two threads meet, to fetch from the other core. A particle's latest
  // slot is block b's if it lies in b's range, which starts at cross_begin.
  std::vector<std::uint32_t> slot_of(n, 0);  // each particle's latest cross slot (0: none)
  const auto target = [&](std::size_t particle, std::size_t b) -> std::uint32_t {
    if (owner[particle] == b) return static_cast<std::uint32_t>(particle);
    if (slot_of[particle] < blocks_[b].cross_begin) {
      slot_of[particle] = static_cast<std::uint32_t>(n + slot_particle.size());
      slot_particle.push_back(static_cast<std::uint32_t>(particle));
    }
    return slot_of[particle];
  };
  std::vector<std::uint32_t>& slot_block = cross_slot_block_;
  slot_block.clear();
  for (std::size_t b = 0; b < count; ++b) {
    Slice& block = blocks_[b];
    block.cross_begin = n + slot_particle.size();
    for (std::size_t k = block.pair_begin; k < std::min(block.pair_end, real_pairs); ++k) {
      pairs_.first_sum[k] = target(static_cast<std::size_t>(pairs_.first[k]), b);
      pairs_.second_sum[k] = target(static_cast<std::size_t>(pairs_.second[k]), b);
    }
    block.cross_end = n + slot_particle.size();
    slot_block.resize(slot_particle.size(), static_cast<std::uint32_t>(b));
  }
  const auto sink = static_cast<std::uint32_t>(n + slot_particle.size());
  for (std::size_t k = real_pairs; k < padded; ++k)
    pairs_.first_sum[k] = pairs_.second_sum[k] = sink;
  // Slots to byte offsets (PairList::first_sum), which 32 bits hold up to 2^26 sums.
  constexpr std::size_t sum_bytes = sizeof(ParticleSum);
  if ((std::size_t{sink} + 1) * sum_bytes > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error(
        "pair pass: " + std::to_string(sink + 1) +
        " particle sums and cross slots, more than 32-bit byte offsets reach (" +
        std::to_string(std::numeric_limits<std::uint32_t>::max() / sum_bytes) + ")");
  assign_with_room(pairs_.sums, sink + 1, ParticleSum{});
  // And the pairs' records as byte offsets too (PairList::first_record), which
  // add_particle and restore_state keep within 32 bits (largest_particle_count).
  constexpr std::size_t record_bytes = sizeof(detail::Kinematics);
  const auto offset = [](std::size_t index, std::size_t bytes) {
    return static_cast<std::uint32_t>(index * bytes);
  };
  assign_with_room(pairs_.first_record, padded, 0u);
  assign_with_room(pairs_.second_record, padded, 0u);
  for (std::size_t k = 0; k < padded; ++k) {
    pairs_.first_sum[k] = offset(pairs_.first_sum[k], sum_bytes);
    pairs_.second_sum[k] = offset(pairs_.second_sum[k], sum_bytes);
    pairs_.first_record[k] = offset(static_cast<std::size_t>(pairs_.first[k]), record_bytes);
    pairs_.second_record[k] = offset(static_cast<std::size_t>(pairs_.second[k]), record_bytes);
  }
  // Each particle's cross slots, in slot (so pair) order.
  pairs_.cross_begin.assign(n + 1, 0);
  for (std::uint32_t particle : slot_particle)
    ++pairs_.cross_begin[particle + 1];
  for (std::size_t p = 0; p < n; ++p)
    pairs_.cross_begin[p + 1] += pairs_.cross_begin[p];
  assign_with_room(pairs_.cross_sums, slot_particle.size(), 0u);
  std::vector<std::uint32_t> fill(pairs_.cross_begin.begin(), pairs_.cross_begin.end() - 1);
  for (std::size_t slot = 0; slot < slot_particle.size(); ++slot)
    pairs_.cross_sums[fill[slot_particle[slot]]++] = static_cast<std::uint32_t>(n + slot);

  // The threads' runs of blocks: by their shares if fixed, else as before if
  // the blocks are as many, else equal.
  const bool same_count =
      slice_blocks_.size() == static_cast<std::size_t>(threads_) &&
      std::accumulate(slice_blocks_.begin(), slice_blocks_.end(), std::size_t{0}) == count;
  if (!thread_shares_.empty() || !same_count)
    slice_blocks_ = blocks_by_share(count, thread_shares_, static_cast<std::size_t>(threads_));
  if (thread_shares_.empty() && !same_count) restart_balance();
  // Room for every particle, so that a recut between rebuilds allocates
  // nothing (and so cannot fail halfway, leaving new slices with old late
  // lists; cut_slices sizes its marks).
  late_grains_.reserve(n);
  late_members_.reserve(n);
  // At most a run per block and one per slice, each with at most every block as a writer.
  detail::LateGather& late = arena_->late;
  const auto threads = static_cast<std::size_t>(threads_);
  late.resize(count, count + threads);
  late.runs.reserve(count + threads);
  late.writers.reserve((count + threads) * count);
  cut_slices();
  assign_wall_candidates();
}

void Simulation::cut_slices() {
  // Each thread a run of whole blocks, slice_blocks_[t] of them (balance_slices).
  const std::size_t n = particles_.size();
  const std::size_t free_count = std::min(free_count_, n);
  const std::size_t threads = slice_blocks_.size();
  const std::vector<std::uint32_t>& slot_block = cross_slot_block_;
  slices_.assign(threads, Slice{});
  std::size_t next_block = 0;
  for (std::size_t t = 0; t < threads; ++t) {
    Slice& slice = slices_[t];
    slice.block_begin = next_block;
    next_block += slice_blocks_[t];
    slice.block_end = next_block;
    if (slice.block_begin == slice.block_end) continue;  // more threads than blocks
    const Slice& first = blocks_[slice.block_begin];
    const Slice& last = blocks_[slice.block_end - 1];
    slice.free_begin = first.free_begin;
    slice.free_end = last.free_end;
    slice.member_begin = first.member_begin;
    slice.member_end = last.member_end;
    slice.pair_begin = first.pair_begin;
    slice.pair_end = last.pair_end;
    slice.cross_begin = first.cross_begin;
    slice.cross_end = last.cross_end;
  }
  slice_largest_.assign(threads, 0.0);
  slice_gather_seconds_.assign(threads, 0.0);
  if (slice_seconds_.size() != threads) {
    // A rebuild keeps the cut and what was measured of it.
    slice_seconds_.assign(threads, 0.0);
    passes_since_cut_ = 0;
  }

  // The late grains: those with a cross slot written by a block outside
  // [their thread's first block, their own block]. The late members: those
  // with one written outside their thread's blocks.
  const auto written_outside = [&](std::size_t q, std::size_t first_block, std::size_t last_block) {
    for (std::uint32_t m = pairs_.cross_begin[q]; m < pairs_.cross_begin[q + 1]; ++m) {
      const std::size_t writer = slot_block[pairs_.cross_sums[m] - n];
      if (writer < first_block || writer > last_block) return true;
    }
    return false;
  };
  std::vector<char>& late = late_scratch_;
  if (late.size() != n) late.resize(n);  // only if particles came or went since the build
  std::fill(late.begin(), late.end(), char{0});
  for (std::size_t t = 0; t < threads; ++t) {
    const Slice& slice = slices_[t];
    for (std::size_t b = slice.block_begin; b < slice.block_end; ++b)
      for (std::size_t q = blocks_[b].free_begin; q < blocks_[b].free_end; ++q)
        late[q] = written_outside(q, slice.block_begin, b);
    for (std::size_t q = slice.member_begin; q < slice.member_end; ++q)
      late[q] = written_outside(q, slice.block_begin, slice.block_end - 1);
  }
  // Every particle of a late one's aligned group of eight (of its kind) is
  // late as well: the group's entries of each per-particle array share one
  // cache line (and its eight records twelve), which the thread that gathers
  // the rest would otherwise write while another thread's gather writes its
  // neighbours (the rest took 15 µs a pass on shear8k at two threads, for 158
  // grains and 17 plate spheres; grouped, 252 and 46, eight at a time: gather
  // phase 5.5 -> 4.0 ns per grain-step, step 23.8 -> 23.4, fastest of 8).
  const auto widen = [&](std::size_t begin, std::size_t end) {
    for (std::size_t group = begin / late_group * late_group; group < end; group += late_group) {
      const std::size_t from = std::max(group, begin), to = std::min(group + late_group, end);
      if (std::any_of(late.begin() + static_cast<std::ptrdiff_t>(from),
                      late.begin() + static_cast<std::ptrdiff_t>(to),
                      [](char l) { return l != 0; }))
        std::fill(late.begin() + static_cast<std::ptrdiff_t>(from),
                  late.begin() + static_cast<std::ptrdiff_t>(to), char{1});
    }
  };
  if (threads > 1) {
    widen(0, free_count);
    widen(free_count, n);
  }
  late_grains_.clear();
  late_begin_.assign(blocks_.size() + 1, 0);
  late_members_.clear();
  late_member_begin_.assign(threads + 1, 0);
  for (std::size_t t = 0; t < threads; ++t) {
    const Slice& slice = slices_[t];
    for (std::size_t b = slice.block_begin; b < slice.block_end; ++b) {
      for (std::size_t q = blocks_[b].free_begin; q < blocks_[b].free_end; ++q)
        if (late[q]) late_grains_.push_back(static_cast<std::uint32_t>(q));
      late_begin_[b + 1] = late_grains_.size();
    }
    for (std::size_t q = slice.member_begin; q < slice.member_end; ++q)
      if (late[q]) late_members_.push_back(static_cast<std::uint32_t>(q));
    late_member_begin_[t + 1] = late_members_.size();
  }

  // The runs each slice gathers itself once their writers are done
  // (late_gather.hpp): each block's late grains, and the slice's late members.
  detail::LateGather& gather = arena_->late;
  gather.runs.clear();
  gather.writers.clear();
  gather.run_begin.assign(threads + 1, 0);
  for (std::size_t t = 0; t < threads; ++t) {
    const Slice& slice = slices_[t];
    for (std::size_t b = slice.block_begin; b < slice.block_end; ++b)
      gather.runs.push_back({late_begin_[b], late_begin_[b + 1], false, 0, 0});
    gather.runs.push_back({late_member_begin_[t], late_member_begin_[t + 1], true, 0, 0});
    gather.run_begin[t + 1] = gather.runs.size();
  }
  // No run ends inside an aligned group of eight (whose array entries share
  // cache lines, above), so that one thread writes the group's lines: the
  // part before the cut joins the next run of the kind, even if that is
  // another slice's, and the part's own block then counts among its writers.
  // (Runs of a kind tile their list in order, so the runs between a run and
  // the one before it that still holds particles are empty.)
  for (std::size_t r = 0; r < gather.runs.size(); ++r) {
    detail::LateRun& run = gather.runs[r];
    if (run.first == run.last) continue;
    const std::vector<std::uint32_t>& particles = run.members ? late_members_ : late_grains_;
    const std::size_t group = particles[run.first] / late_group;
    for (std::size_t b = r; b-- > 0;) {
      detail::LateRun& before = gather.runs[b];
      if (before.members != run.members || before.first == before.last) continue;
      while (before.last > before.first && particles[before.last - 1] / late_group == group) {
        --before.last;
        --run.first;
      }
      if (before.first != before.last) break;
    }
  }
  // Each run's writers in other slices: the blocks whose cross slots the
  // run's particles have, and the particles' own blocks.
  const auto own_block = [&](std::size_t q) {
    for (std::size_t b = 0; b < blocks_.size(); ++b)
      if ((q >= blocks_[b].free_begin && q < blocks_[b].free_end) ||
          (q >= blocks_[b].member_begin && q < blocks_[b].member_end))
        return static_cast<std::uint32_t>(b);
    return static_cast<std::uint32_t>(blocks_.size());  // none: never outside any slice
  };
  for (std::size_t t = 0; t < threads; ++t) {
    const Slice& slice = slices_[t];
    for (std::size_t r = gather.run_begin[t]; r < gather.run_begin[t + 1]; ++r) {
      detail::LateRun& run = gather.runs[r];
      const std::vector<std::uint32_t>& particles = run.members ? late_members_ : late_grains_;
      run.writers_begin = gather.writers.size();
      const auto add_writer = [&](std::uint32_t writer) {
        if (writer < blocks_.size() && (writer < slice.block_begin || writer >= slice.block_end) &&
            std::find(gather.writers.begin() + static_cast<std::ptrdiff_t>(run.writers_begin),
                      gather.writers.end(), writer) == gather.writers.end())
          gather.writers.push_back(writer);
      };
      for (std::size_t e = run.first; e < run.last; ++e) {
        const std::size_t q = particles[e];
        add_writer(own_block(q));
        for (std::uint32_t m = pairs_.cross_begin[q]; m < pairs_.cross_begin[q + 1]; ++m)
          add_writer(slot_block[pairs_.cross_sums[m] - n]);
      }
      run.writers_end = gather.writers.size();
    }
  }
}

void Simulation::balance_slices() {
  const std::size_t threads = slices_.size();
  if (threads < 2 || !thread_shares_.empty()) return;
  if (++passes_since_cut_ < balance_interval) return;
  const bool moved = arena_->balance.next_cut(slice_blocks_, slice_seconds_);
  std::fill(slice_seconds_.begin(), slice_seconds_.end(), 0.0);
  passes_since_cut_ = 0;
  if (moved) recut();
}

void Simulation::recut() {
  // The grains' largest moves found ahead (grains_ahead_) were kept per slice:
  // one slice keeps them all for the new cut.
  const double largest = *std::max_element(slice_largest_.begin(), slice_largest_.end());
  cut_slices();
  slice_largest_[0] = largest;
}

void Simulation::set_thread_shares(const std::vector<double>& shares) {
  if (!shares.empty()) {
    if (shares.size() != static_cast<std::size_t>(threads_))
      throw std::invalid_argument("thread shares: " + std::to_string(shares.size()) +
                                  " given for " + std::to_string(threads_) +
                                  " threads; allowed: one per thread, or none");
    for (double share : shares)
      if (!(share >= 0.0) || !std::isfinite(share))
        throw std::invalid_argument("thread share = " + std::to_string(share) +
                                    " is out of range; allowed: a finite value >= 0");
    if (std::accumulate(shares.begin(), shares.end(), 0.0) <= 0.0)
      throw std::invalid_argument("thread shares are all 0; allowed: at least one > 0");
  }
  std::vector<std::size_t> counts =
      blocks_by_share(blocks_.size(), shares, static_cast<std::size_t>(threads_));
  thread_shares_ = shares;
  slice_blocks_.swap(counts);
  restart_balance();
  recut();
}

void Simulation::restart_balance() {
  arena_->balance.reset();
  std::fill(slice_seconds_.begin(), slice_seconds_.end(), 0.0);
  passes_since_cut_ = 0;
}

std::vector<std::size_t> Simulation::thread_blocks() const {
  return slice_blocks_;
}

}  // namespace gouge
