#pragma once
// Half a velocity-Verlet kick for one free particle: v + ½ dt F/m and
// ω + ½ dt τ/I, shared by the first half (integrate.cpp) and the second
// (gather.cpp); and the first half of a step, kick and drift, which the gather
// also does ahead for the next step. Everything is read before anything is
// stored, because the stores may alias any double array as far as the compiler
// knows.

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

// A particle's velocities in the store: between steps, the full-step ones.
inline Velocities stored_velocities(const ParticleStore& p, std::size_t q) {
  return {p.velocity_x[q],         p.velocity_y[q],         p.velocity_z[q],
          p.angular_velocity_x[q], p.angular_velocity_y[q], p.angular_velocity_z[q]};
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

// The first half of a step for a free grain at x with velocities v and force F,
// torque τ: v' = v + ½ dt F/m, ω' = ω + ½ dt τ/I, x' = x + dt v', as its record
// for the pair pass (the half-step velocities live there, kinematics.hpp).
inline Kinematics first_half(const Velocities& v, double x, double y, double z, double radius,
                             double inverse_mass, double inverse_inertia, double dt,
                             const double force[3], const double torque[3]) {
  const Velocities kicked = half_kick(v, inverse_mass, inverse_inertia, 0.5 * dt, force, torque);
  return {x + dt * kicked.vx, y + dt * kicked.vy, z + dt * kicked.vz, radius,
          kicked.vx,          kicked.vy,          kicked.vz,          inverse_mass,
          kicked.wx,          kicked.wy,          kicked.wz,          inverse_inertia};
}

// |x − x_built|², m²: how far a particle moved since the neighbour list was built.
inline double squared_move(double x, double y, double z, double built_x, double built_y,
                           double built_z) {
  const double dx = x - built_x, dy = y - built_y, dz = z - built_z;
  return dx * dx + dy * dy + dz * dz;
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
