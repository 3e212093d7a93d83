#pragma once
// The TBB arena a Simulation runs its parallel loops in, so each simulation
// uses exactly the threads it was given, whatever else the process runs.

#include <utility>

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

}  // namespace gouge
