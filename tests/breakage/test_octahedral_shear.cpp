// Principal stresses and the octahedral shear stress (paper Eq. 2) on tensors
// whose answer is known: a rotated diagonal tensor has its diagonal as
// principal stresses; uniaxial σ gives q = √2/3 |σ|, pure shear τ gives
// q = √(2/3) τ, isotropic gives 0; and q equals the invariant form
// (1/3)√((σxx−σyy)² + (σyy−σzz)² + (σzz−σxx)² + 6(σxy² + σyz² + σxz²)).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "cluster.hpp"
#include "gouge/breakage/octahedral_shear.hpp"

namespace gouge::test {
namespace {

using breakage::octahedral_shear_stress;
using breakage::principal_stresses;

Eigen::Matrix3d random_rotation(std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  const Eigen::Vector3d axis = Eigen::Vector3d(normal(random), normal(random), normal(random));
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  return Eigen::AngleAxisd(angle(random), axis.normalized()).toRotationMatrix();
}

TEST(OctahedralShear, RotatedDiagonalHasItsDiagonalAsPrincipalStresses) {
  std::mt19937_64 random(7);
  const Eigen::Vector3d diagonal(-35e6, -12e6, 4e6);  // Pa, ascending
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d rotation = random_rotation(random);
    const Eigen::Matrix3d stress = rotation * diagonal.asDiagonal() * rotation.transpose();
    const Eigen::Vector3d principal = principal_stresses(stress);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(principal[k], diagonal[k], 1e-12 * 35e6);
    // q of the diagonal: (1/3)√(23² + 16² + 39²) MPa.
    const double expected = std::sqrt(23.0 * 23.0 + 16.0 * 16.0 + 39.0 * 39.0) / 3.0 * 1e6;
    EXPECT_NEAR(octahedral_shear_stress(principal), expected, 1e-12 * expected);
  }
}

TEST(OctahedralShear, UniaxialPureShearAndIsotropic) {
  const double sigma = -20e6, tau = 7e6;  // Pa
  EXPECT_DOUBLE_EQ(octahedral_shear_stress(principal_stresses(
                       Eigen::Vector3d(0.0, sigma, 0.0).asDiagonal().toDenseMatrix())),
                   std::sqrt(2.0) / 3.0 * std::abs(sigma));
  Eigen::Matrix3d shear = Eigen::Matrix3d::Zero();
  shear(0, 1) = shear(1, 0) = tau;  // principal −τ, 0, τ
  EXPECT_NEAR(octahedral_shear_stress(principal_stresses(shear)), std::sqrt(2.0 / 3.0) * tau,
              1e-13 * tau);
  const Eigen::Matrix3d isotropic = -10e6 * Eigen::Matrix3d::Identity();
  EXPECT_EQ(octahedral_shear_stress(principal_stresses(isotropic)), 0.0);
  // Sign convention does not matter: q(−σ) = q(σ).
  const Eigen::Matrix3d stress = (Eigen::Matrix3d() << -5, 2, 1, 2, -9, 3, 1, 3, 4).finished();
  EXPECT_NEAR(octahedral_shear_stress(principal_stresses(stress)),
              octahedral_shear_stress(principal_stresses(-stress)), 1e-14 * 10);
}

TEST(OctahedralShear, EqualsTheInvariantFormOnRandomTensors) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> component(-50e6, 50e6);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix3d stress;
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b)
        stress(a, b) = stress(b, a) = component(random);
    const double expected = octahedral_from_components(stress);
    EXPECT_NEAR(octahedral_shear_stress(principal_stresses(stress)), expected,
                1e-12 * largest(stress));
  }
}

}  // namespace
}  // namespace gouge::test
