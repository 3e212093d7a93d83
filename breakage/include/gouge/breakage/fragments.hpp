#pragma once
// The four fragments that replace a broken grain (DESIGN §5 step 3): an
// Apollonian packing of four equal spheres inscribed in the parent, on the
// vertices of a randomly oriented regular tetrahedron, then grown so that
// their mass is the parent's exactly.
//   inscribed radius   r_a = R / (1 + √(3/2))   (four spheres in a sphere, touching)
//   centre distance    R − r_a from the parent's centre
//   final radius       r_f = R · 4^{−1/3}       (4 r_f³ = R³)
// Velocities follow the parent's rigid motion: v_f = v + ω × (x_f − x), ω_f = ω,
// so the fragments carry the parent's linear momentum exactly (Σ (x_f − x) = 0).

#include <array>

#include <Eigen/Core>

namespace gouge::breakage {

struct Fragment {
  Eigen::Vector3d position, velocity, angular_velocity;  // m, m/s, rad/s
  double radius = 0.0;                                   // m
};

// The inscribed and final radii and the centre distance of a parent of radius R.
double inscribed_fragment_radius(double parent_radius);
double fragment_radius(double parent_radius);
double fragment_centre_distance(double parent_radius);

// The fragments of a parent at `position` moving with (velocity,
// angular_velocity), their tetrahedron turned by `rotation`.
std::array<Fragment, 4> apollonian_fragments(const Eigen::Vector3d& position, double radius,
                                             const Eigen::Vector3d& velocity,
                                             const Eigen::Vector3d& angular_velocity,
                                             const Eigen::Matrix3d& rotation);

}  // namespace gouge::breakage
