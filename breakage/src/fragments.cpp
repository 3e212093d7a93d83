// The Apollonian fragments of a broken grain (fragments.hpp).

#include "gouge/breakage/fragments.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace gouge::breakage {

double inscribed_fragment_radius(double parent_radius) {
  return parent_radius / (1.0 + std::sqrt(1.5));
}

double fragment_radius(double parent_radius) {
  return parent_radius * std::pow(4.0, -1.0 / 3.0);
}

double fragment_centre_distance(double parent_radius) {
  return parent_radius - inscribed_fragment_radius(parent_radius);
}

std::array<Fragment, 4> apollonian_fragments(const Eigen::Vector3d& position, double radius,
                                             const Eigen::Vector3d& velocity,
                                             const Eigen::Vector3d& angular_velocity,
                                             const Eigen::Matrix3d& rotation) {
  // The vertices of a regular tetrahedron centred on the origin, unit length.
  const double s = 1.0 / std::sqrt(3.0);
  const std::array<Eigen::Vector3d, 4> vertices{
      Eigen::Vector3d{s, s, s}, Eigen::Vector3d{s, -s, -s}, Eigen::Vector3d{-s, s, -s},
      Eigen::Vector3d{-s, -s, s}};
  const double distance = fragment_centre_distance(radius);
  std::array<Fragment, 4> fragments;
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector3d offset = distance * (rotation * vertices[k]);
    fragments[k].position = position + offset;
    fragments[k].velocity = velocity + angular_velocity.cross(offset);
    fragments[k].angular_velocity = angular_velocity;
    fragments[k].radius = fragment_radius(radius);
  }
  return fragments;
}

}  // namespace gouge::breakage
