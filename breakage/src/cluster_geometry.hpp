#pragma once
// Separations between the entries of a breakage cluster (relaxation.hpp) and
// other positions, shared by the relaxation and the pass.

#include <cmath>

#include "gouge/breakage/relaxation.hpp"

namespace gouge::breakage::detail {

// A separation x_b − x_a as three numbers. Built as an Eigen vector and then
// changed in x (the image), it went through the stack as two stores and one
// wider load, which stalls store forwarding: perf put a fifth of the descent's
// time on the instruction after that load, and taking it out halved the cost
// of a breakage pass (gouge-bench breakage_pass, shear8k at 25 MPa).
struct Separation {
  double x, y, z;  // m
  double squared() const { return x * x + y * y + z * z; }
};

// q − p, the minimum image along a periodic x (period 0: none).
inline Separation separation(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double period_x) {
  return {minimum_image(q.x() - p.x(), period_x), q.y() - p.y(), q.z() - p.z()};
}

// x_b − x_a of two cluster entries.
inline Separation separation(const Cluster& cluster, std::size_t a, std::size_t b) {
  return separation(cluster.position[a], cluster.position[b], cluster.period_x);
}

// Whether p and q are farther apart than `reach` along y or z alone (the
// open axes, no image): a cheap first test that rejects most of a
// neighbourhood's pairs before the periodic image and the square root.
inline bool apart_across_y_or_z(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double reach) {
  return std::abs(q.y() - p.y()) >= reach || std::abs(q.z() - p.z()) >= reach;
}

inline bool apart_across_y_or_z(const Cluster& cluster, std::size_t a, std::size_t b,
                                double reach) {
  return apart_across_y_or_z(cluster.position[a], cluster.position[b], reach);
}

}  // namespace gouge::breakage::detail
