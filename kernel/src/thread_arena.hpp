#pragma once
// The TBB arena a Simulation runs its parallel loops in, so each simulation
// uses exactly the threads it was given, whatever else the process runs.
//
// The per-step loops (integrate, pair pass, gather) run over fixed slices, one
// per thread (Simulation::assign_slices): thread t always integrates, computes
// the pairs of, and gathers the same particles, so what one phase writes the
// next reads on the same core. Slices change who computes what, never the
// result. (On these virtual machines the 2-thread speed-up of shear8k itself
// varies over time between about 1.05x and 1.8x, with slices and with TBB's
// own partitioning alike, while two 1-thread runs side by side keep full
// speed: compare variants within one run.)

#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "gouge/simulation.hpp"

namespace gouge {

struct Simulation::ThreadArena {
  explicit ThreadArena(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

template <class Body>
void Simulation::run_in_arena(Body&& body) {
  arena_->arena.execute(std::forward<Body>(body));
}

template <class Body>
void Simulation::for_each_slice(Body&& body) {
  const std::size_t slices = particle_slices_.size() - 1;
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
