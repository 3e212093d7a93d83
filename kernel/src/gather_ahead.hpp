#pragma once
// The end of a step for a run of free grains, and the next step's first half
// (Simulation::grains_ahead_): each grain's force and torque (its sum plus its
// cross slots), the second half-kick, its position from its record (these
// five stored when GatherArguments::store_motion), then v' = v + ½ dt F/m, ω' = ω + ½ dt τ/I,
// x' = x + dt v' into its record. One implementation per instruction set that
// has one: scalar (gather.cpp) and AVX-512 (gather_avx512.cpp), the same
// operations in the same order, so the same bits.

#include <cstddef>
#include <cstdint>

#include "gouge/pairs.hpp"
#include "gouge/simd.hpp"
#include "kinematics.hpp"

namespace gouge::detail {

// Raw arrays only: the AVX-512 unit sees no container code compiled for it.
struct GatherArguments {
  ParticleSum* sums;                 // PairList::sums (the AVX-512 gather folds cross slots in)
  const std::uint32_t* cross_begin;  // PairList::cross_begin
  const std::uint32_t* cross_sums;   // PairList::cross_sums
  double* force[3];                  // N, stored
  double* torque[3];                 // N·m, stored
  double* velocity[3];               // m/s, stored: v(t + dt)
  double* spin[3];                   // rad/s, stored
  double* position[3];               // m, stored: x(t + dt), from the record
  const double* built[3];            // m, positions at the last build
  Kinematics* records;               // in: this step's; out: the next step's first half
  double time_step;                  // s
  // Whether force, torque, velocity, spin and position are stored (false on a
  // step that skips its results: Simulation::PairResults).
  bool store_motion;
};

// Grains [begin, end); returns the larger of `largest` and their next
// positions' squared moves since the build, m².
using GatherAheadFunction = double (*)(const GatherArguments&, std::size_t begin, std::size_t end,
                                       double largest);

double gather_ahead_scalar(const GatherArguments&, std::size_t begin, std::size_t end,
                           double largest);
double gather_ahead_avx512(const GatherArguments&, std::size_t begin, std::size_t end,
                           double largest);

GatherAheadFunction gather_ahead_function(ForceKernel kernel);

}  // namespace gouge::detail
