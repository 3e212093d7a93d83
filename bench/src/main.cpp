// gouge-bench: the kernel's benchmarks. The figure of merit is ns per
// grain-step on shear8k (bench/data/shear8k.md), with the phase split:
//   gouge-bench --benchmark_filter=shear8k
// Counters are per grain-step (ns) or per second; quote medians of repetitions
// (--benchmark_repetitions=5 --benchmark_report_aggregates_only=true).

#include <benchmark/benchmark.h>

#include "shear8k.hpp"

namespace {

using gouge::ForceKernel;

constexpr std::int64_t warm_up_steps = 200;

void report_phases(benchmark::State& state, const gouge::Simulation& simulation,
                   double grain_steps) {
  const gouge::PhaseTimes& t = simulation.phase_times();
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

// Steps shear8k once per benchmark iteration after a warm-up; phase times
// cover the timed steps only. Returns the number of timed steps.
std::int64_t time_steps(benchmark::State& state, gouge::Simulation& simulation) {
  simulation.run(warm_up_steps);
  simulation.reset_phase_times();
  std::int64_t steps = 0;
  for (auto _ : state) {
    simulation.step();
    ++steps;
  }
  return steps;
}

// One full step of shear8k: the figure everybody quotes. Args: threads, tiles in x.
void shear8k_step(benchmark::State& state, ForceKernel kernel) {
  gouge::bench::Shear8kOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.tiles_x = static_cast<int>(state.range(1));
  options.force_kernel = kernel;
  auto simulation = gouge::bench::make_shear8k(options);
  const std::int64_t steps = time_steps(state, *simulation);
  const double grain_steps =
      static_cast<double>(steps) * static_cast<double>(grain_count(*simulation));
  report_phases(state, *simulation, grain_steps);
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
  const std::int64_t steps = time_steps(state, *simulation);
  report_phases(state, *simulation,
                static_cast<double>(steps) * static_cast<double>(grain_count(*simulation)));
}

// The contact kernel alone: pairs and contacts per second in the force pass.
void contact_kernel(benchmark::State& state, ForceKernel kernel) {
  gouge::bench::Shear8kOptions options;
  options.threads = 1;
  options.force_kernel = kernel;
  auto simulation = gouge::bench::make_shear8k(options);
  const std::int64_t steps = time_steps(state, *simulation);
  const double seconds = simulation->phase_times().force;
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

}  // namespace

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
