#include "gouge/breakage/octahedral_shear.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace gouge::breakage {

Eigen::Vector3d principal_stresses(const Eigen::Matrix3d& stress) {
  // The iterative solver, not computeDirect(): the closed form loses relative
  // accuracy in nearly isotropic states, exactly where q is small.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(stress, Eigen::EigenvaluesOnly);
  return solver.eigenvalues();
}

double octahedral_shear_stress(const Eigen::Vector3d& principal) {
  const double a = principal[0] - principal[1];
  const double b = principal[1] - principal[2];
  const double c = principal[0] - principal[2];
  return std::sqrt(a * a + b * b + c * c) / 3.0;  // (1/3) √(Σ (σ_i − σ_j)²)
}

}  // namespace gouge::breakage
