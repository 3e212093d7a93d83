// The overlap relaxation after a break (relaxation.hpp).

#include "gouge/breakage/relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gouge/breakage/random.hpp"

namespace gouge::breakage {

namespace {

// x_b − x_a, the minimum image along a periodic x.
Eigen::Vector3d separation(const Cluster& cluster, std::size_t a, std::size_t b) {
  Eigen::Vector3d d = cluster.position[b] - cluster.position[a];
  d.x() = minimum_image(d.x(), cluster.period_x);
  return d;
}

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
      const double overlap =
          cluster.radius[a] + cluster.radius[b] - separation(cluster, a, b).norm();
      record.pairs[a * n + b] = std::max(overlap, 0.0);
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

// The pairs of the cluster that can touch while no particle has moved more
// than half the skin since the list was made (a Verlet list of the cluster),
// at least one of them movable.
void list_pairs(const Cluster& cluster, double skin,
                std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
  pairs.clear();
  const std::size_t n = cluster.position.size();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (!cluster.movable[a] && !cluster.movable[b]) continue;
      const double reach = cluster.radius[a] + cluster.radius[b] + skin;
      if (separation(cluster, a, b).squaredNorm() < reach * reach) pairs.emplace_back(a, b);
    }
  }
}

}  // namespace

RelaxationResult relax_overlaps(Cluster& cluster, const OverlapRecord& before,
                                const RelaxationSettings& settings, std::mt19937_64& random) {
  const std::size_t n = cluster.position.size(), neighbours = before.neighbours;
  const std::size_t walls = cluster.walls.size();
  double fragment_radius = 0.0;
  for (std::size_t a = 0; a < n; ++a)
    if (cluster.fragment[a]) fragment_radius = cluster.radius[a];
  const double allowed_new = settings.tolerance * fragment_radius;
  // The cluster's own Verlet list, its skin half a fragment radius: the
  // relaxation moves particles by a fraction of that.
  const double skin = 0.5 * fragment_radius;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::vector<Eigen::Vector3d> listed = cluster.position;
  list_pairs(cluster, skin, pairs);
  // Gauss–Seidel sweeps: each violating contact is resolved at once, pushed to
  // half its allowed overlap (not to the limit, so the next sweep does not find
  // it exactly at the edge), shared by the two particles when both can move.
  RelaxationResult result;
  // Stagnation: the largest excess has not fallen by a tenth over this many
  // sweeps; the relaxation then stops early (the pass decides on energy).
  constexpr std::int64_t stagnation_window = 100;
  double window_start_excess = std::numeric_limits<double>::infinity();
  for (result.iterations = 0; result.iterations < settings.max_iterations; ++result.iterations) {
    double largest = 0.0;
    for (const auto& [a, b] : pairs) {
      const Eigen::Vector3d d = separation(cluster, a, b);
      const double distance = d.norm();
      const double overlap = cluster.radius[a] + cluster.radius[b] - distance;
      if (overlap <= 0.0) continue;
      const bool new_contact = cluster.fragment[a] || cluster.fragment[b];
      const double allowed =
          new_contact ? allowed_new : std::max(before.pairs[a * neighbours + b], allowed_new);
      if (overlap <= allowed) continue;
      largest = std::max(largest, overlap - allowed);
      // The disturbance: the push direction turned by up to about 3 degrees at
      // random, so that symmetric configurations cannot lock.
      Eigen::Vector3d direction =
          distance > 0.0 ? Eigen::Vector3d(d / distance) : Eigen::Vector3d::UnitY();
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
    if ((result.iterations + 1) % stagnation_window == 0) {
      if (largest > 0.9 * window_start_excess) {
        ++result.iterations;
        result.iterations += minimise_energy(cluster, settings.tolerance * fragment_radius * 0.1,
                                             descent_iterations(settings));
        return result;
      }
      window_start_excess = largest;
    }
    if (moved > 0.25 * skin * skin) {
      listed = cluster.position;
      list_pairs(cluster, skin, pairs);
    }
  }
  result.iterations += minimise_energy(cluster, settings.tolerance * fragment_radius * 0.1,
                                       descent_iterations(settings));
  return result;
}

namespace {

double effective_radius(double a, double b) {
  return a * b / (a + b);
}

}  // namespace

// The energy descent gets a third of the iteration budget: measured on a
// 1000-grain layer at 10 MPa, it takes the acceptance from a few percent (the
// projection alone) to about half of the breaks, and most of what it gains
// comes in its first few hundred steps.
std::int64_t descent_iterations(const RelaxationSettings& settings) {
  return std::max<std::int64_t>(1, settings.max_iterations / 3);
}

namespace {

// Hertz energy and, when forces are given, each entry's force and stiffness sum.
double hertz_terms(const Cluster& cluster,
                   const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                   std::vector<Eigen::Vector3d>* force, std::vector<double>* stiffness) {
  const double modulus = cluster.effective_modulus;
  double energy = 0.0;
  for (const auto& [a, b] : pairs) {
    const Eigen::Vector3d d = separation(cluster, a, b);
    const double distance = d.norm();
    const double overlap = cluster.radius[a] + cluster.radius[b] - distance;
    if (overlap <= 0.0 || distance == 0.0) continue;
    const double root = std::sqrt(effective_radius(cluster.radius[a], cluster.radius[b]) * overlap);
    energy += 8.0 / 15.0 * modulus * root * overlap * overlap;
    if (force == nullptr) continue;
    const Eigen::Vector3d push = (4.0 / 3.0 * modulus * root * overlap / distance) * d;  // on b
    (*force)[a] -= push;
    (*force)[b] += push;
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
      (*stiffness)[a] += 2.0 * modulus * root;
    }
  }
  return energy;
}

}  // namespace

std::int64_t minimise_energy(Cluster& cluster, double resolution, std::int64_t iterations) {
  const std::size_t n = cluster.position.size();
  double smallest = std::numeric_limits<double>::infinity();
  for (const double r : cluster.radius)
    smallest = std::min(smallest, r);
  const double skin = 0.5 * smallest;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  list_pairs(cluster, skin, pairs);
  std::vector<Eigen::Vector3d> listed = cluster.position, previous(n), force(n);
  std::vector<double> stiffness(n);
  double step = 0.5;
  std::fill(force.begin(), force.end(), Eigen::Vector3d::Zero());
  std::fill(stiffness.begin(), stiffness.end(), 0.0);
  double energy = hertz_terms(cluster, pairs, &force, &stiffness);
  std::int64_t taken = 0;
  for (; taken < iterations; ++taken) {
    previous = cluster.position;
    double largest_move = 0.0;
    for (std::size_t a = 0; a < n; ++a) {
      if (!cluster.movable[a] || stiffness[a] == 0.0) continue;
      const Eigen::Vector3d move = (step / stiffness[a]) * force[a];
      cluster.position[a] += move;
      largest_move = std::max(largest_move, move.norm());
    }
    if (largest_move < resolution) break;
    double moved = 0.0;
    for (std::size_t a = 0; a < n; ++a)
      moved = std::max(moved, (cluster.position[a] - listed[a]).squaredNorm());
    if (moved > 0.25 * skin * skin) {
      listed = cluster.position;
      list_pairs(cluster, skin, pairs);
    }
    std::fill(force.begin(), force.end(), Eigen::Vector3d::Zero());
    std::fill(stiffness.begin(), stiffness.end(), 0.0);
    const double trial = hertz_terms(cluster, pairs, &force, &stiffness);
    if (trial > energy) {  // too long a step: back, and halve it
      cluster.position = previous;
      step *= 0.5;
      std::fill(force.begin(), force.end(), Eigen::Vector3d::Zero());
      std::fill(stiffness.begin(), stiffness.end(), 0.0);
      energy = hertz_terms(cluster, pairs, &force, &stiffness);
      if (step < 1e-3) break;
      continue;
    }
    energy = trial;
    step = std::min(0.5, 1.2 * step);
  }
  return taken;
}

}  // namespace gouge::breakage
