#pragma once
// Grain fragmentation in a run (DESIGN §5, paper §2): the breakage pass of
// gouge::breakage on the run's schedule, its events in the run file, the energy
// it removes, and the time step that follows the smallest particle.
//   - Every breakage.check_every steps while shearing, from breakage.start_time
//     after the shear began, when breakage.enabled.
//   - dt = integration.time_step × r_min / r_min,0 within [time_step_min,
//     time_step_max]: the step keeps the fraction of the smallest particle's
//     Rayleigh time (T_R ∝ r) the run started with.

#include <random>

#include "config/config.hpp"
#include "gouge/breakage/pass.hpp"
#include "gouge/simulation.hpp"
#include "output/run_file.hpp"
#include "run/run_state.hpp"

namespace gouge::run {

breakage::BreakageSettings breakage_settings(const config::Config& config);

// Strengths of the initial grains (when breakage is enabled; otherwise every
// grain keeps strength inf), and the reference radius of the time step.
void prepare_fragmentation(Simulation& simulation, const config::Config& config, RunState& state);

class Fragmentation {
 public:
  explicit Fragmentation(const config::Config& config);

  // Steps from `step` to the next pass step, or `limit` if there is none sooner.
  std::int64_t steps_to_next(std::int64_t step, std::int64_t limit) const;
  // Whether a pass runs at the simulation's current step.
  bool due(const Simulation& simulation, const RunState& state) const;
  // Runs the pass, appends its events to the run file and counts them in the
  // state (broken, breakage_events, breakage_dissipation: the kinetic and
  // elastic energy before minus after; at every pass, also one that breaks
  // nothing, breaks_given_up and breaks_unconverged summed and breaks_waiting
  // set to this pass's count). Leaves the neighbour list rebuilt and the
  // forces computed for the new particles.
  breakage::PassResult run(Simulation& simulation, RunState& state, output::RunFile& file);
  // The time step for the particles present now, s.
  double time_step(const Simulation& simulation, const RunState& state) const;

 private:
  const config::Config& config_;
  breakage::BreakageSettings settings_;
  breakage::PassBuffers buffers_;
};

}  // namespace gouge::run
