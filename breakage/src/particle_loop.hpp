#pragma once
// The loop shape shared by the per-particle contact sums: a check that the
// neighbour list belongs to the particles, and a parallel loop over particles
// on the simulation's thread count. Each particle's output is written by one
// iteration that reads only the simulation, so any partition gives the same bits.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "gouge/simulation.hpp"

namespace gouge::breakage::detail {

// The gather lists (pairs.hpp) hold each particle's pairs; they are built with
// the list, so a list of another size means no force pass since particles changed.
inline void require_current_pairs(const Simulation& simulation, const char* caller) {
  const std::size_t count = simulation.particles().size();
  if (simulation.pairs().gather_begin.size() != count + 1) {
    throw std::logic_error(std::string(caller) +
                           ": the neighbour list does not match the particles; call "
                           "compute_forces() first");
  }
}

inline void require_wall_particles(const Simulation& simulation,
                                   std::span<const WallContact> wall_contacts, const char* caller) {
  const std::size_t count = simulation.particles().size();
  for (const WallContact& contact : wall_contacts) {
    if (contact.particle >= count) {
      throw std::invalid_argument(
          std::string(caller) + ": wall contact particle = " + std::to_string(contact.particle) +
          " is out of range (have " + std::to_string(count) + " particles)");
    }
  }
}

// body(begin, end) over [0, count) in chunks, on simulation.threads() threads
// (the user's thread setting holds here as in the kernel's own phases).
template <class Body>
void for_each_particle_range(const Simulation& simulation, std::size_t count, Body&& body) {
  constexpr std::size_t grain_size = 512;  // particles per task: ~10 µs of work
  tbb::task_arena arena(simulation.threads());
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, count, grain_size),
        [&](const tbb::blocked_range<std::size_t>& range) { body(range.begin(), range.end()); });
  });
}

}  // namespace gouge::breakage::detail
