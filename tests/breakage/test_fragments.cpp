// The Apollonian fragments against their closed form: four inscribed spheres
// of radius R/(1 + √(3/2)) touching each other and the parent's surface, grown
// to R·4^(−1/3) so that 4 r³ = R³; their centroid is the parent's centre and
// their velocities the parent's rigid motion.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gouge/breakage/fragments.hpp"
#include "gouge/breakage/random.hpp"

namespace gouge::breakage {
namespace {

TEST(Fragments, RadiiAndCentresOfTheClosedForm) {
  const double R = 60e-6;
  const double inscribed = R / (1.0 + std::sqrt(1.5));
  EXPECT_DOUBLE_EQ(inscribed_fragment_radius(R), inscribed);
  EXPECT_DOUBLE_EQ(fragment_centre_distance(R), R - inscribed);
  EXPECT_NEAR(4.0 * std::pow(fragment_radius(R), 3), R * R * R, 1e-15 * R * R * R);

  std::mt19937_64 random(5);
  const Eigen::Vector3d centre{1e-3, 2e-3, 3e-4};
  const auto fragments = apollonian_fragments(centre, R, Eigen::Vector3d::Zero(),
                                              Eigen::Vector3d::Zero(), random_rotation(random));
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t a = 0; a < 4; ++a) {
    centroid += fragments[a].position / 4.0;
    // Inscribed spheres touch the parent's surface from inside ...
    EXPECT_NEAR((fragments[a].position - centre).norm() + inscribed, R, 1e-15);
    EXPECT_DOUBLE_EQ(fragments[a].radius, R * std::pow(4.0, -1.0 / 3.0));
    // ... and each other.
    for (std::size_t b = a + 1; b < 4; ++b)
      EXPECT_NEAR((fragments[a].position - fragments[b].position).norm(), 2.0 * inscribed, 1e-15);
  }
  EXPECT_NEAR((centroid - centre).norm(), 0.0, 1e-18);
  // Total volume equals the parent's.
  double volume = 0.0;
  for (const Fragment& f : fragments)
    volume += 4.0 / 3.0 * M_PI * std::pow(f.radius, 3);
  EXPECT_NEAR(volume, 4.0 / 3.0 * M_PI * R * R * R, 1e-14 * R * R * R);
}

TEST(Fragments, VelocitiesFollowTheParentsRigidMotion) {
  const double R = 50e-6;
  const Eigen::Vector3d centre{0.0, 0.0, 0.0}, v{0.01, -0.02, 0.003}, spin{300.0, -120.0, 55.0};
  std::mt19937_64 random(9);
  const auto fragments = apollonian_fragments(centre, R, v, spin, random_rotation(random));
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  for (const Fragment& f : fragments) {
    EXPECT_LT((f.velocity - (v + spin.cross(f.position - centre))).norm(), 1e-18);
    EXPECT_EQ(f.angular_velocity, spin);
    momentum += f.velocity;  // equal masses
  }
  EXPECT_LT((momentum / 4.0 - v).norm(), 1e-15 * v.norm());
}

TEST(Fragments, RotationsAreProperAndUniform) {
  std::mt19937_64 random(21);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double mean_square_z = 0.0;
  constexpr int draws = 20000;
  for (int k = 0; k < draws; ++k) {
    const Eigen::Matrix3d r = random_rotation(random);
    ASSERT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    ASSERT_NEAR(r.determinant(), 1.0, 1e-12);
    const Eigen::Vector3d axis = r * Eigen::Vector3d::UnitZ();
    mean += axis / draws;
    mean_square_z += axis.z() * axis.z() / draws;
  }
  // A uniform direction: mean 0 (σ = 1/√(3n) per component), ⟨z²⟩ = 1/3 (σ ≈ 0.3/√n).
  EXPECT_LT(mean.norm(), 5.0 / std::sqrt(3.0 * draws));
  EXPECT_NEAR(mean_square_z, 1.0 / 3.0, 5.0 * 0.3 / std::sqrt(draws));
}

}  // namespace
}  // namespace gouge::breakage
