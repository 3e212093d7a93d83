// Drops, slip events and recurrence times of a friction series
// (slip_events.hpp says what each is).
#include "gouge/analysis/slip_events.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gouge::analysis {

std::vector<Drop> find_drops(std::span<const double> friction, double reversal) {
  std::vector<Drop> drops;
  if (friction.empty()) return drops;
  // A two-state walk with hysteresis: rising tracks the highest value since
  // the last trough, falling the lowest since the last peak; a state ends
  // only when the series moves more than `reversal` the other way.
  bool falling = false;
  std::size_t peak = 0, trough = 0;
  auto record = [&] {
    if (friction[peak] > friction[trough])
      drops.push_back({peak, trough, friction[peak] - friction[trough]});
  };
  for (std::size_t row = 1; row < friction.size(); ++row) {
    const double value = friction[row];
    if (!falling) {
      if (value >= friction[peak]) {
        peak = row;
      } else if (value < friction[peak] - reversal) {
        falling = true;
        trough = row;
      }
    } else {
      if (value <= friction[trough]) {
        trough = row;
      } else if (value > friction[trough] + reversal) {
        record();
        falling = false;
        peak = row;
      }
    }
  }
  if (falling) record();
  return drops;
}

namespace {

// The largest fall max_{i<j} μ_i − μ_j over rows [first, last].
double largest_fall(std::span<const double> friction, std::size_t first, std::size_t last) {
  double highest = friction[first], fall = 0.0;
  for (std::size_t row = first + 1; row <= last; ++row) {
    fall = std::max(fall, highest - friction[row]);
    highest = std::max(highest, friction[row]);
  }
  return fall;
}

SlipEvent make_event(const SeriesView& series, std::span<const double> breakage_times,
                     std::size_t first, std::size_t last) {
  SlipEvent event;
  event.start = first;
  event.end = last;
  event.start_time = series.time[first];
  event.end_time = series.time[last];
  event.start_step = series.step[first];
  event.end_step = series.step[last];
  event.friction_drop = largest_fall(series.friction, first, last);
  event.thickness_change = series.thickness[last] - series.thickness[first];
  event.elastic_energy_change = series.elastic_energy[last] - series.elastic_energy[first];
  event.kinetic_energy_change = series.kinetic_energy[last] - series.kinetic_energy[first];
  event.kinetic_energy_peak = *std::max_element(series.kinetic_energy.begin() + first,
                                                series.kinetic_energy.begin() + last + 1);
  event.broken = std::count_if(breakage_times.begin(), breakage_times.end(), [&](double time) {
    return time >= event.start_time && time <= event.end_time;
  });
  return event;
}

}  // namespace

std::vector<SlipEvent> find_slip_events(const SeriesView& series,
                                        std::span<const double> breakage_times,
                                        const SlipSettings& settings) {
  std::vector<SlipEvent> events;
  std::size_t first = 0, last = 0;
  bool open = false;
  for (const Drop& drop : find_drops(series.friction, settings.reversal)) {
    if (drop.size <= settings.threshold) continue;
    if (open && series.step[drop.peak] - series.step[last] <= settings.merge_steps) {
      last = drop.trough;  // joins the open event
      continue;
    }
    if (open) events.push_back(make_event(series, breakage_times, first, last));
    first = drop.peak;
    last = drop.trough;
    open = true;
  }
  if (open) events.push_back(make_event(series, breakage_times, first, last));
  return events;
}

std::vector<SlipEvent> find_microslips(const SeriesView& series,
                                       std::span<const double> breakage_times,
                                       const SlipSettings& settings, double microslip_min) {
  std::vector<SlipEvent> microslips;
  for (const Drop& drop : find_drops(series.friction, settings.reversal))
    if (drop.size >= microslip_min && drop.size <= settings.threshold)
      microslips.push_back(make_event(series, breakage_times, drop.peak, drop.trough));
  return microslips;
}

Recurrence recurrence(std::span<const SlipEvent> events) {
  Recurrence result;
  for (std::size_t k = 1; k < events.size(); ++k)
    result.intervals.push_back(events[k].start_time - events[k - 1].start_time);
  const double n = static_cast<double>(result.intervals.size());
  constexpr double none = std::numeric_limits<double>::quiet_NaN();
  result.mean = none;
  result.deviation = none;
  if (n >= 1) {
    double sum = 0.0;
    for (double interval : result.intervals)
      sum += interval;
    result.mean = sum / n;
  }
  if (n >= 2) {
    double square = 0.0;
    for (double interval : result.intervals)
      square += (interval - result.mean) * (interval - result.mean);
    result.deviation = std::sqrt(square / (n - 1));
  }
  return result;
}

}  // namespace gouge::analysis
