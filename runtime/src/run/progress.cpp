// Progress lines (progress.hpp).

#include "run/progress.hpp"

#include <cmath>
#include <string>

#include <fmt/core.h>

namespace gouge::run {

namespace {

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const auto total = static_cast<long long>(std::llround(seconds));
  if (total >= 3600) return fmt::format("{}h{:02}m", total / 3600, (total / 60) % 60);
  if (total >= 60) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}

}  // namespace

Progress::Progress(std::FILE* stream, bool terminal, std::int64_t grains)
    : stream_(stream), terminal_(terminal), grains_(grains) {
  last_print_ = rate_start_ = Clock::now();
}

void Progress::update(const ProgressSample& sample) {
  const Clock::time_point now = Clock::now();
  if (rate_start_step_ < 0) {
    rate_start_step_ = sample.step;
    rate_start_ = now;
  }
  const double since_start = std::chrono::duration<double>(now - rate_start_).count();
  // The rate over the last few seconds: restart its window every 10 s.
  if (since_start > 0.5)
    steps_per_second_ = static_cast<double>(sample.step - rate_start_step_) / since_start;
  if (since_start > 10.0) {
    rate_start_step_ = sample.step;
    rate_start_ = now;
  }
  bool due = false;
  if (sample.phase != last_phase_) due = true;
  if (terminal_) {
    due = due || std::chrono::duration<double>(now - last_print_).count() >= 0.5;
  } else if (sample.phase == Phase::shearing) {
    const int percent = static_cast<int>(std::floor(sample.shear_fraction * 20.0)) * 5;
    if (percent != last_percent_) due = true;
    last_percent_ = percent;
  }
  if (!due) return;
  last_phase_ = sample.phase;
  last_print_ = now;
  print(sample);
}

void Progress::print(const ProgressSample& sample) {
  const double rate = steps_per_second_;
  const double ns_per_grain_step =
      rate > 0.0 && grains_ > 0 ? 1e9 / (rate * static_cast<double>(grains_)) : std::nan("");
  const std::string eta =
      fmt::format("{}{}", sample.phase == Phase::compaction ? ">" : "",
                  duration_text(rate > 0.0 ? static_cast<double>(sample.remaining_steps) / rate
                                           : std::nan("")));
  const std::string speed =
      rate > 0.0 ? fmt::format("{:8.0f} steps/s  {:6.1f} ns/grain-step", rate, ns_per_grain_step)
                 : std::string("       - steps/s       - ns/grain-step");
  const std::string line = fmt::format(
      "{:<10} step {:>10}  t {:.5f} s  {:5.1f}%  {}  friction {:6.3f}  {:6.2f} MPa  ETA {}",
      phase_name(sample.phase), sample.step, sample.time, 100.0 * sample.shear_fraction, speed,
      sample.friction, sample.normal_stress * 1e-6, eta);
  if (terminal_) {
    std::fprintf(stream_, "\r%s\033[K", line.c_str());
    line_open_ = true;
  } else {
    std::fprintf(stream_, "%s\n", line.c_str());
  }
  std::fflush(stream_);
}

void Progress::finish() {
  if (line_open_) std::fprintf(stream_, "\n");
  line_open_ = false;
  std::fflush(stream_);
}

}  // namespace gouge::run
