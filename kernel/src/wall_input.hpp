#pragma once
// The contact-law input of a grain against a planar wall, as Simulation::
// wall_contacts reports it; the wall pass (wall_pass_impl.hpp, which applies
// the force) evaluates the same expressions lane by lane: the wall is body j, a flat infinitely
// massive plane; n from the grain to the wall is −(wall normal); the lever to
// the overlap centre is r − δ/2; the relative surface velocity is
// u = v − v_wall + (r' ω) × n.

#include <cstddef>

#include "gouge/contact_law.hpp"
#include "gouge/particles.hpp"

namespace gouge::detail {

// wall_normal: the wall's unit normal (into the domain); wall_velocity its surface velocity, m/s.
// overlap δ, m (≤ 0 when apart). Sets lever (m).
inline ContactInput<double> wall_contact_input(const double wall_normal[3],
                                               const double wall_velocity[3],
                                               const ParticleStore& p, std::size_t q,
                                               double overlap, double& lever) {
  const double nx = -wall_normal[0], ny = -wall_normal[1], nz = -wall_normal[2];
  lever = p.radius[q] - 0.5 * (overlap > 0.0 ? overlap : 0.0);
  const double sx = lever * p.angular_velocity_x[q], sy = lever * p.angular_velocity_y[q],
               sz = lever * p.angular_velocity_z[q];
  return {nx,
          ny,
          nz,
          overlap,
          p.velocity_x[q] - wall_velocity[0] + sy * nz - sz * ny,
          p.velocity_y[q] - wall_velocity[1] + sz * nx - sx * nz,
          p.velocity_z[q] - wall_velocity[2] + sx * ny - sy * nx};
}

// The law against a wall: frictionless walls (μ = 0 for this grain) take the
// normal-only form, which costs about half (measured: gouge-bench shear8k, whose
// side walls are smooth); the spring then stays zero.
inline ContactOutput<double> wall_law(const ContactInput<double>& in,
                                      const ContactCoefficients<double>& coefficients,
                                      TangentialSpring<double>& spring, double history_time_step,
                                      bool touching) {
  if (coefficients.friction == 0.0) {
    spring = {0.0, 0.0, 0.0};
    return hertz_frictionless(in, coefficients, touching);
  }
  return hertz_mindlin(in, coefficients, spring, history_time_step, touching);
}

}  // namespace gouge::detail
