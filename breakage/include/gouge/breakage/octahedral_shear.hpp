#pragma once
// The octahedral shear stress of a stress tensor, the breakage criterion of
// McDowell & de Bono (2013) that the paper uses (its Eq. 2; DESIGN §5):
//   q = (1/3) √((σ1 − σ2)² + (σ2 − σ3)² + (σ1 − σ3)²)
// from the principal stresses σ1, σ2, σ3. A grain breaks when q ≥ q0, its strength.

#include <Eigen/Core>

namespace gouge::breakage {

// Eigenvalues of a symmetric tensor (its lower triangle is read), ascending, in
// its units (Pa), by Eigen's 3×3 self-adjoint solver.
Eigen::Vector3d principal_stresses(const Eigen::Matrix3d& stress);

// q of three principal stresses, Pa. Independent of their order and of the
// sign convention (σ → −σ leaves every difference's square unchanged).
double octahedral_shear_stress(const Eigen::Vector3d& principal);

}  // namespace gouge::breakage
