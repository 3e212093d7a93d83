#pragma once
// Progress of a long run. On a terminal one live line, rewritten about twice a
// second: phase, simulated time, steps per second, ns per grain-step, current
// friction and ETA. Otherwise (a log file, a batch job) a plain line at every
// phase change and every 5% of the shear.

#include <chrono>
#include <cstdint>
#include <cstdio>

#include "run/phase.hpp"

namespace gouge::run {

struct ProgressSample {
  Phase phase = Phase::compaction;
  std::int64_t step = 0;
  double time = 0.0;            // s, simulated time since the run began
  double shear_fraction = 0.0;  // of the shear done, 0–1
  double friction = 0.0;
  double normal_stress = 0.0;  // Pa
  // Steps still to run, the phases after this one included; during compaction
  // (whose length is not known in advance) the count after compaction.
  std::int64_t remaining_steps = 0;
};

class Progress {
 public:
  // terminal: whether `stream` is a terminal (live line) or not (plain lines).
  Progress(std::FILE* stream, bool terminal, std::int64_t grains);
  // Call often (after every chunk of steps); it prints when it is time to.
  void update(const ProgressSample& sample);
  // Ends the live line so later output starts on a fresh one.
  void finish();

 private:
  void print(const ProgressSample& sample);
  using Clock = std::chrono::steady_clock;
  std::FILE* stream_;
  bool terminal_;
  std::int64_t grains_;
  Clock::time_point last_print_, rate_start_;
  std::int64_t rate_start_step_ = -1;
  double steps_per_second_ = 0.0;
  Phase last_phase_ = Phase::finished;
  int last_percent_ = -1;
  bool line_open_ = false;
};

}  // namespace gouge::run
