#pragma once
// How the plates move in each phase (DESIGN §4):
//   compaction: bottom at rest, top descending at loading.compaction_velocity;
//   settling:   bottom at rest, top held at the target stress by the servo;
//   shearing:   bottom at loading.shear_velocity along x, top under the servo.
// Servos (loading.servo):
//   newtonian:    the top plate is a rigid body of mass M free along y only,
//                 M dv/dt = F_y(contacts) − σ A. Over a window of length T the
//                 mean contact force differs from σ A by M Δv / T, which for
//                 the paper's plate (1.9e-6 kg) is below 1e-5 N of 88 N: the
//                 stress is held without drift by Newton's second law itself.
//   proportional: v_y = clamp(g (σ_measured − σ), ±v_max), set before every
//                 step from the last step's contact force.

#include "config/config.hpp"
#include "gouge/simulation.hpp"
#include "run/phase.hpp"

namespace gouge::run {

// Sets the plates' motion for the phase being entered (the top plate starts
// the servo at rest).
void enter_phase(Simulation& simulation, const config::Config& config, Phase phase);

// Whether the servo must be updated between every two steps.
bool servo_updates_every_step(const config::Config& config, Phase phase);

// The proportional servo's update; does nothing for the newtonian one.
void update_servo(Simulation& simulation, const config::Config& config, Phase phase);

// The top plate's mass for the newtonian servo: plates.top_mass, or the mass
// of its spheres at the grain density when that is 0, kg.
double servo_mass(const Simulation& simulation, const config::Config& config);

}  // namespace gouge::run
