// machine/interruptions: how much of one CPU's time a busy thread loses to
// whatever runs instead of it (interrupts, the host of a virtual machine, any
// other process: run it on an otherwise idle machine), as gaps in a loop that
// only reads the clock. Quote it beside the timings: the step benchmarks report
// wall time per step, and a gap in either thread's slice delays a two-thread
// step by all of it. On the 2-core machines here (2026-12-18) 2.1-4.0% of each
// CPU went this way in readings over one afternoon: some 1150 gaps a second of
// 15-30 µs (a 1 kHz timer tick, lengthened by the host) and some 1000 of
// 2-4 µs. In a trace of shear8k steps at one thread, the steps such a tick hit
// (one in five or six) took 25.3 ns per grain-step at the 90th percentile
// against a median of 21.8, and the mean over steps was 4.6% above the median.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "pin.hpp"

namespace {

// Arg: the CPU. Each iteration spins for half a second; a gap is a step of
// the clock longer than `threshold` between two reads that are otherwise tens
// of nanoseconds apart (ns_per_read); gaps shorter than the threshold are not
// counted, so the loss is a lower bound.
void interruptions(benchmark::State& state) {
  const int cpu = static_cast<int>(state.range(0));
  gouge::bench::SavedAffinity previous;
  if (const std::string failed = gouge::bench::pin_after_saving(previous, cpu); !failed.empty()) {
    state.SkipWithError(failed.c_str());
    return;
  }
  using clock = std::chrono::steady_clock;
  constexpr auto span = std::chrono::milliseconds(500);     // per iteration
  constexpr auto threshold = std::chrono::microseconds(1);  // a read this late is a gap
  std::int64_t gaps = 0, reads = 0;
  clock::duration lost{0}, longest{0}, spun{0};
  for (auto _ : state) {
    const auto start = clock::now();
    auto last = start;
    while (last - start < span) {
      const auto now = clock::now();
      ++reads;
      const auto step = now - last;
      if (step > threshold) {
        ++gaps;
        lost += step;
        if (step > longest) longest = step;
      }
      last = now;
    }
    spun += last - start;
  }
  if (!previous.restore()) {
    state.SkipWithError(gouge::bench::restore_failed);
    return;
  }
  const double seconds = std::chrono::duration<double>(spun).count();
  const double lost_seconds = std::chrono::duration<double>(lost).count();
  const double ns_per_read = 1e9 * (seconds - lost_seconds) / static_cast<double>(reads - gaps);
  // A clock this slow to read (no vDSO) makes every read a gap: nothing measured.
  if (ns_per_read > 200.0) {
    state.SkipWithError(("the clock takes " + std::to_string(ns_per_read) +
                         " ns to read, too slow to see gaps of a microsecond")
                            .c_str());
    return;
  }
  state.counters["lost_percent"] = 100.0 * lost_seconds / seconds;
  state.counters["gaps_per_second"] = static_cast<double>(gaps) / seconds;
  state.counters["mean_gap_us"] = gaps > 0 ? 1e6 * lost_seconds / static_cast<double>(gaps) : 0.0;
  state.counters["longest_gap_us"] = 1e6 * std::chrono::duration<double>(longest).count();
  state.counters["ns_per_read"] = ns_per_read;
}

}  // namespace

BENCHMARK(interruptions)
    ->Name("machine/interruptions")
    ->ArgName("cpu")
    ->Arg(0)
    ->Arg(1)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
