// The relaxation's energy descent (relaxation.hpp) against closed forms: the
// Hertz energy of a cluster, Σ 8/15 E* √R* δ^(5/2), and the minimum of a sphere
// pressed between two fixed ones, which by symmetry sits midway with equal
// overlaps δ on both sides.

#include <gtest/gtest.h>

#include <cmath>

#include "gouge/breakage/relaxation.hpp"

namespace gouge::breakage {
namespace {

constexpr double modulus = 3.5e10;                           // E*, Pa
constexpr double fixed_radius = 60e-6, free_radius = 40e-6;  // m
constexpr double overlap = 2e-6;                             // δ at the minimum, m

double hertz(double radius_a, double radius_b, double delta) {
  const double effective = radius_a * radius_b / (radius_a + radius_b);
  return 8.0 / 15.0 * modulus * std::sqrt(effective) * std::pow(delta, 2.5);
}

// Fixed spheres at x = 0 and x = gap, the free one at x (all on the x axis).
Cluster between_two(double x) {
  const double gap = 2.0 * (fixed_radius + free_radius - overlap);
  Cluster cluster;
  cluster.effective_modulus = modulus;
  cluster.position = {{0.0, 0.0, 0.0}, {gap, 0.0, 0.0}, {x, 0.0, 0.0}};
  cluster.radius = {fixed_radius, fixed_radius, free_radius};
  cluster.movable = {0, 0, 1};
  cluster.fragment = {0, 0, 1};
  return cluster;
}

double middle() {
  return fixed_radius + free_radius - overlap;
}

TEST(HertzEnergy, IsTheClosedFormOfEveryContactAndWall) {
  Cluster cluster = between_two(middle() - 0.5 * overlap);
  const double expected = hertz(fixed_radius, free_radius, 1.5 * overlap) +
                          hertz(fixed_radius, free_radius, 0.5 * overlap);
  EXPECT_NEAR(hertz_energy(cluster), expected, 1e-12 * expected);
  // A wall at y = −(r − δ_w) under the free sphere: R* = r.
  const double wall_overlap = 1e-6;
  cluster.walls.push_back({Eigen::Vector3d::UnitY(), -(free_radius - wall_overlap)});
  const double with_wall =
      expected + 8.0 / 15.0 * modulus * std::sqrt(free_radius) * std::pow(wall_overlap, 2.5);
  EXPECT_NEAR(hertz_energy(cluster), with_wall, 1e-12 * with_wall);
}

TEST(MinimiseEnergy, FindsTheMiddleBetweenTwoFixedSpheres) {
  Cluster cluster = between_two(middle() - 0.8 * overlap);
  const double minimum = 2.0 * hertz(fixed_radius, free_radius, overlap);
  ASSERT_GT(hertz_energy(cluster), 1.5 * minimum);
  const std::int64_t steps = minimise_energy(cluster, 1e-12, 10000);
  EXPECT_GT(steps, 0);
  EXPECT_LT(steps, 10000);
  EXPECT_NEAR(cluster.position[2].x(), middle(), 0.05 * overlap);
  EXPECT_NEAR(hertz_energy(cluster), minimum, 1e-3 * minimum);
  // The fixed spheres stay where they were.
  EXPECT_EQ(cluster.position[0], Eigen::Vector3d::Zero());
  EXPECT_EQ(cluster.position[1].x(), 2.0 * middle());
}

TEST(MinimiseEnergy, StopsOnceTheTargetEnergyIsReached) {
  const double minimum = 2.0 * hertz(fixed_radius, free_radius, overlap);
  Cluster full = between_two(middle() - 0.8 * overlap);
  const std::int64_t all_steps = minimise_energy(full, 1e-12, 10000);
  Cluster early = between_two(middle() - 0.8 * overlap);
  const double target = 1.2 * minimum;
  const std::int64_t early_steps = minimise_energy(early, 1e-12, 10000, target);
  EXPECT_LE(hertz_energy(early), target);
  EXPECT_GT(hertz_energy(early), hertz_energy(full));
  EXPECT_LT(early_steps, all_steps);
  // Already below the target: nothing moves.
  Cluster settled = between_two(middle());
  EXPECT_EQ(minimise_energy(settled, 1e-12, 10000, target), 0);
  EXPECT_EQ(settled.position[2].x(), middle());
}

// A grain that barely touches anything has a tiny stiffness sum, so the
// descent gives it a tiny mass; when a heavily pressed neighbour is then pushed
// onto it, the force on it is that of a hard contact. Unbounded, one step threw
// it hundreds of µm, through the grains around it and out of the neighbourhood
// the pass counts (seen in a 1000-grain layer at q_crit = 25 MPa: a fragment
// moved 337 µm onto a grain outside the cluster and the pass injected 20 times
// the layer's elastic energy). Here B touches a fixed sphere D by 1e-15 m (its
// mass ~10 in the descent's units, against ~1e6 for C), C is pressed 10 µm into
// the fixed A and pushed onto B, and a fixed G stands 15 µm behind B (room for
// all: C must move 10 µm): B must be stopped by G, not thrown through it.
TEST(MinimiseEnergy, ALightlyTouchingGrainIsPushedNotThrownThroughItsNeighbours) {
  Cluster cluster;
  cluster.effective_modulus = modulus;
  const double c_x = fixed_radius + free_radius - 10e-6;
  const double b_x = c_x + 2.0 * free_radius + 1e-6;
  const double g_x = b_x + free_radius + fixed_radius + 15e-6;
  const Eigen::Vector3d b_start{b_x, 0.0, 0.0};
  cluster.position = {{0.0, 0.0, 0.0},
                      {c_x, 0.0, 0.0},
                      b_start,
                      {b_x, fixed_radius + free_radius - 1e-15, 0.0},
                      {g_x, 0.0, 0.0}};
  cluster.radius = {fixed_radius, free_radius, free_radius, fixed_radius, fixed_radius};
  cluster.movable = {0, 1, 1, 0, 0};
  cluster.fragment = {0, 1, 0, 0, 0};
  ASSERT_GT(hertz_energy(cluster), 0.0);
  minimise_energy(cluster, 1e-12, 1000);
  const Eigen::Vector3d& b = cluster.position[2];
  // In front of G, pressing it by at most 1 µm.
  EXPECT_LT(b.x(), g_x - fixed_radius - free_radius + 1e-6)
      << "B passed through or into G: x = " << b.x() * 1e6 << " um";
  EXPECT_LT((b - b_start).norm(), free_radius) << "B moved " << (b - b_start).norm() * 1e6 << " um";
  // And the descent still did its job: C is off A and the energy is nearly gone.
  EXPECT_LT(hertz_energy(cluster), 1e-3 * hertz(fixed_radius, free_radius, 10e-6));
}

}  // namespace
}  // namespace gouge::breakage
