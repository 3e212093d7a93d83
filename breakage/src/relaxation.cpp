// The overlap relaxation after a break (relaxation.hpp).

#include "gouge/breakage/relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cluster_geometry.hpp"
#include "gouge/breakage/random.hpp"

namespace gouge::breakage {

namespace {

using detail::apart_across_y_or_z;
using detail::separation;
using detail::Separation;

double wall_overlap(const Cluster& cluster, std::size_t a, const RelaxationWall& wall) {
  return cluster.radius[a] - (wall.normal.dot(cluster.position[a]) - wall.offset);
}

}  // namespace

OverlapRecord overlaps_before(const Cluster& cluster) {
  OverlapRecord record;
  const std::size_t n = cluster.position.size();
  record.neighbours = n;
  record.pairs.assign(n * n, 0.0);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const double contact = cluster.radius[a] + cluster.radius[b];
      if (apart_across_y_or_z(cluster, a, b, contact)) continue;
      const double distance_squared = separation(cluster, a, b).squared();
      if (distance_squared < contact * contact)
        record.pairs[a * n + b] = contact - std::sqrt(distance_squared);
    }
  }
  const std::size_t walls = cluster.walls.size();
  record.walls.assign(n * walls, 0.0);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t w = 0; w < walls; ++w)
      record.walls[a * walls + w] = std::max(wall_overlap(cluster, a, cluster.walls[w]), 0.0);
  return record;
}

namespace {

double effective_radius(double a, double b) {
  return a * b / (a + b);
}

// A pair of the cluster's Verlet list with what every sweep needs of it.
struct ListedPair {
  std::size_t a = 0, b = 0;
  double shift_x = 0.0;           // m, added to x_b − x_a: the minimum image when listed
  double contact = 0.0;           // r_a + r_b, m
  double effective_radius = 0.0;  // R* = r_a r_b/(r_a + r_b), m
};

// x_b − x_a of a listed pair under its image.
Separation separation(const Cluster& cluster, const ListedPair& pair) {
  const Eigen::Vector3d& a = cluster.position[pair.a];
  const Eigen::Vector3d& b = cluster.position[pair.b];
  return {b.x() - a.x() + pair.shift_x, b.y() - a.y(), b.z() - a.z()};
}

// The pairs of the cluster that can touch while no particle has moved more
// than half the skin since the list was made (a Verlet list of the cluster),
// at least one of them movable. The periodic image is fixed per pair here, as
// in the kernel's list: the period is far longer than the skin.
void list_pairs(const Cluster& cluster, double skin, std::vector<ListedPair>& pairs) {
  pairs.clear();
  const std::size_t n = cluster.position.size();
  double largest_radius = 0.0;
  for (const double r : cluster.radius)
    largest_radius = std::max(largest_radius, r);
  const double farthest = 2.0 * largest_radius + skin;  // no pair reaches beyond, m
  // Each movable a against every b after it, and against the fixed ones before it.
  for (std::size_t a = 0; a < n; ++a) {
    if (!cluster.movable[a]) continue;
    for (std::size_t b = 0; b < n; ++b) {
      if (b == a || (b < a && cluster.movable[b])) continue;
      if (apart_across_y_or_z(cluster, a, b, farthest)) continue;
      const double dx = cluster.position[b].x() - cluster.position[a].x();
      const double image = minimum_image(dx, cluster.period_x);
      if (std::abs(image) >= farthest) continue;
      // Stored with the lower index first, as the energy and the sweeps expect.
      const double ra = cluster.radius[a], rb = cluster.radius[b];
      ListedPair pair = b > a ? ListedPair{a, b, image - dx, ra + rb, effective_radius(ra, rb)}
                              : ListedPair{b, a, dx - image, ra + rb, effective_radius(rb, ra)};
      const double reach = pair.contact + skin;
      if (separation(cluster, pair).squared() < reach * reach) pairs.push_back(pair);
    }
  }
}

}  // namespace

RelaxationResult relax_overlaps(Cluster& cluster, const OverlapRecord& before,
                                const RelaxationSettings& settings, std::mt19937_64& random,
                                double target_energy) {
  const std::size_t n = cluster.position.size(), neighbours = before.neighbours;
  const std::size_t walls = cluster.walls.size();
  double fragment_radius = 0.0;
  for (std::size_t a = 0; a < n; ++a)
    if (cluster.fragment[a]) fragment_radius = cluster.radius[a];
  const double allowed_new = settings.tolerance * fragment_radius;
  // The cluster's own Verlet list, its skin half a fragment radius: the
  // relaxation moves particles by a fraction of that.
  const double skin = 0.5 * fragment_radius;
  std::vector<ListedPair> pairs;
  std::vector<Eigen::Vector3d> listed = cluster.position;
  list_pairs(cluster, skin, pairs);
  // Gauss–Seidel sweeps: each violating contact is resolved at once, pushed to
  // half its allowed overlap (not to the limit, so the next sweep does not find
  // it exactly at the edge), shared by the two particles when both can move.
  RelaxationResult result;
  // The projection ends when a sweep lowers the largest excess by less than a
  // tenth: from there it only shuffles the jam around, and the energy descent
  // does better. Measured on shear8k at 40 MPa (gouge-bench breakage_pass):
  // judging every sweep instead of every 100 sweeps took the pass from 270 to
  // 142 ms with as many breaks taken (28 against 30, within the spread that
  // the order of the sweeps alone gives).
  double previous_excess = std::numeric_limits<double>::infinity();
  for (result.iterations = 0; result.iterations < settings.max_iterations; ++result.iterations) {
    double largest = 0.0;
    for (const ListedPair& pair : pairs) {
      const Separation d = separation(cluster, pair);
      const double distance_squared = d.squared();
      if (distance_squared >= pair.contact * pair.contact) continue;  // apart: nothing to do
      const std::size_t a = pair.a, b = pair.b;
      const double distance = std::sqrt(distance_squared);
      const double overlap = pair.contact - distance;
      const bool new_contact = cluster.fragment[a] || cluster.fragment[b];
      const double allowed =
          new_contact ? allowed_new : std::max(before.pairs[a * neighbours + b], allowed_new);
      if (overlap <= allowed) continue;
      largest = std::max(largest, overlap - allowed);
      // The disturbance: the push direction turned by up to about 3 degrees at
      // random, so that symmetric configurations cannot lock.
      Eigen::Vector3d direction =
          distance > 0.0 ? Eigen::Vector3d(d.x / distance, d.y / distance, d.z / distance)
                         : Eigen::Vector3d::UnitY();
      direction += 0.05 * Eigen::Vector3d{uniform_unit(random) - 0.5, uniform_unit(random) - 0.5,
                                          uniform_unit(random) - 0.5};
      direction.normalize();
      const double push = overlap - 0.5 * allowed;
      const double share = cluster.movable[a] && cluster.movable[b] ? 0.5 : 1.0;
      if (cluster.movable[a]) cluster.position[a] -= share * push * direction;
      if (cluster.movable[b]) cluster.position[b] += share * push * direction;
    }
    double moved = 0.0;
    for (std::size_t a = 0; a < n; ++a) {
      if (!cluster.movable[a]) continue;
      for (std::size_t w = 0; w < walls; ++w) {
        const double overlap = wall_overlap(cluster, a, cluster.walls[w]);
        if (overlap <= 0.0) continue;
        const double allowed =
            cluster.fragment[a] ? allowed_new : std::max(before.walls[a * walls + w], allowed_new);
        if (overlap <= allowed) continue;
        largest = std::max(largest, overlap - allowed);
        cluster.position[a] += (overlap - 0.5 * allowed) * cluster.walls[w].normal;
      }
      moved = std::max(moved, (cluster.position[a] - listed[a]).squaredNorm());
    }
    result.largest_excess = largest;
    if (largest == 0.0) {
      result.converged = true;
      return result;
    }
    if (largest > 0.9 * previous_excess) {
      ++result.iterations;
      result.iterations += minimise_energy(cluster, settings.tolerance * fragment_radius * 0.1,
                                           descent_iterations(settings), target_energy);
      return result;
    }
    previous_excess = largest;
    if (moved > 0.25 * skin * skin) {
      listed = cluster.position;
      list_pairs(cluster, skin, pairs);
    }
  }
  result.iterations += minimise_energy(cluster, settings.tolerance * fragment_radius * 0.1,
                                       descent_iterations(settings), target_energy);
  return result;
}

// The energy descent gets a third of the iteration budget: measured on a
// 1000-grain layer at 10 MPa, it takes the acceptance from a few percent (the
// projection alone) to about half of the breaks, and most of what it gains
// comes in its first few hundred steps.
std::int64_t descent_iterations(const RelaxationSettings& settings) {
  return std::max<std::int64_t>(1, settings.max_iterations / 3);
}

namespace {

// Hertz energy and, when forces are given, each entry's force and, when
// stiffnesses are given too, its contacts' stiffness sum.
double hertz_terms(const Cluster& cluster, const std::vector<ListedPair>& pairs,
                   std::vector<Eigen::Vector3d>* force, std::vector<double>* stiffness) {
  const double modulus = cluster.effective_modulus;
  double energy = 0.0;
  for (const ListedPair& pair : pairs) {
    const Separation d = separation(cluster, pair);
    const double distance_squared = d.squared();
    if (distance_squared >= pair.contact * pair.contact || distance_squared == 0.0) continue;
    const std::size_t a = pair.a, b = pair.b;
    const double distance = std::sqrt(distance_squared);
    const double overlap = pair.contact - distance;
    const double root = std::sqrt(pair.effective_radius * overlap);
    energy += 8.0 / 15.0 * modulus * root * overlap * overlap;
    if (force == nullptr) continue;
    const double scale = 4.0 / 3.0 * modulus * root * overlap / distance;
    const Eigen::Vector3d push(scale * d.x, scale * d.y, scale * d.z);  // on b
    (*force)[a] -= push;
    (*force)[b] += push;
    if (stiffness == nullptr) continue;
    (*stiffness)[a] += 2.0 * modulus * root;
    (*stiffness)[b] += 2.0 * modulus * root;
  }
  for (std::size_t a = 0; a < cluster.position.size(); ++a) {
    if (!cluster.movable[a]) continue;
    for (const RelaxationWall& wall : cluster.walls) {
      const double overlap = wall_overlap(cluster, a, wall);
      if (overlap <= 0.0) continue;
      const double root = std::sqrt(cluster.radius[a] * overlap);
      energy += 8.0 / 15.0 * modulus * root * overlap * overlap;
      if (force == nullptr) continue;
      (*force)[a] += 4.0 / 3.0 * modulus * root * overlap * wall.normal;
      if (stiffness != nullptr) (*stiffness)[a] += 2.0 * modulus * root;
    }
  }
  return energy;
}

}  // namespace

double hertz_energy(const Cluster& cluster) {
  std::vector<ListedPair> pairs;
  list_pairs(cluster, 0.0, pairs);
  return hertz_terms(cluster, pairs, nullptr, nullptr);
}

std::int64_t minimise_energy(Cluster& cluster, double resolution, std::int64_t iterations,
                             double target_energy) {
  // FIRE (Bitzek et al., Phys. Rev. Lett. 97, 170201, 2006, with the FIRE 2.0
  // half-step correction of Guénolé et al., Comput. Mater. Sci. 175, 109584,
  // 2020): damped dynamics that turns the velocity towards the force and
  // stops dead when it points uphill. Each movable entry has the mass K_a,
  // its contacts' stiffness sum at the start, so that in these units one time
  // step of 1 is about one Jacobi step F_a/K_a (the natural frequencies are
  // about 1). Measured on shear8k at 40 MPa: it reaches in about 60 steps the
  // energy plain Jacobi descent reached in 330, so more breaks pass the
  // pass's energy test and each costs less.
  constexpr double initial_step = 0.2, largest_step = 1.0;
  constexpr double grow = 1.1, shrink = 0.5, initial_mixing = 0.1, mixing_decay = 0.99;
  constexpr int delay = 5;  // uphill-free steps before the step may grow
  // Stop when the best energy has not fallen by this fraction over this many steps.
  constexpr double stalled_fraction = 1e-3;
  constexpr std::int64_t stalled_window = 30;
  const std::size_t n = cluster.position.size();
  double smallest = std::numeric_limits<double>::infinity();
  for (const double r : cluster.radius)
    smallest = std::min(smallest, r);
  const double skin = 0.5 * smallest;
  // No entry moves farther than this in one step (m): its velocity is scaled
  // down (FIRE codes bound the step too, LAMMPS's dmax and ASE's maxstep, by
  // shrinking the whole step; per entry, the rest of the cluster keeps its
  // pace). An entry that barely touched anything at the start has a tiny mass;
  // pressed later by a hard contact it was thrown hundreds of µm in a few steps
  // (seen at q_crit = 25 MPa: through the packing and out of the neighbourhood
  // the pass counts), while a tenth of a radius per step lets the contacts it
  // runs into push back before it passes through them.
  const double step_bound = 0.1 * smallest;
  std::vector<ListedPair> pairs;
  list_pairs(cluster, skin, pairs);
  std::vector<Eigen::Vector3d> listed = cluster.position, best = cluster.position, force(n),
                               velocity(n, Eigen::Vector3d::Zero());
  std::vector<double> stiffness(n, 0.0), mass(n, 0.0);
  // The stiffness sums are needed once, for the masses.
  const auto evaluate = [&](std::vector<double>* stiffness_sums) {
    std::fill(force.begin(), force.end(), Eigen::Vector3d::Zero());
    return hertz_terms(cluster, pairs, &force, stiffness_sums);
  };
  double energy = evaluate(&stiffness);
  if (energy <= target_energy) return 0;
  // Entries without contacts yet get the largest mass: they move only once pushed.
  const double heaviest = *std::max_element(stiffness.begin(), stiffness.end());
  if (!(heaviest > 0.0)) return 0;
  for (std::size_t a = 0; a < n; ++a)
    mass[a] = cluster.movable[a] ? (stiffness[a] > 0.0 ? stiffness[a] : heaviest) : 0.0;
  double best_energy = energy, window_energy = energy;
  double step = initial_step, mixing = initial_mixing;
  int downhill = 0;
  std::int64_t taken = 0;
  for (; taken < iterations; ++taken) {
    double power = 0.0, speed_squared = 0.0, acceleration_squared = 0.0;
    for (std::size_t a = 0; a < n; ++a) {
      if (mass[a] == 0.0) continue;
      power += force[a].dot(velocity[a]);
      speed_squared += velocity[a].squaredNorm();
      acceleration_squared += (force[a] / mass[a]).squaredNorm();
    }
    if (power > 0.0) {
      if (++downhill > delay) {
        step = std::min(step * grow, largest_step);
        mixing *= mixing_decay;
      }
    } else {
      downhill = 0;
      step *= shrink;
      mixing = initial_mixing;
      for (std::size_t a = 0; a < n; ++a) {
        cluster.position[a] -= 0.5 * step * velocity[a];
        velocity[a].setZero();
      }
      speed_squared = 0.0;
    }
    // Semi-implicit Euler with the velocity mixed towards the acceleration.
    const double turn =
        acceleration_squared > 0.0 ? mixing * std::sqrt(speed_squared / acceleration_squared) : 0.0;
    double largest_move = 0.0;
    for (std::size_t a = 0; a < n; ++a) {
      if (mass[a] == 0.0) continue;
      const Eigen::Vector3d acceleration = force[a] / mass[a];
      velocity[a] += step * acceleration;
      velocity[a] = (1.0 - mixing) * velocity[a] + turn * acceleration;
      const double length = step * velocity[a].norm();
      if (length > step_bound) velocity[a] *= step_bound / length;
      cluster.position[a] += step * velocity[a];
      largest_move = std::max(largest_move, (force[a] / mass[a]).norm());
    }
    double moved = 0.0;
    for (std::size_t a = 0; a < n; ++a)
      moved = std::max(moved, (cluster.position[a] - listed[a]).squaredNorm());
    if (moved > 0.25 * skin * skin) {
      listed = cluster.position;
      list_pairs(cluster, skin, pairs);
    }
    energy = evaluate(nullptr);
    if (energy < best_energy) {
      best_energy = energy;
      best = cluster.position;
    }
    if (best_energy <= target_energy) break;
    // Converged: the Jacobi displacement F/K of every entry is below the resolution.
    if (largest_move < resolution) break;
    if ((taken + 1) % stalled_window == 0) {
      if (best_energy > (1.0 - stalled_fraction) * window_energy) break;
      window_energy = best_energy;
    }
  }
  cluster.position = best;
  return taken;
}

}  // namespace gouge::breakage
