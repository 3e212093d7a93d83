#pragma once
// Half a velocity-Verlet kick for one free particle: v + ½ dt F/m and
// ω + ½ dt τ/I, shared by the first half (integrate.cpp) and the second
// (gather.cpp). Everything is read before anything is stored, because the
// stores may alias any double array as far as the compiler knows.

#include <cstddef>

#include "gouge/particles.hpp"
#include "kinematics.hpp"

namespace gouge::detail {

struct Velocities {
  double vx, vy, vz;  // m/s
  double wx, wy, wz;  // rad/s
};

inline Velocities half_kick(const ParticleStore& p, std::size_t q, double half_step,
                            const double force[3], const double torque[3]) {
  const double inverse_mass = p.inverse_mass[q], inverse_inertia = p.inverse_inertia[q];
  return {p.velocity_x[q] + half_step * force[0] * inverse_mass,
          p.velocity_y[q] + half_step * force[1] * inverse_mass,
          p.velocity_z[q] + half_step * force[2] * inverse_mass,
          p.angular_velocity_x[q] + half_step * torque[0] * inverse_inertia,
          p.angular_velocity_y[q] + half_step * torque[1] * inverse_inertia,
          p.angular_velocity_z[q] + half_step * torque[2] * inverse_inertia};
}

// The second half-kick, from a grain's record: its half-step velocities
// (kinematics.hpp), and its inverse mass and inertia.
inline Velocities half_kick(const Kinematics& k, double half_step, const double force[3],
                            const double torque[3]) {
  return {k.velocity_x + half_step * force[0] * k.inverse_mass,
          k.velocity_y + half_step * force[1] * k.inverse_mass,
          k.velocity_z + half_step * force[2] * k.inverse_mass,
          k.spin_x + half_step * torque[0] * k.inverse_inertia,
          k.spin_y + half_step * torque[1] * k.inverse_inertia,
          k.spin_z + half_step * torque[2] * k.inverse_inertia};
}

inline void store_velocities(ParticleStore& p, std::size_t q, const Velocities& v) {
  p.velocity_x[q] = v.vx;
  p.velocity_y[q] = v.vy;
  p.velocity_z[q] = v.vz;
  p.angular_velocity_x[q] = v.wx;
  p.angular_velocity_y[q] = v.wy;
  p.angular_velocity_z[q] = v.wz;
}

}  // namespace gouge::detail
