#pragma once
// Random draws of the breakage pass, the same bits on every platform
// (std::uniform_real_distribution is implementation-defined).

#include <random>

#include <Eigen/Geometry>

namespace gouge::breakage {

// Uniform in [0, 1) from the top 53 bits of the engine.
inline double uniform_unit(std::mt19937_64& random) {
  return static_cast<double>(random() >> 11) * 0x1.0p-53;
}

// A rotation uniform on SO(3): Shoemake's unit quaternion from three uniforms
// (K. Shoemake, "Uniform random rotations", Graphics Gems III, 1992).
Eigen::Matrix3d random_rotation(std::mt19937_64& random);

}  // namespace gouge::breakage
