// Fragmentation events and their types (breakage_slip.hpp) on hand-made
// breakage records and slip events. The windows and times are dyadic
// (onset 2^-13 s, after 2^-11 s, times multiples of 2^-20 s), so that every
// boundary |t − start| = onset, t = start + onset and t = end + after is
// exact in floating point and the inclusive/exclusive ends are tested as the
// header states them.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <ios>
#include <vector>

#include "gouge/analysis/breakage_slip.hpp"
#include "gouge/analysis/slip_events.hpp"

namespace gouge::analysis {
namespace {

constexpr double onset = 0x1.0p-13;   // s, ~1.2e-4
constexpr double after = 0x1.0p-11;   // s, ~4.9e-4
constexpr double nudge = 0x1.0p-20;   // s, a step past a boundary
constexpr double length = 0x1.0p-10;  // s, end − start of every slip below

TypeWindows windows() {
  TypeWindows result;
  result.onset = onset;
  result.after = after;
  return result;
}

SlipEvent slip_from(double start_time, double end_time) {
  SlipEvent event;
  event.start_time = start_time;
  event.end_time = end_time;
  event.start_step = static_cast<std::int64_t>(start_time * 1e8);
  event.end_step = static_cast<std::int64_t>(end_time * 1e8);
  event.friction_drop = 0.02;
  return event;
}

// Events at the given times, with type and slip preset to values classify
// must overwrite.
std::vector<FragmentationEvent> events_at(const std::vector<double>& times) {
  std::vector<FragmentationEvent> events;
  for (const double time : times) {
    FragmentationEvent event;
    event.time = time;
    event.step = static_cast<std::int64_t>(time * 1e8);
    event.broken = 1;
    event.type = 3;
    event.slip = 99;
    events.push_back(event);
  }
  return events;
}

// Six broken grains in three passes (steps 100 ×3, 250 ×1, 400 ×2): three
// events with those times, steps and broken counts 3, 1, 2, unclassified
// (type 0, slip −1). No grains, no events. Fails if rows are not grouped by
// step, or the counts or times are off.
TEST(GroupFragmentation, OneEventPerStep) {
  const std::vector<double> time{0.125, 0.125, 0.125, 0.25, 0.375, 0.375};
  const std::vector<std::int64_t> step{100, 100, 100, 250, 400, 400};
  const auto events = group_fragmentation(time, step);
  ASSERT_EQ(events.size(), 3u);
  const std::vector<double> expected_time{0.125, 0.25, 0.375};
  const std::vector<std::int64_t> expected_step{100, 250, 400};
  const std::vector<std::int64_t> expected_broken{3, 1, 2};
  for (std::size_t k = 0; k < events.size(); ++k) {
    EXPECT_EQ(events[k].time, expected_time[k]) << "event " << k;
    EXPECT_EQ(events[k].step, expected_step[k]) << "event " << k;
    EXPECT_EQ(events[k].broken, expected_broken[k]) << "event " << k;
    EXPECT_EQ(events[k].type, 0) << "event " << k;
    EXPECT_EQ(events[k].slip, -1) << "event " << k;
  }

  EXPECT_TRUE(group_fragmentation(std::vector<double>{}, std::vector<std::int64_t>{}).empty());
  const auto single = group_fragmentation(std::vector<double>{0.5}, std::vector<std::int64_t>{7});
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0].broken, 1);
}

// Each type at and just beyond the ends of its window, with two slips
// S0 = [0.25, 0.25 + 2^-10] and S1 = [0.5, 0.5 + 2^-10] and one microslip
// starting at 0.75:
//   type 2 for |t − start| <= onset (both ends inclusive), slip = its index;
//   type 3 for start + onset < t <= end + after (left exclusive, right
//   inclusive), slip = its index;
//   type 1 for |microslip start − t| <= onset, slip −1;
//   type 0 one nudge outside each window.
// Fails if any end is inclusive where it should be exclusive (or the other
// way), a window is one-sided, or the slip index is wrong.
TEST(Classify, WindowBoundaries) {
  const std::vector<SlipEvent> slips{slip_from(0.25, 0.25 + length), slip_from(0.5, 0.5 + length)};
  const std::vector<SlipEvent> microslips{slip_from(0.75, 0.75 + length)};
  struct Case {
    double time;
    int type;
    std::int64_t slip;
  };
  const std::vector<Case> cases{
      {0.25, 2, 0},
      {0.25 - onset, 2, 0},
      {0.25 + onset, 2, 0},
      {0.25 - onset - nudge, 0, -1},
      {0.25 + onset + nudge, 3, 0},
      {0.25 + length, 3, 0},
      {0.25 + length + after, 3, 0},
      {0.25 + length + after + nudge, 0, -1},
      {0.5 - onset, 2, 1},
      {0.5 + length + after, 3, 1},
      {0.75, 1, -1},
      {0.75 - onset, 1, -1},
      {0.75 + onset, 1, -1},
      {0.75 - onset - nudge, 0, -1},
      {0.75 + onset + nudge, 0, -1},
      {0.875, 0, -1},
  };
  std::vector<double> times;
  for (const Case& c : cases)
    times.push_back(c.time);
  auto events = events_at(times);
  classify(events, slips, microslips, windows());
  for (std::size_t k = 0; k < cases.size(); ++k) {
    EXPECT_EQ(events[k].type, cases[k].type) << "t = " << std::hexfloat << cases[k].time;
    EXPECT_EQ(events[k].slip, cases[k].slip) << "t = " << std::hexfloat << cases[k].time;
  }
}

// Precedence 2 over 3: S1 starts inside S0's after window; an event at S1's
// start is type 2 of S1 (index 1), not type 3 of S0. Fails if the types are
// tried in another order, or the first matching slip is reported for the
// wrong type.
TEST(Classify, TriggeringBeatsFollowing) {
  const double s1_start = 0.25 + length + 0x1.0p-12;  // <= S0's end + after
  const std::vector<SlipEvent> slips{slip_from(0.25, 0.25 + length),
                                     slip_from(s1_start, s1_start + length)};
  auto events = events_at({s1_start, s1_start - onset, 0.25 + length});
  classify(events, slips, {}, windows());
  EXPECT_EQ(events[0].type, 2);
  EXPECT_EQ(events[0].slip, 1);
  EXPECT_EQ(events[1].type, 2);
  EXPECT_EQ(events[1].slip, 1);
  // S0's end is before S1's onset window: following S0.
  EXPECT_EQ(events[2].type, 3);
  EXPECT_EQ(events[2].slip, 0);
}

// Precedence 3 over 1, and 2 over 1: a microslip starting at an event that
// follows S0 leaves it type 3 (slip 0); one starting at S0's start leaves
// the event there type 2. A microslip far from every slip makes type 1.
// Fails if microslips are tried before slips.
TEST(Classify, SlipsBeatMicroslips) {
  const std::vector<SlipEvent> slips{slip_from(0.25, 0.25 + length)};
  const double following = 0.25 + length + 0x1.0p-12;
  const std::vector<SlipEvent> microslips{slip_from(following, following + length),
                                          slip_from(0.25, 0.25 + 0x1.0p-14),
                                          slip_from(0.625, 0.625 + length)};
  auto events = events_at({following, 0.25, 0.625 + onset});
  classify(events, slips, microslips, windows());
  EXPECT_EQ(events[0].type, 3);
  EXPECT_EQ(events[0].slip, 0);
  EXPECT_EQ(events[1].type, 2);
  EXPECT_EQ(events[1].slip, 0);
  EXPECT_EQ(events[2].type, 1);
  EXPECT_EQ(events[2].slip, -1);
}

// A microslip that starts before the fragmentation (within onset) also
// triggers it: the window is |microslip start − t|, two-sided. And with no
// slips at all every event is reset to type 0, slip −1 (events_at presets
// type 3, slip 99). Fails if the microslip window is one-sided, or classify
// leaves stale values.
TEST(Classify, MicroslipWindowIsTwoSidedAndStaleValuesAreReset) {
  const std::vector<SlipEvent> microslips{slip_from(0.5, 0.5 + length)};
  auto events = events_at({0.5 + onset, 0.5 - onset, 0.5 + 2 * onset});
  classify(events, {}, microslips, windows());
  EXPECT_EQ(events[0].type, 1);
  EXPECT_EQ(events[1].type, 1);
  EXPECT_EQ(events[2].type, 0);
  for (const FragmentationEvent& event : events)
    EXPECT_EQ(event.slip, -1);

  auto lonely = events_at({0.1, 0.2});
  classify(lonely, {}, {}, windows());
  for (const FragmentationEvent& event : lonely) {
    EXPECT_EQ(event.type, 0);
    EXPECT_EQ(event.slip, -1);
  }
}

// The header's default windows: onset 1e-4 s, after 5e-4 s. Fails if a default
// changes unnoticed (the analysis writes them into its output).
TEST(Classify, DefaultWindows) {
  const TypeWindows defaults;
  EXPECT_EQ(defaults.onset, 1e-4);
  EXPECT_EQ(defaults.after, 5e-4);
}

}  // namespace
}  // namespace gouge::analysis
