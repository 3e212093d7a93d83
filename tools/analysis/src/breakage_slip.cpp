// Fragmentation events and their breakage–slip type (breakage_slip.hpp).
#include "gouge/analysis/breakage_slip.hpp"

#include <cmath>

namespace gouge::analysis {

std::vector<FragmentationEvent> group_fragmentation(std::span<const double> time,
                                                    std::span<const std::int64_t> step) {
  std::vector<FragmentationEvent> events;
  for (std::size_t row = 0; row < step.size(); ++row) {
    if (events.empty() || events.back().step != step[row])
      events.push_back({.time = time[row], .step = step[row]});
    ++events.back().broken;
  }
  return events;
}

void classify(std::span<FragmentationEvent> events, std::span<const SlipEvent> slips,
              std::span<const SlipEvent> microslips, const TypeWindows& windows) {
  for (FragmentationEvent& event : events) {
    event.type = 0;
    event.slip = -1;
    const double t = event.time;
    for (std::size_t k = 0; k < slips.size() && event.type == 0; ++k)
      if (std::abs(t - slips[k].start_time) <= windows.onset) {
        event.type = 2;
        event.slip = static_cast<std::int64_t>(k);
      }
    for (std::size_t k = 0; k < slips.size() && event.type == 0; ++k)
      if (t > slips[k].start_time + windows.onset && t <= slips[k].end_time + windows.after) {
        event.type = 3;
        event.slip = static_cast<std::int64_t>(k);
      }
    for (std::size_t k = 0; k < microslips.size() && event.type == 0; ++k)
      if (std::abs(microslips[k].start_time - t) <= windows.onset) event.type = 1;
  }
}

}  // namespace gouge::analysis
