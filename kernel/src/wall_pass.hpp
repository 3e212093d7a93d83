#pragma once
// The planar walls' part of the force pass: for each wall's candidates in a
// block (WallCandidates: the grains within the skin of it at the last build),
// the wall law in SIMD batches, each grain's force and torque added to its own
// sum after its pairs'. One
// implementation per instruction set, compiled beside the pair pass in
// pair_pass_<isa>.cpp; see wall_pass_impl.hpp.

#include <cstddef>

#include "gouge/pairs.hpp"
#include "gouge/simd.hpp"
#include "pair_pass.hpp"

namespace gouge::detail {

// One wall as the pass sees it, copied out of the Simulation.
struct WallPassWall {
  double normal_x, normal_y, normal_z, offset;  // plane n·x = offset, n into the domain
  double velocity_x, velocity_y, velocity_z;    // m/s, of the wall's surface
  bool frictional;                              // whether any free grain has μ > 0 against it
  const WallCandidates* candidates;
  // Per particle: the grain's spring ξ against this wall, m, and, with energy
  // tracked, the wall's last force on it, N.
  double *spring_x, *spring_y, *spring_z;
  double *last_force_x, *last_force_y, *last_force_z;
};

// Candidates [begin, end) of one wall, a block's run: multiples of pair_padding
// apart; entries from real_end on are padding. The step's pair-pass arguments
// give the records, time steps, whether history is stored and energy tracked;
// a grain's own sum is args.pairs->sums[grain].
using WallPassFunction = EnergyFlow (*)(const PairPassArguments&, const WallPassWall&,
                                        std::size_t begin, std::size_t end, std::size_t real_end);

EnergyFlow wall_pass_scalar(const PairPassArguments&, const WallPassWall&, std::size_t, std::size_t,
                            std::size_t);
EnergyFlow wall_pass_sse4_2(const PairPassArguments&, const WallPassWall&, std::size_t, std::size_t,
                            std::size_t);
EnergyFlow wall_pass_avx2(const PairPassArguments&, const WallPassWall&, std::size_t, std::size_t,
                          std::size_t);
EnergyFlow wall_pass_avx512(const PairPassArguments&, const WallPassWall&, std::size_t, std::size_t,
                            std::size_t);

WallPassFunction wall_pass_function(ForceKernel kernel);

}  // namespace gouge::detail
