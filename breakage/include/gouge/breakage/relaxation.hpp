#pragma once
// The overlap relaxation after a break (DESIGN §5 step 4). The four fragments
// of a grain overlap each other by about 57% of their radius and stick out of
// the parent into its neighbours; left so, the contact law would fire them
// apart with an energy the break did not have. The relaxation moves the
// fragments, and then the neighbours they push, opposite to their overlaps
// (positions only, never velocities) until
//   - every fragment–fragment and fragment–other overlap is at most
//     tolerance × the fragment radius, and
//   - no other overlap (neighbour–neighbour, neighbour–wall) is larger than
//     it was before the break, or than that tolerance if it was smaller:
// the packing at 10 MPa is full of small overlaps, and those are not the
// ones to remove. Sweeps are Gauss–Seidel over the cluster's own Verlet list.
// Every violating contact has its excess removed at once, shared equally by
// two movable particles or taken whole by the one that can move (plate
// spheres, far particles and walls cannot), its direction disturbed by a few
// degrees at random so that symmetric configurations cannot lock.
//
// It rarely converges in a packing at 10 MPa: the fragments need more room
// than the parent (four touching spheres of 0.63 R reach 1.40 R from their
// centre), and a jammed packing cannot give room without some contact
// pressing harder. The pass (pass.hpp) then decides on energy: it takes the
// relaxed state if it holds less elastic energy than the parent's
// neighbourhood did, and gives the break up otherwise.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace gouge::breakage {

// dx folded onto the minimum image of a period (0: not periodic), m.
// Positions stay within about a period of each other, so one shift nearly
// always does; std::round (a library call on baseline x86-64) is the rare
// fallback.
inline double minimum_image(double dx, double period) {
  if (!(period > 0.0)) return dx;
  const double half = 0.5 * period;
  if (dx > half)
    dx -= period;
  else if (dx < -half)
    dx += period;
  return std::abs(dx) <= half ? dx : dx - period * std::round(dx / period);
}

// A planar wall: n·x ≥ offset + r keeps a sphere of radius r off it.
struct RelaxationWall {
  Eigen::Vector3d normal;  // unit, into the domain
  double offset = 0.0;     // m
};

// The particles around one break, as the relaxation sees them: the parent's
// neighbours first, then its four fragments.
struct Cluster {
  std::vector<Eigen::Vector3d> position;  // m; the relaxation moves these
  std::vector<double> radius;             // m
  std::vector<char> movable;              // free grains that may move (plates and far ones may not)
  std::vector<char> fragment;             // the break's fragments
  double period_x = 0.0;                  // m; 0: not periodic
  std::vector<RelaxationWall> walls;
  double effective_modulus = 0.0;  // E* of the contacts, Pa (one material's elastic constants)
};

struct RelaxationSettings {
  double tolerance = 1e-3;  // allowed new overlap, as a fraction of the fragment radius
  std::int64_t max_iterations = 1000;
};

struct RelaxationResult {
  bool converged = false;
  std::int64_t iterations = 0;
  double largest_excess = 0.0;  // m, of the last sweep (0 when converged)
};

// The overlaps of the neighbours (the non-fragment entries, which come first)
// before the break, m: pair (a, b) at a·n + b with n the neighbour count,
// particle a against wall w at a·walls + w. Taken before the fragments are added.
struct OverlapRecord {
  std::size_t neighbours = 0;
  std::vector<double> pairs;
  std::vector<double> walls;
};
OverlapRecord overlaps_before(const Cluster& cluster);

// Relaxes `cluster` in place: first the overlap projection above, then, if it
// has not converged, a descent of the neighbourhood's Hertz energy
// (minimise_energy), which spreads what is left of the fragments' overlaps
// over many contacts instead of leaving it on a few.
// With a target_energy (J), the descent stops as soon as the cluster's Hertz
// energy (hertz_energy) is at most that: the pass gives the parent's
// neighbourhood energy, so a break takes no more energy from the packing
// than it must (and costs fewer steps).
RelaxationResult relax_overlaps(Cluster& cluster, const OverlapRecord& before,
                                const RelaxationSettings& settings, std::mt19937_64& random,
                                double target_energy = 0.0);

// Moves the movable entries down the Hertz energy by FIRE (Bitzek et al.
// 2006): damped dynamics with unit-free masses K_a (the sum of a's contact
// stiffnesses 2 E* √(R* δ) at the start), the velocity turned towards the
// force and zeroed whenever it points uphill. Stops when no entry's Jacobi
// displacement F_a/K_a exceeds `resolution` (m), when the best energy has
// fallen by less than 0.1% over 30 steps, or after `iterations` steps; leaves
// the cluster at the lowest energy it met. Returns the steps taken.
// Stops early, too, once the energy is at most target_energy (J).
std::int64_t minimise_energy(Cluster& cluster, double resolution, std::int64_t iterations,
                             double target_energy = 0.0);

// The Hertz normal energy of the cluster's contacts with at least one movable
// entry, Σ (8/15) E* √R* δ^(5/2) (walls: R* = r), J: what the descent lowers.
double hertz_energy(const Cluster& cluster);
// The steps the descent may take within relax_overlaps.
std::int64_t descent_iterations(const RelaxationSettings& settings);

}  // namespace gouge::breakage
