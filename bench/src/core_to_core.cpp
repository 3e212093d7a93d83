// machine/core_to_core: how long one cache line takes to go from one core to
// another and back, the cost every cache line two threads share pays (the
// force sums and records where the threads' blocks meet, the fork and join of
// each parallel loop). It is what bounds shear8k's two-thread speed-up on a
// given machine: on the 2-core machines here one way took 209-249 ns most of
// the time (some 800 cycles at 3.3 GHz) and 54-97 ns at others, the same
// machine within the hour (2026-12-18), with 1.42x and 1.75x from one thread to
// two on shear8k.

#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "pin.hpp"

namespace {

using gouge::bench::pin_to;

// Args: the two CPUs. The main thread writes odd values and waits for the
// next even one; the partner answers each odd value with the even one after.
void core_to_core(benchmark::State& state) {
  const int first = static_cast<int>(state.range(0)), second = static_cast<int>(state.range(1));
  if (!gouge::bench::available(second)) {
    state.SkipWithError(
        ("CPU " + std::to_string(second) + " is not available to this process").c_str());
    return;
  }
  gouge::bench::SavedAffinity previous;
  if (const std::string failed = gouge::bench::pin_after_saving(previous, first); !failed.empty()) {
    state.SkipWithError(failed.c_str());
    return;
  }
  constexpr std::int64_t trips = 100000;  // per iteration
  alignas(64) std::atomic<std::int64_t> line{0};
  std::atomic<bool> partner_pinned{false};
  std::thread partner([&] {
    partner_pinned = pin_to(second);
    for (std::int64_t value = 1;; value += 2) {
      std::int64_t seen = 0;
      do {
        seen = line.load(std::memory_order_acquire);
        if (seen < 0) return;  // done
      } while (seen < value);
      line.store(value + 1, std::memory_order_release);
    }
  });
  std::int64_t value = 1;
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for (std::int64_t t = 0; t < trips; ++t, value += 2) {
      line.store(value, std::memory_order_release);
      while (line.load(std::memory_order_acquire) != value + 1) {
      }
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  line.store(-1, std::memory_order_release);
  partner.join();
  if (!previous.restore()) {
    state.SkipWithError(gouge::bench::restore_failed);
    return;
  }
  if (!partner_pinned) {
    state.SkipWithError("could not pin the partner thread");
    return;
  }
  const double round_trips = static_cast<double>(state.iterations()) * static_cast<double>(trips);
  state.counters["round_trip_ns"] = seconds * 1e9 / round_trips;
  state.counters["one_way_ns"] = seconds * 1e9 / (2.0 * round_trips);
}

}  // namespace

BENCHMARK(core_to_core)
    ->Name("machine/core_to_core")
    ->ArgNames({"cpu", "cpu"})
    ->Args({0, 1})
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
