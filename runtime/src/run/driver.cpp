// The run loop of `gouge run` (driver.hpp).

#include "run/driver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/core.h>

#include "config/config.hpp"
#include "output/atomic_replace.hpp"
#include "output/run_file.hpp"
#include "run/fragmentation.hpp"
#include "run/health.hpp"
#include "run/interrupt.hpp"
#include "run/progress.hpp"
#include "run/run_state.hpp"
#include "run/sample_setup.hpp"
#include "run/series.hpp"
#include "run/servo.hpp"
#include "run/shear_cell.hpp"
#include "run/snapshot.hpp"
#include "run/snapshot_stress.hpp"
#include "run/summary.hpp"

namespace gouge::run {

namespace {

using Clock = std::chrono::steady_clock;

struct BlowUp : std::runtime_error {
  using std::runtime_error::runtime_error;
};
using config::Config;

// Steps between two looks at signals, progress and the compaction force: short
// enough that Ctrl-C answers within a fraction of a second on 8000 grains.
constexpr std::int64_t chunk_steps = 100;
// Seconds of wall time between two flushes of the run file, so that a killed
// run keeps its series up to a few seconds before the kill.
constexpr double flush_interval = 10.0;

bool due(std::int64_t step, std::int64_t every) {
  return every > 0 && step % every == 0;
}

// Steps from `step` to the next multiple of `every` (every > 0).
std::int64_t to_next(std::int64_t step, std::int64_t every) {
  return every > 0 ? every - step % every : chunk_steps;
}

// Shear steps of the whole run at the initial time step (the progress line's estimate).
std::int64_t shear_steps(const Config& config) {
  if (config.run.steps > 0) return config.run.steps;
  return static_cast<std::int64_t>(
      std::llround(config.run.duration / config.integration.time_step));
}

class Run {
 public:
  Run(const RunRequest& request)
      : request_(request),
        config_(request.config),
        log_(request.log),
        threads_(request.threads > 0 ? request.threads : static_cast<int>(config_.run.threads)) {}

  int execute();

 private:
  void start_fresh();
  bool resume(const RunCheckpoint& checkpoint);  // false: the run is complete
  void finish_outputs();
  void enter(Phase phase);
  void advance(std::int64_t steps);
  bool phase_logic();
  void observe();
  void append_row();
  void take_snapshot();
  void write_checkpoint();
  void report_progress();
  // Shear steps still to run: by count (run.steps), or by simulated time at
  // the current step (run.duration; the step changes as fragments appear).
  std::int64_t shear_steps_left() const;
  void break_grains();
  std::int64_t remaining_steps() const;
  SeriesContext series_context() const;

  const RunRequest& request_;
  Config config_;
  std::FILE* log_;
  int threads_;
  std::string config_text_;
  std::unique_ptr<Simulation> simulation_;
  std::optional<output::RunFile> file_;
  RunState state_;
  HealthLimits limits_;
  SnapshotStress stress_;
  Fragmentation fragmentation_{config_};
  double output_seconds_ = 0.0, kernel_seconds_ = 0.0, breakage_seconds_ = 0.0;
  // The kernel's phases over the same steps as kernel_seconds_ (Run::advance),
  // whichever simulation took them: not the forces computed between phases.
  PhaseTimes phase_times_;
  std::int64_t session_steps_ = 0;
  Clock::time_point last_flush_ = Clock::now();
  std::optional<Progress> progress_;
  std::optional<std::string> failure_;
  int failure_code_ = 0;
};

std::int64_t Run::shear_steps_left() const {
  if (config_.run.steps > 0)
    return state_.shear_start_step + config_.run.steps - simulation_->step_count();
  const double left = state_.shear_start_time + config_.run.duration - simulation_->time();
  return std::max<std::int64_t>(
      0, static_cast<std::int64_t>(std::llround(left / simulation_->settings().time_step)));
}

std::int64_t Run::remaining_steps() const {
  const std::int64_t step = simulation_->step_count();
  const std::int64_t shear = shear_steps(config_);
  const std::int64_t settle = config_.loading.compaction_settle_steps;
  switch (state_.phase) {
    case Phase::compaction:
      return settle + shear;
    case Phase::settling:
      return std::max<std::int64_t>(0, state_.phase_start_step + settle - step) + shear;
    case Phase::shearing:
      return std::max<std::int64_t>(0, shear_steps_left());
    case Phase::finished:
      return 0;
  }
  return 0;
}

SeriesContext Run::series_context() const {
  SeriesContext context;
  context.phase = state_.phase;
  context.shear_start_displacement = state_.shear_start_displacement;
  context.area = plate_area(config_);
  context.broken = state_.broken;
  context.breaks_given_up = state_.breaks_given_up;
  context.breaks_unconverged = state_.breaks_unconverged;
  context.breaks_waiting = state_.breaks_waiting;
  context.breakage_dissipation = state_.breakage_dissipation;
  return context;
}

void Run::start_fresh() {
  state_ = RunState{};
  state_.random.seed(static_cast<std::uint64_t>(config_.run.seed));
  // The sample is made and checked before anything is written: a particle
  // file that does not read, or whose grains overlap beyond reason, leaves no
  // run directory behind.
  const std::vector<sample::Grain> grains = make_sample(config_, state_.random);
  // Without preparation the sample is sheared as given, from step 0.
  state_.phase = config_.loading.prepare ? Phase::compaction : Phase::shearing;
  simulation_ = make_simulation(config_, state_.phase, threads_);
  populate_shear_cell(*simulation_, config_, grains);
  enter_phase(*simulation_, config_, state_.phase);
  prepare_fragmentation(*simulation_, config_, state_);
  const PlatePositions plates = plate_positions(*simulation_);
  state_.initial_thickness = plates.top - plates.bottom;
  simulation_->compute_forces();
  limits_.width = config_.sample.width;
  limits_.initial_thickness = state_.initial_thickness;
  if (const auto problem = check_health(*simulation_, config_, limits_)) throw BlowUp(*problem);

  std::filesystem::create_directories(request_.directory);
  output::write_file_atomically(config_path(request_.directory), config_text_);
  output::RunFileSettings settings;
  settings.config = config_text_;
  settings.overwrite = true;
  file_.emplace(output::RunFile::create(request_.directory, settings));
  append_row();
  write_checkpoint();
}

bool Run::resume(const RunCheckpoint& checkpoint) {
  state_ = checkpoint.run;
  simulation_ = make_simulation(config_, state_.phase, threads_);
  simulation_->restore_state(checkpoint.kernel);
  const std::int64_t step = simulation_->step_count();
  if (state_.phase == Phase::finished && shear_steps_left() <= 0) {
    fmt::print(log_,
               "{} finished at step {}; nothing to resume (give a longer run.duration or "
               "run.steps to shear on)\n",
               request_.directory.string(), step);
    return false;
  }
  file_.emplace(output::RunFile::open(request_.directory, output::Access::append));
  // The checkpoint was written before the end-of-run row and snapshot, which
  // a run that goes on must not keep: it takes its rows at their usual steps.
  std::int64_t keep_snapshots_to = step;
  if (state_.phase == Phase::finished) {
    state_.phase = Phase::shearing;
    if (!due(step, config_.run.snapshot_every)) keep_snapshots_to = step - 1;
  }
  file_->rewind(static_cast<std::size_t>(state_.series_rows),
                static_cast<std::size_t>(state_.breakage_events), keep_snapshots_to);
  fmt::print(log_, "resuming {} at step {} ({}, t = {:.6f} s)\n", request_.directory.string(), step,
             phase_name(state_.phase), simulation_->time());
  return true;
}

void Run::enter(Phase phase) {
  const std::int64_t step = simulation_->step_count();
  const Phase previous = state_.phase;
  state_.phase = phase;
  state_.phase_start_step = step;
  const bool new_law = phase_materials_differ(config_, previous, phase);
  // The new law holds another elastic energy in the same overlaps and springs
  // (U = 2/5 k_n δ² + ½ k_t |ξ|², k ∝ E*): a change from outside the contact
  // law, which the energy budget would otherwise take for friction.
  const double elastic_before = new_law ? simulation_->elastic_energy() : 0.0;
  if (new_law) {
    // A new modulus or friction means new law coefficients: carry the state
    // over into a simulation built with the phase's materials. The contact
    // springs are kept; the forces are recomputed with the new law.
    KernelState kernel = simulation_->save_state();
    kernel.rebuild_due = true;
    kernel.forces_due = true;
    simulation_ = make_simulation(config_, phase, threads_);
    simulation_->restore_state(kernel);
  }
  // The phase's time step; the end of the run keeps the one breakage has set.
  if (phase != Phase::finished) simulation_->set_time_step(phase_time_step(config_, phase));
  // The new law's forces now, with the top plate's backing wall where the next
  // step puts it, so that this step's observers (and the servo's first look)
  // read the new law's contacts rather than none.
  if (new_law) {
    follow_top_plate(*simulation_);
    simulation_->compute_forces();
    simulation_->rebase_elastic_energy(simulation_->elastic_energy() - elastic_before);
  }
  if (phase == Phase::shearing) {
    state_.shear_start_step = step;
    state_.shear_start_time = simulation_->time();
    state_.shear_start_displacement = simulation_->groups()[bottom_plate].displacement.x();
  }
  if (phase != Phase::finished) enter_phase(*simulation_, config_, phase);
  if (progress_) progress_->finish();
  const RigidGroup& top = simulation_->groups()[top_plate];
  const PlatePositions plates = plate_positions(*simulation_);
  fmt::print(log_, "step {}: {} begins; the top plate carries {:.3f} MPa, plates {:.4f} mm apart\n",
             step, phase_name(phase), top.contact_force.y() / plate_area(config_) * 1e-6,
             (plates.top - plates.bottom) * 1e3);
}

void Run::advance(std::int64_t steps) {
  const Clock::time_point started = Clock::now();
  const PhaseTimes phases_before = simulation_->phase_times();
  follow_top_plate(*simulation_);
  if (servo_updates_every_step(config_, state_.phase)) {
    // The pair results only for the last step, which the observers read.
    for (std::int64_t s = 0; s < steps; ++s) {
      update_servo(*simulation_, config_, state_.phase);
      simulation_->step(s + 1 == steps ? Simulation::PairResults::keep
                                       : Simulation::PairResults::skip);
    }
  } else {
    simulation_->run(steps);
  }
  session_steps_ += steps;
  phase_times_ += simulation_->phase_times() - phases_before;
  kernel_seconds_ += std::chrono::duration<double>(Clock::now() - started).count();
}

// Moves to the next phase when this one is done; false when the run cannot go on.
bool Run::phase_logic() {
  const std::int64_t step = simulation_->step_count();
  switch (state_.phase) {
    case Phase::compaction: {
      const double force = simulation_->groups()[top_plate].contact_force.y();
      if (force >= config::normal_force(config_)) {
        enter(config_.loading.compaction_settle_steps > 0 ? Phase::settling : Phase::shearing);
      } else if (step - state_.phase_start_step >= config_.loading.compaction_max_steps) {
        failure_ = fmt::format(
            "compaction did not reach loading.normal_stress = {:.4g} Pa within "
            "loading.compaction_max_steps = {} steps: the top plate carries {:.4g} Pa; allowed: "
            "raise loading.compaction_max_steps or loading.compaction_velocity",
            config_.loading.normal_stress, config_.loading.compaction_max_steps,
            force / plate_area(config_));
        failure_code_ = compaction_exit_code;
        return false;
      }
      break;
    }
    case Phase::settling:
      if (step - state_.phase_start_step >= config_.loading.compaction_settle_steps)
        enter(Phase::shearing);
      break;
    case Phase::shearing:
      if (shear_steps_left() <= 0) enter(Phase::finished);
      break;
    case Phase::finished:
      break;
  }
  return true;
}

void Run::append_row() {
  const SeriesSample sample = sample_series(*simulation_, series_context());
  file_->append_row(series_row(sample, file_->series_columns()));
  state_.series_rows = static_cast<std::int64_t>(file_->series_rows());
}

void Run::take_snapshot() {
  stress_.compute(*simulation_);
  write_snapshot(*file_, *simulation_, stress_.view());
}

// The last state in the series and as a snapshot, unless they were taken at this step anyway.
void Run::finish_outputs() {
  const std::int64_t step = simulation_->step_count();
  if (!due(step, config_.run.series_every)) append_row();
  if (config_.run.snapshot_every > 0 && !due(step, config_.run.snapshot_every)) take_snapshot();
  file_->flush();
}

void Run::observe() {
  const Clock::time_point started = Clock::now();
  const std::int64_t step = simulation_->step_count();
  if (due(step, config_.run.series_every)) append_row();
  if (step > 0 && due(step, config_.run.snapshot_every)) take_snapshot();
  if (std::chrono::duration<double>(Clock::now() - last_flush_).count() > flush_interval) {
    file_->flush();
    last_flush_ = Clock::now();
  }
  output_seconds_ += std::chrono::duration<double>(Clock::now() - started).count();
}

void Run::write_checkpoint() {
  const Clock::time_point started = Clock::now();
  file_->flush();  // every row the checkpoint counts is on disk before it
  write_run_checkpoint(checkpoint_path(request_.directory), config_text_, state_,
                       simulation_->save_state());
  output_seconds_ += std::chrono::duration<double>(Clock::now() - started).count();
}

// The breakage pass when it is due; a new time step is put in the series at once.
void Run::break_grains() {
  if (!fragmentation_.due(*simulation_, state_)) return;
  const Clock::time_point started = Clock::now();
  const breakage::PassResult result = fragmentation_.run(*simulation_, state_, *file_);
  if (!result.broken.empty()) {
    const double time_step = fragmentation_.time_step(*simulation_, state_);
    if (time_step != simulation_->settings().time_step) {
      simulation_->set_time_step(time_step);
      if (!due(simulation_->step_count(), config_.run.series_every)) append_row();
    }
  }
  breakage_seconds_ += std::chrono::duration<double>(Clock::now() - started).count();
}

void Run::report_progress() {
  if (!progress_) return;
  const RigidGroup& top = simulation_->groups()[top_plate];
  ProgressSample sample;
  sample.phase = state_.phase;
  sample.step = simulation_->step_count();
  sample.time = simulation_->time();
  const std::int64_t shear = shear_steps(config_);
  // By count (run.steps) or by simulated time (run.duration; the step may shrink).
  const double done =
      config_.run.steps > 0
          ? static_cast<double>(sample.step - state_.shear_start_step) / static_cast<double>(shear)
          : (simulation_->time() - state_.shear_start_time) / config_.run.duration;
  sample.shear_fraction = state_.phase == Phase::shearing
                              ? std::clamp(done, 0.0, 1.0)
                              : (state_.phase == Phase::finished ? 1.0 : 0.0);
  sample.friction =
      top.contact_force.y() != 0.0 ? top.contact_force.x() / top.contact_force.y() : 0.0;
  sample.normal_stress = top.contact_force.y() / plate_area(config_);
  sample.remaining_steps = remaining_steps();
  progress_->update(sample);
}

int Run::execute() {
  config_text_ = config::render_config(config_);
  const std::filesystem::path checkpoint = checkpoint_path(request_.directory);
  if (request_.resume && std::filesystem::exists(checkpoint)) {
    if (!resume(read_run_checkpoint(checkpoint))) {
      print_summary(log_, request_.directory, config_, RunTimes{});
      return 0;
    }
  } else {
    if (request_.resume)
      fmt::print(log_, "no checkpoint in {}: starting the run from the beginning\n",
                 request_.directory.string());
    start_fresh();
  }
  const std::int64_t grains = grain_count(*simulation_);
  limits_.width = config_.sample.width;
  limits_.initial_thickness = state_.initial_thickness;
  fmt::print(log_, "gouge run: {} grains, {} threads, force kernel {}, output {}\n", grains,
             simulation_->threads(), force_kernel_name(simulation_->force_kernel()),
             request_.directory.string());
  progress_.emplace(log_, request_.terminal, grains);

  const InterruptGuard interrupts;
  const Clock::time_point loop_started = Clock::now();
  while (state_.phase != Phase::finished) {
    const std::int64_t step = simulation_->step_count();
    std::int64_t steps = chunk_steps - step % chunk_steps;
    steps = std::min(steps, to_next(step, config_.run.series_every));
    steps = std::min(steps, to_next(step, config_.run.snapshot_every));
    steps = std::min(steps, to_next(step, config_.run.checkpoint_every));
    // The compaction ends at the first step the grains carry the target force:
    // at 5 m/s the plate moves 50 nm a step, a tenth of a typical overlap.
    if (state_.phase == Phase::compaction) steps = 1;
    if (state_.phase == Phase::settling)
      steps =
          std::min(steps, state_.phase_start_step + config_.loading.compaction_settle_steps - step);
    if (state_.phase == Phase::shearing) {
      steps = std::min(steps, shear_steps_left());
      steps = fragmentation_.steps_to_next(step, steps);
    }
    steps = std::max<std::int64_t>(steps, 1);
    advance(steps);

    const std::int64_t now = simulation_->step_count();
    const bool checkpoint_due = due(now, config_.run.checkpoint_every);
    if (checkpoint_due || due(now, config_.run.series_every)) {
      if (const auto problem = check_health(*simulation_, config_, limits_)) {
        failure_ = *problem;
        failure_code_ = blow_up_exit_code;
        break;
      }
    }
    break_grains();
    if (!phase_logic()) break;
    observe();
    if (state_.phase == Phase::finished) {
      write_checkpoint();
      finish_outputs();
    } else if (checkpoint_due) {
      write_checkpoint();
    }
    report_progress();
    if (const int signal = interrupt_signal(); signal != 0) {
      write_checkpoint();
      progress_->finish();
      fmt::print(log_,
                 "interrupted by signal {} at step {}: checkpoint written; continue with gouge run "
                 "--resume -o {}\n",
                 signal, now, request_.directory.string());
      file_->close();
      return 128 + signal;
    }
  }
  progress_->finish();
  if (request_.report != nullptr) {
    RunReport& report = *request_.report;
    report.loop_seconds = std::chrono::duration<double>(Clock::now() - loop_started).count();
    report.kernel_seconds = kernel_seconds_;
    report.output_seconds = output_seconds_;
    report.breakage_seconds = breakage_seconds_;
    report.steps = session_steps_;
    report.grains = grains;
    report.broken = state_.broken;
  }
  if (failure_) {
    file_->close();
    fmt::print(stderr, "gouge run: {}\n", *failure_);
    return failure_code_;
  }
  file_->close();
  print_summary(log_, request_.directory, config_,
                RunTimes{kernel_seconds_, output_seconds_, breakage_seconds_, session_steps_,
                         grains, phase_times_});
  return 0;
}

}  // namespace

std::filesystem::path config_path(const std::filesystem::path& directory) {
  return directory / "config.toml";
}

std::filesystem::path checkpoint_path(const std::filesystem::path& directory) {
  return directory / "checkpoint.h5";
}

int run_shear_cell(const RunRequest& request) {
  Run run(request);
  try {
    return run.execute();
  } catch (const BlowUp& problem) {
    fmt::print(stderr, "gouge run: {}\n", problem.what());
    return blow_up_exit_code;
  }
}

}  // namespace gouge::run
