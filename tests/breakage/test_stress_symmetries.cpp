// Symmetries the particle stress must have, whatever the contact forces are:
//  - frame covariance: rotating (and translating) a cluster, velocities and
//    spins with it, rotates every σ to R σ Rᵀ and leaves the principal
//    stresses and q unchanged;
//  - periodicity: a contact across the periodic x boundary gives the stress of
//    the same contact inside the box.
// The clusters move (random velocities and spins), so the forces have damping
// and tangential parts and the tensors all six components.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "cluster.hpp"
#include "gouge/breakage/octahedral_shear.hpp"

namespace gouge::test {
namespace {

struct Grain {
  Eigen::Vector3d position, velocity, spin;
  double radius;
};

// A grain with eight neighbours at random directions and overlaps (0.1–1 µm),
// neighbours apart from each other by at least −1 µm (small overlaps allowed).
std::vector<Grain> random_cluster(std::mt19937_64& random) {
  std::uniform_real_distribution<double> radius(40e-6, 70e-6), overlap(0.1e-6, 1e-6),
      speed(-0.01, 0.01), spin(-100.0, 100.0);
  std::normal_distribution<double> normal;
  const auto moving = [&](Eigen::Vector3d position, double r) {
    return Grain{position,
                 {speed(random), speed(random), speed(random)},
                 {spin(random), spin(random), spin(random)},
                 r};
  };
  std::vector<Grain> grains{moving(Eigen::Vector3d::Zero(), 55e-6)};
  while (grains.size() < 9) {
    const Eigen::Vector3d direction =
        Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
    const double r = radius(random);
    const Eigen::Vector3d position = (grains[0].radius + r - overlap(random)) * direction;
    bool clear = true;
    for (std::size_t k = 1; k < grains.size(); ++k)
      clear = clear && (position - grains[k].position).norm() > grains[k].radius + r - 1e-6;
    if (clear) grains.push_back(moving(position, r));
  }
  return grains;
}

std::unique_ptr<Simulation> simulate(const std::vector<Grain>& grains,
                                     const Eigen::Matrix3d& rotation,
                                     const Eigen::Vector3d& translation) {
  auto sim = cluster_simulation();
  for (std::size_t k = 0; k < grains.size(); ++k) {
    const Grain& g = grains[k];
    sim->add_particle({rotation * g.position + translation, rotation * g.velocity,
                       rotation * g.spin, g.radius, 0, -1, static_cast<std::int64_t>(k)});
  }
  sim->compute_forces();
  return sim;
}

TEST(StressSymmetries, RotatingAClusterRotatesSigmaAndKeepsQ) {
  std::mt19937_64 random(2024);
  const std::vector<Grain> grains = random_cluster(random);
  const auto reference = simulate(grains, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  ASSERT_GE(reference->contact_count(), 8);
  const auto before = loads_by_id(*reference);
  // The centre grain is far from isotropic, so its q tests the rotation.
  EXPECT_GT(before.at(0).octahedral_shear, 0.05 * largest(before.at(0).stress));
  for (int trial = 0; trial < 5; ++trial) {
    std::normal_distribution<double> normal;
    const Eigen::Vector3d axis(normal(random), normal(random), normal(random));
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(0.3 + 1.1 * trial, axis.normalized()).toRotationMatrix();
    const auto turned = simulate(grains, rotation, Eigen::Vector3d(1e-4, -2e-4, 3e-4));
    const auto after = loads_by_id(*turned);
    for (const auto& [id, load] : before) {
      const double scale = largest(load.stress);
      ASSERT_GT(scale, 0.0) << "grain " << id << " has no contact";
      const Eigen::Matrix3d expected = rotation * load.stress * rotation.transpose();
      const Eigen::Matrix3d& actual = after.at(id).stress;
      EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-9 * scale) << "grain " << id;
      const Eigen::Vector3d principal = breakage::principal_stresses(load.stress);
      const Eigen::Vector3d principal_after = breakage::principal_stresses(actual);
      EXPECT_LT((principal_after - principal).cwiseAbs().maxCoeff(), 1e-9 * scale);
      EXPECT_NEAR(after.at(id).octahedral_shear, load.octahedral_shear, 1e-9 * scale);
      // and q is the invariant of the tensor, with no eigen solver involved
      EXPECT_NEAR(load.octahedral_shear, octahedral_from_components(load.stress), 1e-12 * scale);
    }
  }
}

TEST(StressSymmetries, ContactAcrossThePeriodicBoundaryEqualsOneInside) {
  constexpr double length = 1e-3;  // m, the period in x
  const double r_a = 50e-6, r_b = 40e-6, overlap = 0.5e-6;
  const Eigen::Vector3d u = Eigen::Vector3d(0.8, 0.5, -0.3).normalized();  // from b to a
  const Eigen::Vector3d separation = (r_a + r_b - overlap) * u;
  const Eigen::Vector3d velocity_a(0.004, -0.002, 0.001), spin_b(30.0, -50.0, 20.0);
  Box box;
  box.periodic_x = true;
  box.length_x = length;
  const auto loads_with_a_at = [&](double x_a) {
    auto sim = cluster_simulation(1, box);
    const Eigen::Vector3d a(x_a, 0.3e-3, 0.4e-3);
    Eigen::Vector3d b = a - separation;
    if (b.x() < 0.0) b.x() += length;  // the image inside the box
    sim->add_particle(grain_spec(a, r_a, velocity_a, Eigen::Vector3d::Zero(), 0));
    sim->add_particle(grain_spec(b, r_b, Eigen::Vector3d::Zero(), spin_b, 1));
    sim->compute_forces();
    EXPECT_EQ(sim->contact_count(), 1);
    return loads_by_id(*sim);
  };
  const auto across = loads_with_a_at(20e-6);  // b's image sits at x ≈ 0.93 mm
  const auto inside = loads_with_a_at(0.5e-3);
  for (std::int64_t id : {0, 1}) {
    const double scale = largest(inside.at(id).stress);
    ASSERT_GT(scale, 0.0);
    EXPECT_LT((across.at(id).stress - inside.at(id).stress).cwiseAbs().maxCoeff(), 1e-9 * scale)
        << "grain " << id;
    EXPECT_NEAR(across.at(id).octahedral_shear, inside.at(id).octahedral_shear, 1e-9 * scale);
    EXPECT_NEAR(across.at(id).potential_energy, inside.at(id).potential_energy,
                1e-9 * inside.at(id).potential_energy);
    // off-diagonal terms are present: the contact is oblique
    EXPECT_GT(std::abs(inside.at(id).stress(0, 1)), 0.1 * scale);
  }
}

}  // namespace
}  // namespace gouge::test
