// A run's checkpoint (run_state.hpp).

#include "run/run_state.hpp"

#include <sstream>

#include "output/checkpoint.hpp"
#include "run/kernel_checkpoint.hpp"

namespace gouge::run {

using output::Checkpoint;

void write_run_checkpoint(const std::filesystem::path& path, const std::string& config,
                          const RunState& run, const KernelState& kernel) {
  std::ostringstream random;  // the standard's text form of the engine, exact
  random << run.random;
  Checkpoint::write_atomically(path, [&](Checkpoint& checkpoint) {
    checkpoint.put_string("config", config);
    checkpoint.put_scalar("run/phase", static_cast<std::int64_t>(run.phase));
    checkpoint.put_scalar("run/phase_start_step", run.phase_start_step);
    checkpoint.put_scalar("run/shear_start_time", run.shear_start_time);
    checkpoint.put_scalar("run/shear_start_step", run.shear_start_step);
    checkpoint.put_scalar("run/shear_start_displacement", run.shear_start_displacement);
    checkpoint.put_scalar("run/initial_thickness", run.initial_thickness);
    checkpoint.put_scalar("run/series_rows", run.series_rows);
    checkpoint.put_scalar("run/breakage_events", run.breakage_events);
    checkpoint.put_scalar("run/broken", run.broken);
    checkpoint.put_scalar("run/breaks_given_up", run.breaks_given_up);
    checkpoint.put_scalar("run/breaks_unconverged", run.breaks_unconverged);
    checkpoint.put_scalar("run/breaks_waiting", run.breaks_waiting);
    checkpoint.put_scalar("run/breakage_dissipation", run.breakage_dissipation);
    checkpoint.put_scalar("run/reference_radius", run.reference_radius);
    checkpoint.put_string("run/random", random.str());
    put_kernel_state(checkpoint, kernel);
  });
}

RunCheckpoint read_run_checkpoint(const std::filesystem::path& path) {
  const Checkpoint checkpoint = Checkpoint::open(path);
  RunCheckpoint result;
  result.config = checkpoint.get_string("config");
  RunState& run = result.run;
  run.phase = static_cast<Phase>(checkpoint.get_scalar<std::int64_t>("run/phase"));
  run.phase_start_step = checkpoint.get_scalar<std::int64_t>("run/phase_start_step");
  run.shear_start_time = checkpoint.get_scalar<double>("run/shear_start_time");
  run.shear_start_step = checkpoint.get_scalar<std::int64_t>("run/shear_start_step");
  run.shear_start_displacement = checkpoint.get_scalar<double>("run/shear_start_displacement");
  run.initial_thickness = checkpoint.get_scalar<double>("run/initial_thickness");
  run.series_rows = checkpoint.get_scalar<std::int64_t>("run/series_rows");
  run.breakage_events = checkpoint.get_scalar<std::int64_t>("run/breakage_events");
  run.broken = checkpoint.get_scalar<std::int64_t>("run/broken");
  run.breaks_given_up = checkpoint.get_scalar<std::int64_t>("run/breaks_given_up");
  run.breaks_unconverged = checkpoint.get_scalar<std::int64_t>("run/breaks_unconverged");
  run.breaks_waiting = checkpoint.get_scalar<std::int64_t>("run/breaks_waiting");
  run.breakage_dissipation = checkpoint.get_scalar<double>("run/breakage_dissipation");
  run.reference_radius = checkpoint.get_scalar<double>("run/reference_radius");
  std::istringstream random(checkpoint.get_string("run/random"));
  random >> run.random;
  result.kernel = get_kernel_state(checkpoint);
  return result;
}

}  // namespace gouge::run
