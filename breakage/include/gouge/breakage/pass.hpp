#pragma once
// The breakage pass (DESIGN §5), run every check interval between two steps:
//   1. every particle's stress and octahedral shear stress q (particle_stress.hpp);
//   2. the candidates: free grains at least min_diameter across whose q has
//      reached their strength q0 (weibull.hpp), taken in order of id;
//   3. each is replaced by four Apollonian fragments (fragments.hpp) of the
//      fragment material, one generation on, with strengths drawn for their size;
//   4. the overlap relaxation (relaxation.hpp) moves fragments and neighbours
//      apart. The break is taken if the neighbourhood's elastic energy (as the
//      kernel counts it: Hertz and tangential springs) is then not above what
//      it was with the parent; otherwise it is given up and the grain stays
//      whole (it may break at a later check, with another orientation, once
//      its q has risen past the q of the failed try: refused_field).
// It is sparse: the particle stress is one pass over the contacts, and
// everything else touches only the candidates and their neighbourhoods.
// Afterwards the simulation has new particles and must rebuild its neighbour
// list (the pass leaves it invalidated; the next step does it).
//
// Invariants (tests/breakage): mass conserved to rounding, linear momentum
// conserved, the elastic energy never raised, the contact history of pairs
// the pass did not touch kept, every fragment inside the box.

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "gouge/breakage/particle_stress.hpp"
#include "gouge/breakage/relaxation.hpp"
#include "gouge/breakage/weibull.hpp"
#include "gouge/simulation.hpp"

namespace gouge::breakage {

// The per-particle fields the pass reads and writes (ParticleStore::add_field).
inline constexpr const char* strength_field = "strength";      // q0, Pa; inf: unbreakable
inline constexpr const char* generation_field = "generation";  // 0: an original grain
// q at which the grain's last break was given up, Pa (0: never). The grain is
// tried again only once its q has risen past it: retried at the same load it
// would most likely fail again, and each try costs a relaxation.
inline constexpr const char* refused_field = "refused_q";

struct BreakageSettings {
  WeibullLaw law;
  double min_diameter = 0.0;  // m; smaller grains do not break
  int fragment_material = 0;  // material index of the fragments
  RelaxationSettings relaxation;
};

// One broken grain.
struct BreakageRecord {
  std::int64_t parent_id = -1;
  double parent_diameter = 0.0;                        // m
  double q = 0.0;                                      // Pa, its octahedral shear stress
  double strength = 0.0;                               // Pa, its q0
  std::int64_t generation = 0;                         // the parent's
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, the parent's centre
  std::array<std::int64_t, 4> fragment_ids{};
  std::int64_t iterations = 0;  // of its relaxation
};

struct PassResult {
  std::vector<BreakageRecord> broken;
  std::int64_t candidates = 0;   // grains whose q reached q0
  std::int64_t given_up = 0;     // breaks given up: they would have added elastic energy
  std::int64_t unconverged = 0;  // breaks taken although the overlap projection did not converge
  std::int64_t too_small = 0;    // grains that reached q0 below min_diameter
  std::int64_t waiting = 0;      // grains that reached q0 but not the q their last try failed at
};

// Buffers kept between passes, so a pass allocates little.
struct PassBuffers {
  std::vector<WallContact> walls;
  ParticleStress stress;
};

// Draws q0 for every free particle of the simulation, in order of id, into
// its strength field (created if missing, with the generation field).
void assign_strengths(Simulation& simulation, const WeibullLaw& law, std::mt19937_64& random);

// Runs one pass at the simulation's current state (after a step).
PassResult breakage_pass(Simulation& simulation, const BreakageSettings& settings,
                         std::mt19937_64& random, PassBuffers& buffers);

}  // namespace gouge::breakage
