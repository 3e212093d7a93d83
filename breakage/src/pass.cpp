// The breakage pass (pass.hpp).

#include "gouge/breakage/pass.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>

#include "cluster_geometry.hpp"
#include "gouge/breakage/fragments.hpp"
#include "gouge/breakage/random.hpp"
#include "gouge/coefficients.hpp"

namespace gouge::breakage {

namespace {

// Fragments reach 1.18 R from the parent's centre (centre distance 0.551 R
// plus radius 0.630 R); a neighbour the relaxation may move lies within this
// of the centre plus its radius and two of the largest radii (the room for
// neighbours pushing neighbours); beyond that, two more largest radii of
// particles are held fixed as the ones pushed against. Measured on shear8k at
// q_crit = 40 MPa (gouge-bench breakage_pass): movable within 2, 3 or 4
// largest radii kept 27, 31 or 36 breaks of the first pass at 10, 17 and 24 ms
// each; a break given up is tried again at the next pass, so the cheapest wins.
constexpr double fragment_reach = 1.2;

// The relaxation's energy target as a fraction of the parent neighbourhood's
// Hertz energy: the margin covers what the Hertz count leaves out (the
// tangential springs, contacts between fixed particles) so that most relaxed
// states pass the full energy test at the first try.
constexpr double relaxation_target_fraction = 0.95;

int ensure_field(ParticleStore& particles, const char* name, double initial) {
  const int index = particles.field_index(name);
  return index >= 0 ? index : particles.add_field(name, initial);
}

std::vector<std::size_t> order_by_id(const ParticleStore& particles,
                                     const std::vector<std::size_t>& indices) {
  std::vector<std::size_t> ordered = indices;
  std::sort(ordered.begin(), ordered.end(),
            [&](std::size_t a, std::size_t b) { return particles.id[a] < particles.id[b]; });
  return ordered;
}

// The pass's working copy of the particles: positions it may move, and the
// fragments it has made so far (appended after the simulation's particles).
struct Working {
  std::vector<Eigen::Vector3d> position;
  std::vector<double> radius;
  std::vector<char> free, alive, moved;
  std::size_t original = 0;  // entries [0, original) are the simulation's particles
};

struct PendingFragment {
  Fragment fragment;
  std::size_t working = 0;  // its entry in Working (later breaks may move it)
  double strength = 0.0;
  double generation = 0.0;
};

// What the elastic energy of a neighbourhood needs beyond positions and radii:
// each entry's material and, for the pairs the kernel holds, their springs.
struct EnergyContext {
  const Simulation* simulation = nullptr;
  std::size_t particles = 0;
};

EnergyContext energy_context(const Simulation& simulation) {
  return {&simulation, simulation.particles().size()};
}

// The kernel's pair of particles i < j, or pairs.count when the list has none:
// a scan of i's gather entries, whose pairs with i first come first (pairs.hpp).
// It replaced a hash map of every pair, which each pass built anew and whose
// look-ups missed the cache (perf: most of the energy test's time).
std::size_t find_pair(const PairList& pairs, std::size_t i, std::size_t j) {
  for (std::uint32_t m = pairs.gather_begin[i]; m < pairs.gather_begin[i + 1]; ++m) {
    const std::uint32_t entry = pairs.gather_entries[m];
    if ((entry & 1u) != 0) break;  // the entries where i is second follow
    const std::size_t k = entry >> 1;
    if (static_cast<std::size_t>(pairs.second[k]) == j) return k;
  }
  return pairs.count;
}

// The elastic energy the kernel would count (contact_elastic_energy: Hertz
// plus tangential spring) in the contacts of a neighbourhood that can change:
// pairs with a movable entry, and movable entries against the walls.
// `original[a]` is entry a's particle index, or n and above for a fragment
// (no spring yet); `material[a]` its material.
double neighbourhood_energy(const EnergyContext& context, const Cluster& cluster,
                            const std::vector<std::size_t>& original,
                            const std::vector<int>& material) {
  const Simulation& simulation = *context.simulation;
  const MaterialTable& materials = simulation.materials();
  const PairList& pairs = simulation.pairs();
  const ParticleStore& particles = simulation.particles();
  const std::size_t n = cluster.position.size();
  double energy = 0.0;
  // Each pair with a movable entry once, in the order (a, b) with a < b; the
  // fixed entries (most of a neighbourhood) meet only the movable ones after them.
  const auto add_pair = [&](std::size_t a, std::size_t b) {
    const double contact = cluster.radius[a] + cluster.radius[b];
    if (detail::apart_across_y_or_z(cluster, a, b, contact)) return;  // most pairs here
    const double distance_squared = detail::separation(cluster, a, b).squared();
    if (distance_squared >= contact * contact) return;
    const double overlap = contact - std::sqrt(distance_squared);
    TangentialSpring<double> spring{0.0, 0.0, 0.0};
    ContactCoefficients<double> k;
    const std::size_t i = std::min(original[a], original[b]),
                      j = std::max(original[a], original[b]);
    const std::size_t p = j < context.particles ? find_pair(pairs, i, j) : pairs.count;
    if (p < pairs.count) {
      spring = {pairs.spring_x[p], pairs.spring_y[p], pairs.spring_z[p]};
      k.stiffness = pairs.stiffness[p];
      k.tangential_stiffness_ratio = pairs.tangential_stiffness_ratio[p];
    } else {
      // Inverse masses do not enter the stored energy; 1 keeps m* finite.
      k = pair_coefficients(materials.pair(material[a], material[b]), cluster.radius[a],
                            cluster.radius[b], 1.0, 1.0);
    }
    const ContactEnergy<double> e = contact_elastic_energy(k, overlap, spring);
    energy += e.normal + e.tangential;
  };
  std::vector<std::size_t> movable;
  for (std::size_t a = 0; a < n; ++a)
    if (cluster.movable[a]) movable.push_back(a);
  for (std::size_t a = 0; a < n; ++a) {
    if (cluster.movable[a]) {
      for (std::size_t b = a + 1; b < n; ++b)
        add_pair(a, b);
    } else {
      for (auto b = std::upper_bound(movable.begin(), movable.end(), a); b != movable.end(); ++b)
        add_pair(a, *b);
    }
  }
  const std::vector<PlanarWall>& walls = simulation.walls();
  for (std::size_t a = 0; a < n; ++a) {
    if (!cluster.movable[a]) continue;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const double overlap =
          cluster.radius[a] - (walls[w].normal.dot(cluster.position[a]) - walls[w].offset);
      if (overlap <= 0.0) continue;
      TangentialSpring<double> spring{0.0, 0.0, 0.0};
      if (original[a] < context.particles) {
        const std::array<int, 3> fields = simulation.wall_spring_fields(static_cast<int>(w));
        spring = {particles.field(fields[0])[original[a]], particles.field(fields[1])[original[a]],
                  particles.field(fields[2])[original[a]]};
      }
      const ContactCoefficients<double> k =
          pair_coefficients(materials.pair(material[a], walls[w].material), cluster.radius[a],
                            std::numeric_limits<double>::infinity(), 1.0, 0.0);
      const ContactEnergy<double> e = contact_elastic_energy(k, overlap, spring);
      energy += e.normal + e.tangential;
    }
  }
  return energy;
}

// Whether every movable entry of the relaxed cluster (members and the new
// fragments) touches only entries of the cluster, whose contacts the energy
// test counts. An entry that moved less than its reach_left cannot touch anyone
// else (the cluster's margin, where reach_left is computed); only those that
// moved farther are checked against every other particle of the pass.
bool stays_among_members(const Working& working, std::size_t parent,
                         const std::vector<std::size_t>& members, const Cluster& cluster,
                         const std::vector<Eigen::Vector3d>& start,
                         const std::vector<double>& reach_left) {
  for (std::size_t a = 0; a < cluster.position.size(); ++a) {
    if (!cluster.movable[a] || (cluster.position[a] - start[a]).norm() < reach_left[a]) continue;
    for (std::size_t o = 0; o < working.position.size(); ++o) {
      if (o == parent || !working.alive[o]) continue;
      const double contact = cluster.radius[a] + working.radius[o];
      const Eigen::Vector3d& other = working.position[o];
      if (detail::apart_across_y_or_z(cluster.position[a], other, contact)) continue;
      if (detail::separation(cluster.position[a], other, cluster.period_x).squared() >=
          contact * contact)
        continue;
      // Touching: fine if o is a member (members are listed in ascending order).
      if (!std::binary_search(members.begin(), members.end(), o)) return false;
    }
  }
  return true;
}

}  // namespace

void assign_strengths(Simulation& simulation, const WeibullLaw& law, std::mt19937_64& random) {
  ParticleStore& particles = simulation.particles();
  const int strength =
      ensure_field(particles, strength_field, std::numeric_limits<double>::infinity());
  ensure_field(particles, generation_field, 0.0);
  std::vector<std::size_t> free;
  for (std::size_t p = 0; p < particles.size(); ++p)
    if (particles.group[p] < 0) free.push_back(p);
  for (const std::size_t p : order_by_id(particles, free))
    particles.field(strength)[p] = draw_strength(law, 2.0 * particles.radius[p], random);
}

PassResult breakage_pass(Simulation& simulation, const BreakageSettings& settings,
                         std::mt19937_64& random, PassBuffers& buffers) {
  PassResult result;
  simulation.wall_contacts(buffers.walls);
  particle_stress(simulation, buffers.walls, buffers.stress);

  ParticleStore& particles = simulation.particles();
  const int strength_index =
      ensure_field(particles, strength_field, std::numeric_limits<double>::infinity());
  const int generation_index = ensure_field(particles, generation_field, 0.0);
  const int refused_index = ensure_field(particles, refused_field, 0.0);
  const AlignedVector<double>& strength = particles.field(strength_index);
  const AlignedVector<double>& generation = particles.field(generation_index);
  AlignedVector<double>& refused = particles.field(refused_index);
  const std::size_t n = particles.size();

  std::vector<std::size_t> reached;
  double largest_radius = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    if (particles.group[p] >= 0) continue;
    largest_radius = std::max(largest_radius, particles.radius[p]);
    if (!(buffers.stress.octahedral_shear[p] >= strength[p])) continue;  // inf never breaks
    ++result.candidates;
    if (2.0 * particles.radius[p] < settings.min_diameter) {
      ++result.too_small;
      continue;
    }
    if (!(buffers.stress.octahedral_shear[p] > refused[p])) {
      ++result.waiting;
      continue;
    }
    reached.push_back(p);
  }
  if (reached.empty()) return result;

  const double period =
      simulation.settings().box.periodic_x ? simulation.settings().box.length_x : 0.0;
  Working working;
  working.original = n;
  working.position.resize(n);
  working.radius.assign(particles.radius.begin(), particles.radius.end());
  working.free.resize(n);
  working.alive.assign(n, 1);
  working.moved.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    working.position[p] = {particles.position_x[p], particles.position_y[p],
                           particles.position_z[p]};
    working.free[p] = particles.group[p] < 0 ? 1 : 0;
  }
  std::vector<RelaxationWall> walls;
  for (const PlanarWall& wall : simulation.walls())
    walls.push_back({wall.normal, wall.offset});

  std::vector<PendingFragment> fragments;
  std::vector<std::int64_t> parents;
  const EnergyContext energy = energy_context(simulation);
  for (const std::size_t c : order_by_id(particles, reached)) {
    const double radius = particles.radius[c];
    const Eigen::Vector3d centre = working.position[c];
    const Eigen::Vector3d velocity{particles.velocity_x[c], particles.velocity_y[c],
                                   particles.velocity_z[c]};
    const Eigen::Vector3d spin{particles.angular_velocity_x[c], particles.angular_velocity_y[c],
                               particles.angular_velocity_z[c]};
    const Eigen::Matrix3d rotation = random_rotation(random);
    const std::array<Fragment, 4> pieces =
        apollonian_fragments(centre, radius, velocity, spin, rotation);

    // The neighbourhood, from the working positions (earlier breaks included).
    Cluster cluster;
    cluster.period_x = period;
    cluster.walls = walls;
    cluster.effective_modulus = simulation.materials()
                                    .pair(particles.material[c], particles.material[c])
                                    .effective_youngs_modulus;
    std::vector<std::size_t> members;
    // Per entry: how far it may move and still touch only the cluster's entries, m.
    std::vector<double> reach_left;
    std::vector<std::size_t> original;  // particle index, or n + k for the k-th pending fragment
    std::vector<int> material;
    // A member lies within outer + its radius of the centre, so a particle
    // outside the cluster at least that far; an entry at `distance`, moved by s,
    // touches such a particle only if s > outer − distance − its radius.
    const double outer = fragment_reach * radius + 4.0 * largest_radius;
    for (std::size_t q = 0; q < working.position.size(); ++q) {
      if (q == c || !working.alive[q]) continue;
      const Eigen::Vector3d& position = working.position[q];
      const double reach = fragment_reach * radius + working.radius[q];
      const double farthest = outer + working.radius[q];
      if (detail::apart_across_y_or_z(centre, position, farthest)) continue;
      const double distance = std::sqrt(detail::separation(centre, position, period).squared());
      if (distance >= farthest) continue;
      members.push_back(q);
      reach_left.push_back(outer - distance - working.radius[q]);
      original.push_back(q);
      material.push_back(q < n ? particles.material[q] : settings.fragment_material);
      cluster.position.push_back(working.position[q]);
      cluster.radius.push_back(working.radius[q]);
      cluster.movable.push_back(working.free[q] && distance < reach + 2.0 * largest_radius ? 1 : 0);
      cluster.fragment.push_back(0);
    }
    const OverlapRecord before = overlaps_before(cluster);
    // The energy before the break: the neighbourhood with the parent in it.
    Cluster with_parent = cluster;
    with_parent.position.push_back(centre);
    with_parent.radius.push_back(radius);
    with_parent.movable.push_back(1);
    with_parent.fragment.push_back(0);
    std::vector<std::size_t> original_parent = original;
    original_parent.push_back(c);
    std::vector<int> material_parent = material;
    material_parent.push_back(particles.material[c]);
    const double energy_before =
        neighbourhood_energy(energy, with_parent, original_parent, material_parent);
    for (const Fragment& piece : pieces) {
      reach_left.push_back(outer - (piece.position - centre).norm() - piece.radius);
      original.push_back(n + fragments.size() + original.size());  // no kernel pair: no spring
      material.push_back(settings.fragment_material);
      cluster.position.push_back(piece.position);
      cluster.radius.push_back(piece.radius);
      cluster.movable.push_back(1);
      cluster.fragment.push_back(1);
    }
    // The descent may stop once the fragments' neighbourhood holds a little
    // less Hertz energy than the parent's did; the test below then decides on
    // the full count (Hertz and tangential springs, all contacts).
    const double target = relaxation_target_fraction * hertz_energy(with_parent);
    const std::vector<Eigen::Vector3d> start = cluster.position;
    const RelaxationResult relaxed =
        relax_overlaps(cluster, before, settings.relaxation, random, target);
    // The break is taken when the relaxed neighbourhood holds no more elastic
    // energy (as the kernel counts it) than it did with the parent, and given
    // up otherwise: the pass never injects energy.
    const double energy_after = neighbourhood_energy(energy, cluster, original, material);
    const bool accepted = energy_after <= energy_before &&
                          stays_among_members(working, c, members, cluster, start, reach_left);
    if (!accepted) {
      ++result.given_up;  // the grain stays whole; nothing else was changed
      refused[c] = buffers.stress.octahedral_shear[c];
      continue;
    }
    for (std::size_t m = 0; m < members.size(); ++m) {
      const std::size_t q = members[m];
      if (cluster.position[m] != working.position[q]) {
        working.position[q] = cluster.position[m];
        working.moved[q] = 1;
      }
    }
    if (!relaxed.converged) ++result.unconverged;
    working.alive[c] = 0;
    parents.push_back(particles.id[c]);
    BreakageRecord record;
    record.parent_id = particles.id[c];
    record.parent_diameter = 2.0 * radius;
    record.q = buffers.stress.octahedral_shear[c];
    record.strength = strength[c];
    record.generation = static_cast<std::int64_t>(generation[c]);
    record.position = centre;
    record.iterations = relaxed.iterations;
    for (std::size_t k = 0; k < 4; ++k) {
      PendingFragment pending;
      pending.fragment = pieces[k];
      pending.fragment.position = cluster.position[members.size() + k];
      pending.strength = draw_strength(settings.law, 2.0 * pieces[k].radius, random);
      pending.generation = generation[c] + 1.0;
      pending.working = working.position.size();
      fragments.push_back(pending);
      // Later breaks in this pass see the fragment where it now is.
      working.position.push_back(pending.fragment.position);
      working.radius.push_back(pieces[k].radius);
      working.free.push_back(1);
      working.alive.push_back(1);
      working.moved.push_back(0);
    }
    result.broken.push_back(record);
  }
  if (result.broken.empty()) return result;

  // Apply: neighbours' new positions (indices still valid), then the parents
  // out and the fragments in.
  for (std::size_t q = 0; q < n; ++q) {
    if (!working.moved[q]) continue;
    particles.position_x[q] = working.position[q].x();
    particles.position_y[q] = working.position[q].y();
    particles.position_z[q] = working.position[q].z();
  }
  simulation.invalidate();
  simulation.remove_particles(parents);
  for (std::size_t f = 0; f < fragments.size(); ++f) {
    const PendingFragment& pending = fragments[f];
    ParticleSpec spec;
    spec.position = working.position[pending.working];
    spec.velocity = pending.fragment.velocity;
    spec.angular_velocity = pending.fragment.angular_velocity;
    spec.radius = pending.fragment.radius;
    spec.material = settings.fragment_material;
    const std::int64_t id = simulation.add_particle(spec);
    ParticleStore& store = simulation.particles();
    store.field(strength_index)[store.size() - 1] = pending.strength;
    store.field(generation_index)[store.size() - 1] = pending.generation;
    result.broken[f / 4].fragment_ids[f % 4] = id;
  }
  return result;
}

}  // namespace gouge::breakage
