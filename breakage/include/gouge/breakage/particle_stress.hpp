#pragma once
// The average stress tensor of every particle (paper Eq. 3, after McDowell &
// de Bono 2013; DESIGN §5 step 1) and its octahedral shear stress q:
//   σ = (1/V) Σ_c sym((x_c − x_p) ⊗ F_c),   V = 4/3 π r³,
// over the particle's contacts c: its pairs in contact (δ > 0), x_c the overlap
// centre at r_p − δ/2 from its centre along the line of centres, and its planar
// walls (Simulation::wall_contacts); F_c is the contact force on the particle
// (normal, damping and tangential parts, as the force pass applied them).
// The sum's antisymmetric part (the net torque, zero in equilibrium) is dropped.
//
// Sign convention: mechanics, tension positive. x_c − x_p points out of the
// particle and a compressive contact pushes it inward, so compression gives
// negative normal stresses (a grain squeezed along y by F on both sides has
// σ_yy = −2 F (r − δ/2)/V). The soil-mechanics stress is −σ; q is the same for both.
//
// Read only: it never changes the simulation. Rigid-group members (the plate
// spheres) get a value too, meaningless for them (their partners are the plate).

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "gouge/simulation.hpp"

namespace gouge::breakage {

// Per-particle results as structure of arrays, indexed like the simulation's
// particle arrays (so valid until its next neighbour rebuild reorders them).
struct ParticleStress {
  std::vector<double> xx, yy, zz, xy, xz, yz;  // σ components, Pa
  std::vector<double> octahedral_shear;        // q, Pa

  std::size_t size() const { return octahedral_shear.size(); }
  // Sizes every array to `count`; no allocation when the capacity suffices.
  void resize(std::size_t count);
  Eigen::Matrix3d tensor(std::size_t particle) const;  // σ of one particle, Pa
};

// Fills `stress` for every particle of `simulation`. `wall_contacts` are the
// simulation's (Simulation::wall_contacts) at the same state. Valid after a
// force pass that kept the per-pair results (compute_forces(), run(), or step()
// without Simulation::PairResults::skip): the pairs' forces are its results. Runs on
// simulation.threads() threads (TBB); each particle sums its pairs in its gather list's fixed order
// and then its walls in the given order, so the result is bitwise the same for any thread count.
// Throws std::logic_error if the neighbour list does not cover the particles
// (no force pass yet since they changed) or the last pass skipped the per-pair
// results (Simulation::pair_results_current()), and std::invalid_argument if a wall
// contact names a particle out of range.
void particle_stress(const Simulation& simulation, std::span<const WallContact> wall_contacts,
                     ParticleStress& stress);

}  // namespace gouge::breakage
