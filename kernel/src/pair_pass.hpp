#pragma once
// The force pass over the half list: for every pair, the distance test and,
// where the pair touches, the Hertz–Mindlin law; each pair adds +F to i's sum
// and −F to j's (PairList::first_sum, second_sum), and, when asked, writes its
// result (PairList::results) for the observers that read single contacts.
// One implementation per instruction set, each in its own translation unit
// compiled for that instruction set; see pair_pass_impl.hpp.

#include <cstddef>

#include "gouge/energy_flow.hpp"
#include "gouge/pairs.hpp"
#include "gouge/simd.hpp"
#include "kinematics.hpp"

namespace gouge::detail {

// The law coefficients that depend on the two materials alone, by material
// pair (PairList::material_pair), for up to eight material pairs (two
// materials): one AVX-512 register each, indexed by a permute, so the pass
// streams one byte per pair for them instead of 24. gouge-bench shear8k in one
// process, rounds alternating with the per-pair arrays, median ratio: 0.936 at
// 16 tiles (10 pairs of rounds), 0.980 at 4, 1.001 and 0.997 at one (30).
struct MaterialPairTable {
  static constexpr std::size_t capacity = 8;
  bool usable = false;  // whether every pair's material pair is in the table
  alignas(64) double tangential_stiffness_ratio[capacity] = {};
  alignas(64) double tangential_damping_ratio[capacity] = {};
  alignas(64) double friction[capacity] = {};
};

struct PairPassArguments {
  PairList* pairs;
  const MaterialPairTable* materials;
  const Kinematics* kinematics;  // one record per particle, packed this step
  std::size_t particle_count;    // records in `kinematics`
  double history_time_step;      // dt, or 0 for a force evaluation that keeps the history
  bool store_history;            // false: springs are read, not written
  bool track_energy;             // keep last forces; with store_history: return the energy flows
  double time_step;              // s, to turn dissipated power into energy
  bool store_results;            // write PairList::results (Simulation::PairResults::keep)
};

// A pass that advances the step with the energy budget tracked returns what
// it adds to the budget (EnergyFlow, gouge/energy_flow.hpp). Each flow is the
// sum of eight partial sums, one per entry index modulo 8 (LaneSums,
// pair_pass_impl.hpp), joined in that order, so every instruction set, and any
// thread count, gives the same bits.

// Processes pairs [begin, end); both are multiples of pair_padding.
using PairPassFunction = EnergyFlow (*)(const PairPassArguments&, std::size_t begin,
                                        std::size_t end);

EnergyFlow pair_pass_scalar(const PairPassArguments&, std::size_t begin, std::size_t end);
EnergyFlow pair_pass_sse4_2(const PairPassArguments&, std::size_t begin, std::size_t end);
EnergyFlow pair_pass_avx2(const PairPassArguments&, std::size_t begin, std::size_t end);
EnergyFlow pair_pass_avx512(const PairPassArguments&, std::size_t begin, std::size_t end);

PairPassFunction pair_pass_function(ForceKernel kernel);

}  // namespace gouge::detail
