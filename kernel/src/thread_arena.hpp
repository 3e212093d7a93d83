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

#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "gouge/simulation.hpp"
#include "late_gather.hpp"
#include "thread_balance.hpp"

namespace gouge {

struct Simulation::ThreadArena {
  explicit ThreadArena(int threads) : arena(threads) {}
  tbb::task_arena arena;
  // Which thread computes how many blocks, by measurement (Simulation::balance_slices).
  detail::ThreadBalance balance;
  // Who gathers the late particles inside the force pass (late_gather.hpp).
  detail::LateGather late;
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
