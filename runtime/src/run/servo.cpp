// The plates' motion and the top plate's servo (servo.hpp).

#include "run/servo.hpp"

#include <algorithm>
#include <numbers>

#include "run/shear_cell.hpp"

namespace gouge::run {

namespace {

bool proportional(const config::Config& config) {
  return config.loading.servo == "proportional";
}

}  // namespace

double servo_mass(const Simulation& simulation, const config::Config& config) {
  if (config.plates.top_mass > 0.0) return config.plates.top_mass;
  const ParticleStore& particles = simulation.particles();
  double mass = 0.0;
  for (std::size_t p = 0; p < particles.size(); ++p) {
    if (particles.group[p] != top_plate) continue;
    const double r = particles.radius[p];
    mass += 4.0 / 3.0 * std::numbers::pi * r * r * r * config.sample.density;
  }
  return mass;
}

void enter_phase(Simulation& simulation, const config::Config& config, Phase phase) {
  RigidGroup& bottom = simulation.group(bottom_plate);
  RigidGroup& top = simulation.group(top_plate);
  bottom.motion = RigidGroup::Motion::prescribed;
  bottom.velocity = phase == Phase::shearing
                        ? Eigen::Vector3d{config.loading.shear_velocity, 0.0, 0.0}
                        : Eigen::Vector3d::Zero();
  if (phase == Phase::compaction) {
    top.motion = RigidGroup::Motion::prescribed;
    top.velocity = {0.0, -config.loading.compaction_velocity, 0.0};
    return;
  }
  if (phase == Phase::settling) top.velocity.setZero();  // the servo starts from rest
  if (proportional(config)) {
    top.motion = RigidGroup::Motion::prescribed;
    return;
  }
  top.motion = RigidGroup::Motion::force_driven;
  top.mass = servo_mass(simulation, config);
  top.external_force = {0.0, -config::normal_force(config), 0.0};
  top.free_axes = {false, true, false};
}

bool servo_updates_every_step(const config::Config& config, Phase phase) {
  return proportional(config) && (phase == Phase::settling || phase == Phase::shearing);
}

void update_servo(Simulation& simulation, const config::Config& config, Phase phase) {
  if (!servo_updates_every_step(config, phase)) return;
  RigidGroup& top = simulation.group(top_plate);
  const double measured = top.contact_force.y() / plate_area(config);
  const double limit = config.loading.servo_max_velocity;
  const double velocity = std::clamp(
      config.loading.servo_gain * (measured - config.loading.normal_stress), -limit, limit);
  top.velocity = {0.0, velocity, 0.0};
}

}  // namespace gouge::run
