// Grain fragmentation in a run (fragmentation.hpp).

#include "run/fragmentation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "run/phase.hpp"
#include "run/shear_cell.hpp"

namespace gouge::run {

namespace {

double smallest_free_radius(const Simulation& simulation) {
  const ParticleStore& p = simulation.particles();
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t q = 0; q < p.size(); ++q)
    if (p.group[q] < 0) smallest = std::min(smallest, p.radius[q]);
  return smallest;
}

}  // namespace

breakage::BreakageSettings breakage_settings(const config::Config& config) {
  const config::BreakageConfig& b = config.breakage;
  breakage::BreakageSettings settings;
  settings.law = {b.critical_strength, b.weibull_modulus, b.characteristic_diameter};
  settings.min_diameter = b.min_diameter;
  settings.fragment_material = fragment_material;
  settings.relaxation = {b.relaxation_tolerance, b.relaxation_max_iterations};
  return settings;
}

void prepare_fragmentation(Simulation& simulation, const config::Config& config, RunState& state) {
  state.reference_radius = smallest_free_radius(simulation);
  if (config.breakage.enabled)
    breakage::assign_strengths(simulation, breakage_settings(config).law, state.random);
}

Fragmentation::Fragmentation(const config::Config& config)
    : config_(config), settings_(breakage_settings(config)) {}

std::int64_t Fragmentation::steps_to_next(std::int64_t step, std::int64_t limit) const {
  if (!config_.breakage.enabled) return limit;
  const std::int64_t every = config_.breakage.check_every;
  return std::min(limit, every - step % every);
}

bool Fragmentation::due(const Simulation& simulation, const RunState& state) const {
  if (!config_.breakage.enabled || state.phase != Phase::shearing) return false;
  if (simulation.step_count() % config_.breakage.check_every != 0) return false;
  // Half a step of slack, so that a start time on a step is reached despite rounding.
  return simulation.time() - state.shear_start_time >=
         config_.breakage.start_time - 0.5 * simulation.settings().time_step;
}

breakage::PassResult Fragmentation::run(Simulation& simulation, RunState& state,
                                        output::RunFile& file) {
  const double kinetic_before = simulation.kinetic_energy();
  const double elastic_before = simulation.elastic_energy();
  breakage::PassResult result =
      breakage::breakage_pass(simulation, settings_, state.random, buffers_);
  // Counted at every pass, also one that broke nothing.
  state.breaks_given_up += result.given_up;
  state.breaks_unconverged += result.unconverged;
  state.breaks_waiting = result.waiting;
  if (result.broken.empty()) return result;
  // The new particles' neighbours and forces now, as the next step would make
  // them first: snapshots and observables at this step then see the new state.
  simulation.rebuild_neighbours();
  simulation.compute_forces();
  const double elastic_after = simulation.elastic_energy();
  // What the pass removed is the breakage's, not friction's (the kernel's
  // budget finds friction as the remainder of the contact work).
  simulation.rebase_elastic_energy(elastic_after - elastic_before);
  state.breakage_dissipation +=
      kinetic_before + elastic_before - simulation.kinetic_energy() - elastic_after;
  state.broken += static_cast<std::int64_t>(result.broken.size());
  for (const breakage::BreakageRecord& record : result.broken) {
    output::BreakageEvent event;
    event.time = simulation.time();
    event.step = simulation.step_count();
    event.parent_id = record.parent_id;
    event.parent_diameter = record.parent_diameter;
    event.q = record.q;
    event.strength = record.strength;
    event.fragment_ids = record.fragment_ids;
    event.position = {record.position.x(), record.position.y(), record.position.z()};
    file.append_breakage(event);
  }
  state.breakage_events = static_cast<std::int64_t>(file.breakage_events());
  return result;
}

double Fragmentation::time_step(const Simulation& simulation, const RunState& state) const {
  const double scaled =
      config_.integration.time_step * smallest_free_radius(simulation) / state.reference_radius;
  return std::clamp(scaled, config_.integration.time_step_min, config_.integration.time_step_max);
}

}  // namespace gouge::run
