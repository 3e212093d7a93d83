#pragma once
// Slip events in a friction series (paper §3, Fig. 6 inset; DESIGN §6).
//
// A drop is the fall of μ from a local maximum to the next local minimum.
// `reversal` makes the extrema robust to noise: inside a fall, a rise of at
// most `reversal` above the lowest value so far does not end the drop, and in
// a rise, a dip of at most `reversal` does not start one. With reversal = 0
// every strictly falling stretch is a drop.
//
// A slip event is one or more drops larger than the threshold that follow each
// other within `merge_steps` (from the trough of one to the peak of the next);
// its friction drop is the largest fall inside it, max over i < j of
// μ_i − μ_j from its first peak to its last trough (the paper's "maximum change
// of friction"). Drops at or below the threshold are not slips; the ones of at
// least `microslip_min` are the microslips the breakage–slip types use.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace gouge::analysis {

// A window of a run's series, rows in time order; every span has one value
// per row.
struct SeriesView {
  std::span<const double> time;            // s since shearing began
  std::span<const std::int64_t> step;      // step number
  std::span<const double> friction;        // μ
  std::span<const double> thickness;       // m
  std::span<const double> elastic_energy;  // J
  std::span<const double> kinetic_energy;  // J
};

struct Drop {
  std::size_t peak = 0, trough = 0;  // row indices, peak < trough
  double size = 0.0;                 // μ[peak] − μ[trough] > 0
};

// Every drop of the friction series, in order.
std::vector<Drop> find_drops(std::span<const double> friction, double reversal);

struct SlipSettings {
  double threshold = 0.01;           // a drop must exceed it to be a slip
  std::int64_t merge_steps = 50000;  // drops this close (steps) are one event
  double reversal = 0.0;             // noise tolerance of the extrema (see above)
};

struct SlipEvent {
  std::size_t start = 0, end = 0;           // rows: the first peak and the last trough
  double start_time = 0.0, end_time = 0.0;  // s
  std::int64_t start_step = 0, end_step = 0;
  double friction_drop = 0.0;          // largest fall inside the event (> threshold)
  double thickness_change = 0.0;       // m, end − start
  double elastic_energy_change = 0.0;  // J, end − start
  double kinetic_energy_change = 0.0;  // J, end − start
  double kinetic_energy_peak = 0.0;    // J, the largest value inside the event
  std::int64_t broken = 0;             // grains broken in [start_time, end_time]
};

// The slip events of the series. breakage_times: the time (s, on the series'
// clock) of every broken grain, in any order; it fills SlipEvent::broken.
std::vector<SlipEvent> find_slip_events(const SeriesView& series,
                                        std::span<const double> breakage_times,
                                        const SlipSettings& settings);

// Drops with microslip_min <= size <= threshold, as events of one drop each
// (merging does not apply to them).
std::vector<SlipEvent> find_microslips(const SeriesView& series,
                                       std::span<const double> breakage_times,
                                       const SlipSettings& settings, double microslip_min);

// Recurrence times: the intervals between the start times of successive
// events. mean and deviation (the sample standard deviation, n − 1) are NaN
// when there are too few intervals (none, or one for the deviation).
struct Recurrence {
  std::vector<double> intervals;  // s
  double mean = 0.0, deviation = 0.0;
};
Recurrence recurrence(std::span<const SlipEvent> events);

}  // namespace gouge::analysis
