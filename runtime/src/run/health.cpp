// Blow-up detection (health.hpp).

#include "run/health.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "run/shear_cell.hpp"

namespace gouge::run {

namespace {

std::string likely_cause(const config::Config& config, const Simulation& simulation) {
  return fmt::format(
      "likely cause: a time step too large for the stiffness (dt = {:.3g} s; the Rayleigh "
      "limit of the smallest grain is {:.3g} s at E = {:.3g} Pa) or plates driven too fast "
      "(loading.compaction_velocity = {:.3g} m/s, loading.shear_velocity = {:.3g} m/s); the last "
      "good checkpoint is kept",
      simulation.settings().time_step, config::time_step_limit(config),
      config.material.youngs_modulus, config.loading.compaction_velocity,
      config.loading.shear_velocity);
}

}  // namespace

std::optional<std::string> check_health(const Simulation& simulation, const config::Config& config,
                                        const HealthLimits& limits) {
  const ParticleStore& p = simulation.particles();
  const std::int64_t step = simulation.step_count();
  const PlatePositions plates = plate_positions(simulation);
  if (!std::isfinite(plates.top) || !std::isfinite(plates.bottom) ||
      plates.top - plates.bottom > 3.0 * limits.initial_thickness) {
    return fmt::format(
        "step {}: the top plate has lost the layer (plates {:.6g} m apart, {:.6g} m at the "
        "start); {}",
        step, plates.top - plates.bottom, limits.initial_thickness,
        likely_cause(config, simulation));
  }
  for (std::size_t q = 0; q < p.size(); ++q) {
    if (p.group[q] >= 0) continue;
    const bool finite = std::isfinite(p.position_x[q]) && std::isfinite(p.position_y[q]) &&
                        std::isfinite(p.position_z[q]) && std::isfinite(p.velocity_x[q]) &&
                        std::isfinite(p.velocity_y[q]) && std::isfinite(p.velocity_z[q]) &&
                        std::isfinite(p.angular_velocity_x[q]) &&
                        std::isfinite(p.angular_velocity_y[q]) &&
                        std::isfinite(p.angular_velocity_z[q]);
    if (!finite) {
      return fmt::format("step {}: particle id {} has a non-finite position or velocity; {}", step,
                         p.id[q], likely_cause(config, simulation));
    }
    const double r = p.radius[q], y = p.position_y[q], z = p.position_z[q];
    const char* through = nullptr;
    if (y < plates.bottom)
      through = "the bottom plate";
    else if (y > plates.top)
      through = "the top plate";
    else if (z < -r)
      through = "the side wall at z = 0";
    else if (z > limits.width + r)
      through = "the side wall at z = sample.width";
    if (through != nullptr) {
      return fmt::format(
          "step {}: particle id {} left the box through {} (position {:.6g}, {:.6g}, {:.6g} m, "
          "velocity {:.3g}, {:.3g}, {:.3g} m/s); {}",
          step, p.id[q], through, p.position_x[q], y, z, p.velocity_x[q], p.velocity_y[q],
          p.velocity_z[q], likely_cause(config, simulation));
    }
  }
  const PairList& pairs = simulation.pairs();
  for (std::size_t k = 0; k < pairs.count; ++k) {
    // From the positions, so the check holds whatever the last pass kept.
    const double overlap = simulation.pair_overlap(k);
    const auto i = static_cast<std::size_t>(pairs.first[k]);
    const auto j = static_cast<std::size_t>(pairs.second[k]);
    const double smaller = std::min(p.radius[i], p.radius[j]);
    if (overlap > limits.largest_overlap * smaller || std::isnan(overlap)) {
      return fmt::format(
          "step {}: particles id {} and id {} overlap by {:.3g} m, {:.0f}% of the smaller radius "
          "(more than {:.0f}% is not a contact the law describes); {}",
          step, p.id[i], p.id[j], overlap, 100.0 * overlap / smaller,
          100.0 * limits.largest_overlap, likely_cause(config, simulation));
    }
  }
  return std::nullopt;
}

}  // namespace gouge::run
