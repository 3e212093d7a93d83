// gouge-bench: the kernel's benchmarks. The figure of merit is ns per
// grain-step on shear8k (bench/data/shear8k.md), with the phase split:
//   gouge-bench --benchmark_filter=shear8k
// Counters are per grain-step (ns) or per second; quote medians of repetitions
// (--benchmark_repetitions=5 --benchmark_report_aggregates_only=true).

#include <benchmark/benchmark.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>

#include <chrono>
#include <cmath>
#include <random>

#include "config/config.hpp"
#include "gouge/breakage/pass.hpp"
#include "run/driver.hpp"
#include "shear8k.hpp"

namespace {

using gouge::ForceKernel;

constexpr std::int64_t warm_up_steps = 200;

void report_phases(benchmark::State& state, const gouge::PhaseTimes& t, double grain_steps) {
  const double to_ns = 1e9 / grain_steps;
  state.counters["ns_per_grain_step"] = t.total() * to_ns;
  state.counters["integrate_ns"] = t.integrate * to_ns;
  state.counters["neighbour_ns"] = t.neighbour * to_ns;
  state.counters["force_ns"] = t.force * to_ns;
  state.counters["gather_ns"] = t.gather * to_ns;
  state.counters["rebuilds"] = static_cast<double>(t.rebuilds);
}

std::size_t grain_count(const gouge::Simulation& simulation) {
  std::size_t grains = 0;
  for (auto g : simulation.particles().group)
    grains += g < 0 ? 1 : 0;
  return grains;
}

// The timed steps and their phase times.
struct TimedSteps {
  std::int64_t steps = 0;
  gouge::PhaseTimes times;
};

// Steps shear8k once per benchmark iteration after a warm-up, as a run steps
// between observations: without the per-pair results, and so without writing
// the store's motion (Simulation::PairResults). Then one step more, untimed,
// that keeps them, for what the benchmark reads afterwards.
TimedSteps time_steps(benchmark::State& state, gouge::Simulation& simulation) {
  simulation.run(warm_up_steps);
  simulation.reset_phase_times();
  TimedSteps timed;
  for (auto _ : state) {
    simulation.step(gouge::Simulation::PairResults::skip);
    ++timed.steps;
  }
  timed.times = simulation.phase_times();
  simulation.step();
  return timed;
}

// One full step of shear8k: the figure everybody quotes. Args: threads, tiles in x.
void shear8k_step(benchmark::State& state, ForceKernel kernel) {
  gouge::bench::Shear8kOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.tiles_x = static_cast<int>(state.range(1));
  options.force_kernel = kernel;
  auto simulation = gouge::bench::make_shear8k(options);
  const TimedSteps timed = time_steps(state, *simulation);
  const std::int64_t steps = timed.steps;
  const double grain_steps =
      static_cast<double>(steps) * static_cast<double>(grain_count(*simulation));
  report_phases(state, timed.times, grain_steps);
  state.counters["grains"] = static_cast<double>(grain_count(*simulation));
  state.counters["threads"] = static_cast<double>(options.threads);
  state.SetItemsProcessed(steps * static_cast<std::int64_t>(grain_count(*simulation)));
}

// The cost of the energy budget: shear8k at one thread with tracking on.
void shear8k_energy(benchmark::State& state) {
  gouge::bench::Shear8kOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.track_energy = true;
  auto simulation = gouge::bench::make_shear8k(options);
  const TimedSteps timed = time_steps(state, *simulation);
  report_phases(state, timed.times,
                static_cast<double>(timed.steps) * static_cast<double>(grain_count(*simulation)));
}

// The contact kernel alone: pairs and contacts per second in the force pass.
void contact_kernel(benchmark::State& state, ForceKernel kernel) {
  gouge::bench::Shear8kOptions options;
  options.threads = 1;
  options.force_kernel = kernel;
  auto simulation = gouge::bench::make_shear8k(options);
  const TimedSteps timed = time_steps(state, *simulation);
  const std::int64_t steps = timed.steps;
  const double seconds = timed.times.force;
  const double contacts = static_cast<double>(simulation->contact_count());
  const double pairs = static_cast<double>(simulation->pairs().count);
  state.counters["contacts_per_second"] = contacts * static_cast<double>(steps) / seconds;
  state.counters["pairs_per_second"] = pairs * static_cast<double>(steps) / seconds;
  state.counters["ns_per_pair"] = seconds * 1e9 / (pairs * static_cast<double>(steps));
}

void neighbour_build(benchmark::State& state) {
  gouge::bench::Shear8kOptions options;
  options.threads = static_cast<int>(state.range(0));
  auto simulation = gouge::bench::make_shear8k(options);
  simulation->run(10);
  for (auto _ : state)
    simulation->rebuild_neighbours();
  state.counters["pairs"] = static_cast<double>(simulation->pairs().count);
}

// `gouge run` on shear8k, sheared at once from the packing as the kernel
// benchmark does (loading.prepare = false), against the kernel alone
// (shear8k_step/simd_energy: the same kernel work, energy budget on). The
// figure is the step loop's wall time per grain-step with every output in it:
// series rows, snapshots (with the particle stresses) and the final
// checkpoint; set-up (reading the packing, the first checkpoint) is left out
// as it does not grow with the run. Args: threads, steps between series rows,
// steps between snapshots; 8000 steps per run.
void gouge_run_shear8k(benchmark::State& state) {
  gouge::config::Config config = gouge::config::default_config();
  config.sample.particle_file = gouge::bench::shear8k_default_path();
  config.sample.length = 11e-3;
  config.run.steps = 8000;
  config.run.series_every = state.range(1);
  config.run.snapshot_every = state.range(2);
  config.run.checkpoint_every = 0;
  config.loading.prepare = false;
  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / ("gouge-bench-run-" + std::to_string(getpid()));
  std::FILE* quiet = std::fopen("/dev/null", "w");
  gouge::run::RunReport total;
  for (auto _ : state) {
    std::filesystem::remove_all(directory);
    config.run.output_directory = directory.string();
    gouge::run::RunReport report;
    gouge::run::RunRequest request;
    request.config = config;
    request.directory = directory;
    request.threads = static_cast<int>(state.range(0));
    request.log = quiet;
    request.report = &report;
    if (gouge::run::run_shear_cell(request) != 0) state.SkipWithError("gouge run failed");
    state.SetIterationTime(report.loop_seconds);
    total.loop_seconds += report.loop_seconds;
    total.kernel_seconds += report.kernel_seconds;
    total.output_seconds += report.output_seconds;
    total.steps += report.steps;
    total.grains = report.grains;
  }
  std::fclose(quiet);
  std::filesystem::remove_all(directory);
  const double to_ns = 1e9 / (static_cast<double>(total.steps) * static_cast<double>(total.grains));
  state.counters["ns_per_grain_step"] = total.loop_seconds * to_ns;
  state.counters["kernel_ns"] = total.kernel_seconds * to_ns;
  state.counters["output_ns"] = total.output_seconds * to_ns;
  state.counters["threads"] = static_cast<double>(state.range(0));
}

// The paper's breakage law for the shear8k grains at q_crit = MPa (0: inf):
// Weibull m = 2.17, d0 = 250 µm; grains below 70 µm do not break.
gouge::breakage::BreakageSettings shear8k_breakage(std::int64_t critical_strength_MPa) {
  gouge::breakage::BreakageSettings settings;
  settings.law = {
      critical_strength_MPa > 0 ? static_cast<double>(critical_strength_MPa) * 1e6 : INFINITY, 2.17,
      250e-6};
  settings.min_diameter = 70e-6;
  settings.fragment_material = 0;
  return settings;
}

// The breakage pass on shear8k after 200 steps of shear, from the same state
// every iteration (restored outside the timing), with grain strengths from
// q_crit = range(0) MPa (0: inf, the cost of only computing the stresses).
// Its cost amortised over the paper's check interval of 5000 steps is
// amortised_ns_per_grain_step, to set against shear8k_step's ns_per_grain_step.
void breakage_pass_shear8k(benchmark::State& state) {
  gouge::bench::Shear8kOptions options;
  options.threads = static_cast<int>(state.range(1));
  options.track_energy = true;
  auto simulation = gouge::bench::make_shear8k(options);
  const gouge::breakage::BreakageSettings settings = shear8k_breakage(state.range(0));
  std::mt19937_64 random(1);
  gouge::breakage::assign_strengths(*simulation, settings.law, random);
  simulation->run(200);
  const gouge::KernelState start = simulation->save_state();
  const std::mt19937_64 start_random = random;
  gouge::breakage::PassBuffers buffers;
  double broken = 0.0, seconds = 0.0;
  for (auto _ : state) {
    simulation->restore_state(start);
    simulation->compute_forces();
    random = start_random;
    const auto started = std::chrono::steady_clock::now();
    const auto result = gouge::breakage::breakage_pass(*simulation, settings, random, buffers);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    state.SetIterationTime(elapsed);
    seconds += elapsed;
    broken += static_cast<double>(result.broken.size());
  }
  const double passes = static_cast<double>(state.iterations());
  state.counters["broken"] = broken / passes;
  state.counters["amortised_ns_per_grain_step"] =
      seconds / passes * 1e9 / (5000.0 * static_cast<double>(grain_count(*simulation)));
}

// What breakage adds to a run of shear8k: `passes` check intervals of 5000
// steps (the paper's), each followed by a breakage pass, from strengths drawn
// at q_crit = range(0) MPa; the energy budget is on, as in `gouge run`. The
// first pass finds every grain already above its strength (the burst a run
// sees when breakage starts); later passes find the grains newly loaded past
// theirs and retry those given up before. pass_percent is the passes' time
// over the stepping's: the figure the issue bounds at 2%.
void breakage_run_shear8k(benchmark::State& state) {
  constexpr std::int64_t interval = 5000;
  constexpr int passes = 4;
  gouge::bench::Shear8kOptions options;
  options.threads = static_cast<int>(state.range(1));
  options.track_energy = true;
  const gouge::breakage::BreakageSettings settings = shear8k_breakage(state.range(0));
  double step_seconds = 0.0, pass_seconds = 0.0, first_pass = 0.0, broken = 0.0, given_up = 0.0;
  std::int64_t grain_steps = 0;
  for (auto _ : state) {
    auto simulation = gouge::bench::make_shear8k(options);
    std::mt19937_64 random(1);
    gouge::breakage::assign_strengths(*simulation, settings.law, random);
    gouge::breakage::PassBuffers buffers;
    double elapsed = 0.0;
    const auto seconds = [](auto&& work) {
      const auto started = std::chrono::steady_clock::now();
      work();
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    };
    for (int pass = 0; pass < passes; ++pass) {
      grain_steps += interval * static_cast<std::int64_t>(grain_count(*simulation));
      const double stepping = seconds([&] { simulation->run(interval); });
      gouge::breakage::PassResult result;
      const double checking = seconds(
          [&] { result = gouge::breakage::breakage_pass(*simulation, settings, random, buffers); });
      step_seconds += stepping;
      pass_seconds += checking;
      if (pass == 0) first_pass += checking;
      broken += static_cast<double>(result.broken.size());
      given_up += static_cast<double>(result.given_up);
      elapsed += stepping + checking;
    }
    state.SetIterationTime(elapsed);
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["pass_percent"] = 100.0 * pass_seconds / step_seconds;
  state.counters["first_pass_ms"] = 1e3 * first_pass / runs;
  state.counters["later_pass_ms"] = 1e3 * (pass_seconds - first_pass) / (runs * (passes - 1));
  state.counters["step_ns_per_grain_step"] = 1e9 * step_seconds / static_cast<double>(grain_steps);
  state.counters["broken"] = broken / runs;
  state.counters["given_up"] = given_up / runs;
}

}  // namespace

BENCHMARK(breakage_pass_shear8k)
    ->Name("breakage_pass/shear8k")
    ->ArgNames({"q_crit_MPa", "threads"})
    ->Args({0, 1})
    ->Args({40, 1})
    ->Args({25, 1})
    ->Iterations(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(breakage_run_shear8k)
    ->Name("breakage_run/shear8k")
    ->ArgNames({"q_crit_MPa", "threads"})
    ->Args({40, 1})
    ->Args({25, 1})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(gouge_run_shear8k)
    ->Name("gouge_run/shear8k")
    ->ArgNames({"threads", "series_every", "snapshot_every"})
    ->Args({1, 1000, 4000})
    ->Args({2, 1000, 4000})
    ->Args({1, 100, 1000})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(shear8k_step, simd, ForceKernel::automatic)
    ->ArgNames({"threads", "tiles"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Iterations(4000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(shear8k_step, scalar, ForceKernel::scalar)
    ->ArgNames({"threads", "tiles"})
    ->Args({1, 1})
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(shear8k_step, scaling, ForceKernel::automatic)
    ->Name("scaling")
    ->ArgNames({"threads", "tiles"})
    ->Args({1, 1})
    ->Args({1, 4})
    ->Args({1, 16})
    ->Iterations(400)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(shear8k_energy)
    ->Name("shear8k_step/simd_energy")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(4000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(contact_kernel, scalar, ForceKernel::scalar)
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(contact_kernel, sse4_2, ForceKernel::sse4_2)
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(contact_kernel, avx2, ForceKernel::avx2)
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(contact_kernel, avx512, ForceKernel::avx512)
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(neighbour_build)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
