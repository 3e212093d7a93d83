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

// v + ½ dt F/m, ω + ½ dt τ/I: the one formula both halves use.
inline Velocities half_kick(const Velocities& v, double inverse_mass, double inverse_inertia,
                            double half_step, const double force[3], const double torque[3]) {
  return {v.vx + half_step * force[0] * inverse_mass,
          v.vy + half_step * force[1] * inverse_mass,
          v.vz + half_step * force[2] * inverse_mass,
          v.wx + half_step * torque[0] * inverse_inertia,
          v.wy + half_step * torque[1] * inverse_inertia,
          v.wz + half_step * torque[2] * inverse_inertia};
}

// The first half-kick, from the store.
inline Velocities half_kick(const ParticleStore& p, std::size_t q, double half_step,
                            const double force[3], const double torque[3]) {
  return half_kick({p.velocity_x[q], p.velocity_y[q], p.velocity_z[q], p.angular_velocity_x[q],
                    p.angular_velocity_y[q], p.angular_velocity_z[q]},
                   p.inverse_mass[q], p.inverse_inertia[q], half_step, force, torque);
}

// A record's velocities: within a step, a free grain's half-step ones (kinematics.hpp).
inline Velocities record_velocities(const Kinematics& k) {
  return {k.velocity_x, k.velocity_y, k.velocity_z, k.spin_x, k.spin_y, k.spin_z};
}

// The second half-kick, from a grain's record: its half-step velocities, and
// its inverse mass and inertia.
inline Velocities half_kick(const Kinematics& k, double half_step, const double force[3],
                            const double torque[3]) {
  return half_kick(record_velocities(k), k.inverse_mass, k.inverse_inertia, half_step, force,
                   torque);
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
