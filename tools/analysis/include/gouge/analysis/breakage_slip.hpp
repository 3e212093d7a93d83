#pragma once
// How fragmentation events relate to slips: the three types of paper §3.4
// (Fig. 9b).
//
// A fragmentation event is one breakage pass that broke grains: all broken
// grains of one step. Its type, tried in this order:
//   2  it triggers a major slip: it falls within `onset` before or after the
//      start (first peak) of a slip event: |t − start| <= onset;
//   3  it follows a major slip: after that, up to the slip's end plus
//      `after`: start + onset < t <= end + after;
//   1  it triggers a microslip: a microslip starts within `onset` of it:
//      |microslip start − t| <= onset;
//   0  none of these (no slip responds to it).
// The windows are seconds on the series' clock; the analysis writes them into
// its output beside the types.

#include <cstdint>
#include <span>
#include <vector>

#include "gouge/analysis/slip_events.hpp"

namespace gouge::analysis {

struct FragmentationEvent {
  double time = 0.0;  // s
  std::int64_t step = 0;
  std::int64_t broken = 0;  // grains broken in this pass
  int type = 0;             // 0, 1, 2 or 3 (above)
  std::int64_t slip = -1;   // index of the slip event of type 2 or 3, else −1
};

// Groups broken grains (one time and step each, in time order) into
// fragmentation events, one per distinct step.
std::vector<FragmentationEvent> group_fragmentation(std::span<const double> time,
                                                    std::span<const std::int64_t> step);

struct TypeWindows {
  double onset = 1e-4;  // s
  double after = 5e-4;  // s
};

// Sets type and slip of every event.
void classify(std::span<FragmentationEvent> events, std::span<const SlipEvent> slips,
              std::span<const SlipEvent> microslips, const TypeWindows& windows);

}  // namespace gouge::analysis
