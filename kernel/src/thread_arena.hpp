#pragma once
// The TBB arena a Simulation runs its parallel loops in, so each simulation
// uses exactly the threads it was given, whatever else the process runs.
//
// The per-step loops (integrate, pair pass, gather) run over slices, one
// per thread, each a run of whole blocks (slices.cpp): between recuts of the
// thread balance (thread_balance.hpp), thread t always integrates, computes the
// pairs of, and gathers the same particles, so what one phase writes the next
// reads on the same core. Slices change who computes
// what, never the result: the blocks, cut without regard to the thread count, fix the
// order of every sum. What decides the 2-thread speed-up is how much the slices share:
// with cells ordered z slowest, the two halves of shear8k met on a plane
// 11 mm × 1.6 mm wide and all plate spheres were one thread's, and 2 threads
// were slower than one (93 against 81 ns per grain-step); with x slowest and
// the plates split alike (neighbour.hpp, Simulation::Slice) they meet on two
// 1.6 mm × 0.8 mm faces, and 2 threads run 1.6 times faster than one
// (gouge-bench shear8k_step, medians in one run).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "gouge/simulation.hpp"
#include "thread_balance.hpp"

namespace gouge {

// Which body of one parallel loop runs each slice, and whether it is done,
// for a loop whose bodies wait for every slice (forces_and_gather: the late
// particles need every block's sums). The first body to claim a slice runs
// it; a body first runs its own slice, then claims and runs any slice still
// untaken, and only then waits. So the wait always ends, even if TBB runs
// several bodies on one thread one after the other: every slice it waits for
// is being run by a body that waits for nothing before finishing it. Who runs
// a slice never changes what it computes.
class SliceClaims {
 public:
  explicit SliceClaims(std::size_t slices)
      : slices_(std::make_unique<Claim[]>(slices)), capacity_(slices) {}
  // Before the loop: a new pass over `count` slices (at most the capacity).
  void start_pass(std::size_t count) {
    count_ = std::min(count, capacity_);
    ++pass_;
  }
  // Whether `runner` (a body's own slice) gets `slice` to run.
  bool claim(std::size_t slice, std::size_t runner) {
    Claim& c = slices_[slice];
    if (c.claimed.exchange(pass_, std::memory_order_acq_rel) == pass_) return false;
    c.runner = runner;
    return true;
  }
  void finish(std::size_t slice) { slices_[slice].done.store(pass_, std::memory_order_release); }
  void wait_for_all() const {
    for (std::size_t s = 0; s < count_; ++s) {
      while (slices_[s].done.load(std::memory_order_acquire) != pass_) {
#if defined(__x86_64__) || defined(__i386__)
        _mm_pause();
#endif
      }
    }
  }
  // The body that ran `slice` this pass; only after wait_for_all().
  std::size_t runner(std::size_t slice) const {
    return slices_[slice].runner;
  }

 private:
  struct alignas(64) Claim {  // a cache line each: the threads poll them
    std::atomic<std::uint64_t> claimed{0}, done{0};
    std::size_t runner = 0;
  };
  std::unique_ptr<Claim[]> slices_;
  std::size_t capacity_ = 0, count_ = 0;
  std::uint64_t pass_ = 0;
};

struct Simulation::ThreadArena {
  explicit ThreadArena(int threads) : arena(threads), claims(static_cast<std::size_t>(threads)) {}
  tbb::task_arena arena;
  SliceClaims claims;  // forces_and_gather's slices
  // Which thread computes how many blocks, by measurement (Simulation::balance_slices).
  detail::ThreadBalance balance;
};

template <class Body>
void Simulation::run_in_arena(Body&& body) {
  arena_->arena.execute(std::forward<Body>(body));
}

template <class Body>
void Simulation::for_each_slice(Body&& body) {
  const std::size_t slices = slices_.size();
  run_in_arena([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, slices, 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t slice = range.begin(); slice < range.end(); ++slice)
            body(slice);
        },
        tbb::static_partitioner());
  });
}

}  // namespace gouge
