// Slip events of gouge::analysis (slip_events.hpp) against friction series
// built by hand, whose drops, peaks, troughs and times are known by
// construction:
//  - short noise-free series for the definition of a drop, the reversal
//    tolerance (inclusive at exactly `reversal`), the threshold (exclusive)
//    and microslip_min (inclusive), on dyadic values so that the boundaries
//    are exact in floating point;
//  - a noisy sawtooth (slow rise over ~150 rows, fall over 2–3 rows, uniform
//    noise of ±0.0005 from a fixed seed, reversal 0.002) whose eight drops
//    have known rows and sizes (to the noise bound 0.001);
//  - two drops merged or not by the step gap between them;
//  - the recurrence statistics of hand-made events.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "gouge/analysis/slip_events.hpp"

namespace gouge::analysis {
namespace {

// One value per row of each column; view() lends them as a SeriesView.
struct Series {
  std::vector<double> time, friction, thickness, elastic_energy, kinetic_energy;
  std::vector<std::int64_t> step;

  SeriesView view() const {
    return SeriesView{time, step, friction, thickness, elastic_energy, kinetic_energy};
  }
};

// A noise-free series from friction values: row i at step 1000·i, time
// step·1e-8 s, with simple (nonzero, distinct) other columns.
Series plain_series(const std::vector<double>& friction) {
  Series series;
  series.friction = friction;
  for (std::size_t row = 0; row < friction.size(); ++row) {
    const auto step = static_cast<std::int64_t>(1000 * row);
    series.step.push_back(step);
    series.time.push_back(static_cast<double>(step) * 1e-8);
    series.thickness.push_back(2e-3 + 1e-4 * (friction[row] - 0.6));
    series.elastic_energy.push_back(1e-3 * friction[row] * friction[row]);
    series.kinetic_energy.push_back(1e-9 * (1.0 + static_cast<double>(row)));
  }
  return series;
}

constexpr double infinity = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// find_drops

// With reversal = 0 every strictly falling stretch is a drop, from its first
// row (the local maximum) to its last (the local minimum): three drops at
// known rows, including a tiny one of 0.0005. Fails if a drop is cut short,
// extended over a rise, or if small drops are dropped.
TEST(FindDrops, EveryStrictlyFallingStretchWithZeroReversal) {
  const std::vector<double> friction{0.600, 0.620, 0.640, 0.630,  0.610, 0.615,
                                     0.620, 0.580, 0.590, 0.5895, 0.600};
  const auto drops = find_drops(friction, 0.0);
  ASSERT_EQ(drops.size(), 3u);
  EXPECT_EQ(drops[0].peak, 2u);
  EXPECT_EQ(drops[0].trough, 4u);
  EXPECT_NEAR(drops[0].size, 0.03, 1e-12);
  EXPECT_EQ(drops[1].peak, 6u);
  EXPECT_EQ(drops[1].trough, 7u);
  EXPECT_NEAR(drops[1].size, 0.04, 1e-12);
  EXPECT_EQ(drops[2].peak, 8u);
  EXPECT_EQ(drops[2].trough, 9u);
  EXPECT_NEAR(drops[2].size, 0.0005, 1e-12);

  // A strictly rising series and an empty one have none.
  EXPECT_TRUE(find_drops(std::vector<double>{0.1, 0.2, 0.3, 0.4}, 0.0).empty());
  EXPECT_TRUE(find_drops(std::vector<double>{}, 0.0).empty());
}

// A rise of 0.0015 inside a fall (0.65 → 0.64 → 0.6415 → 0.62) is below
// reversal = 0.002: one drop 0.65 → 0.62 of 0.03. With reversal 0 the same
// series has two drops (0.01 and 0.0215), and with a rise of 0.0025 (above
// reversal) also two. Fails if the tolerance is ignored, or applied to rises
// larger than reversal.
TEST(FindDrops, RiseSmallerThanReversalInsideAFallStaysOneDrop) {
  const std::vector<double> small_rise{0.60, 0.63, 0.65, 0.64, 0.6415, 0.63, 0.62, 0.625, 0.64};
  auto drops = find_drops(small_rise, 0.002);
  ASSERT_EQ(drops.size(), 1u);
  EXPECT_EQ(drops[0].peak, 2u);
  EXPECT_EQ(drops[0].trough, 6u);
  EXPECT_NEAR(drops[0].size, 0.03, 1e-12);

  drops = find_drops(small_rise, 0.0);
  ASSERT_EQ(drops.size(), 2u);
  EXPECT_EQ(drops[0].peak, 2u);
  EXPECT_EQ(drops[0].trough, 3u);
  EXPECT_NEAR(drops[0].size, 0.01, 1e-12);
  EXPECT_EQ(drops[1].peak, 4u);
  EXPECT_EQ(drops[1].trough, 6u);
  EXPECT_NEAR(drops[1].size, 0.0215, 1e-12);

  const std::vector<double> large_rise{0.60, 0.63, 0.65, 0.64, 0.6425, 0.63, 0.62, 0.625, 0.64};
  drops = find_drops(large_rise, 0.002);
  ASSERT_EQ(drops.size(), 2u);
  EXPECT_EQ(drops[0].peak, 2u);
  EXPECT_EQ(drops[0].trough, 3u);
  EXPECT_NEAR(drops[0].size, 0.01, 1e-12);
  EXPECT_EQ(drops[1].peak, 4u);
  EXPECT_EQ(drops[1].trough, 6u);
  EXPECT_NEAR(drops[1].size, 0.0225, 1e-12);
}

// A dip of 0.0015 inside a rise (0.61 → 0.6085 → 0.62) is below reversal =
// 0.002: no drop there, and the one drop starts at the highest row of the
// rise (0.63). With reversal 0 the dip is a drop of its own. Fails if noise
// in a rise starts a drop, or if the peak is not the highest value.
TEST(FindDrops, DipSmallerThanReversalInsideARiseStartsNoDrop) {
  const std::vector<double> friction{0.60, 0.61, 0.6085, 0.62, 0.63, 0.60, 0.61};
  auto drops = find_drops(friction, 0.002);
  ASSERT_EQ(drops.size(), 1u);
  EXPECT_EQ(drops[0].peak, 4u);
  EXPECT_EQ(drops[0].trough, 5u);
  EXPECT_NEAR(drops[0].size, 0.03, 1e-12);

  drops = find_drops(friction, 0.0);
  ASSERT_EQ(drops.size(), 2u);
  EXPECT_EQ(drops[0].peak, 1u);
  EXPECT_EQ(drops[0].trough, 2u);
  EXPECT_NEAR(drops[0].size, 0.0015, 1e-12);
  EXPECT_EQ(drops[1].peak, 4u);
  EXPECT_EQ(drops[1].trough, 5u);
}

// "At most reversal": a rise inside a fall, and a dip inside a rise, of
// exactly reversal = 2^-7 do not end the fall nor start a drop. Dyadic
// values make the differences exact. With a smaller reversal (0.005) both
// count. Fails if the comparison is strict (<) instead of <=.
TEST(FindDrops, ReversalOfExactlyTheToleranceIsTolerated) {
  const double reversal = 0.0078125;  // 2^-7
  // Fall 0.625 → 0.5859375, rise of 2^-7 to 0.59375, fall on to 0.546875.
  const std::vector<double> fall{0.5, 0.5625, 0.625, 0.5859375, 0.59375, 0.546875, 0.6};
  auto drops = find_drops(fall, reversal);
  ASSERT_EQ(drops.size(), 1u);
  EXPECT_EQ(drops[0].peak, 2u);
  EXPECT_EQ(drops[0].trough, 5u);
  EXPECT_EQ(drops[0].size, 0.078125);
  drops = find_drops(fall, 0.005);
  ASSERT_EQ(drops.size(), 2u);
  EXPECT_EQ(drops[0].size, 0.0390625);
  EXPECT_EQ(drops[1].size, 0.046875);

  // Rise 0.5 → 0.5625, dip of 2^-7 to 0.5546875, rise on to 0.625, fall to 0.5.
  const std::vector<double> rise{0.5, 0.5625, 0.5546875, 0.625, 0.5, 0.55};
  drops = find_drops(rise, reversal);
  ASSERT_EQ(drops.size(), 1u);
  EXPECT_EQ(drops[0].peak, 3u);
  EXPECT_EQ(drops[0].trough, 4u);
  EXPECT_EQ(drops[0].size, 0.125);
  drops = find_drops(rise, 0.005);
  ASSERT_EQ(drops.size(), 2u);
  EXPECT_EQ(drops[0].peak, 1u);
  EXPECT_EQ(drops[0].trough, 2u);
  EXPECT_EQ(drops[0].size, 0.0078125);
}

// ---------------------------------------------------------------------------
// The noisy sawtooth

// One tooth: the peak's row and value, the drop and the rows the fall takes.
struct Tooth {
  std::size_t peak;
  double peak_value, drop;
  std::size_t fall_rows;
};

// Eight teeth: slips (> 0.01) of 0.03, 0.05, 0.012, 0.02, 0.04; microslips
// (0.005 ..= 0.01) of 0.008 and 0.007; and 0.0038, neither.
const std::vector<Tooth> teeth{
    {100, 0.650, 0.030, 3},  {300, 0.655, 0.050, 3},  {450, 0.640, 0.008, 3},
    {700, 0.648, 0.012, 3},  {850, 0.645, 0.0038, 2}, {1000, 0.652, 0.020, 3},
    {1200, 0.650, 0.007, 3}, {1300, 0.660, 0.040, 3},
};
constexpr std::size_t last_row = 1400;
constexpr double row_time = 2e-5;                    // s per row
constexpr double noise_amplitude = 5e-4;             // uniform in [−amplitude, amplitude]
constexpr double noise_bound = 2 * noise_amplitude;  // on any difference of two rows
constexpr double sawtooth_reversal = 2e-3;           // > noise_bound

std::size_t trough_row(const Tooth& tooth) {
  return tooth.peak + tooth.fall_rows;
}

// The trend is piecewise linear through knots. Around every extremum it is
// steep (0.002 a row on the rise side, >= 0.0019 a row on the fall side,
// both > noise_bound), so the noisy series has its extrema on exactly the
// trend's rows; in between it rises slowly (3e-5 to 5e-4 a row), so the noise
// makes many small dips there (at most noise_bound < reversal deep).
Series noisy_sawtooth() {
  struct Knot {
    std::size_t row;
    double value;
  };
  std::vector<Knot> knots{{0, 0.600}, {1, 0.602}};
  for (const Tooth& tooth : teeth) {
    knots.push_back({tooth.peak - 1, tooth.peak_value - 0.002});
    knots.push_back({tooth.peak, tooth.peak_value});
    const double trough_value = tooth.peak_value - tooth.drop;
    knots.push_back({trough_row(tooth), trough_value});
    knots.push_back({trough_row(tooth) + 1, trough_value + 0.002});
  }
  knots.push_back({last_row, 0.640});

  std::mt19937_64 random(20240611);
  // Portable uniform [0, 1) from the 53 high bits (the distribution classes
  // differ between standard libraries).
  const auto uniform = [&random] { return static_cast<double>(random() >> 11) * 0x1.0p-53; };

  Series series;
  std::size_t knot = 0;
  for (std::size_t row = 0; row <= last_row; ++row) {
    while (knots[knot + 1].row < row)
      ++knot;
    const Knot& left = knots[knot];
    const Knot& right = knots[knot + 1];
    const double fraction =
        static_cast<double>(row - left.row) / static_cast<double>(right.row - left.row);
    const double trend = left.value + fraction * (right.value - left.value);
    const double friction = trend + noise_amplitude * (2.0 * uniform() - 1.0);
    series.friction.push_back(friction);
    series.time.push_back(static_cast<double>(row) * row_time);
    series.step.push_back(static_cast<std::int64_t>(1000 * row));
    // Dilatant layer: thinner after a slip (end − start < 0).
    series.thickness.push_back(2e-3 + 1e-4 * (friction - 0.6));
    series.elastic_energy.push_back(1e-3 * friction * friction);
    series.kinetic_energy.push_back(1e-9 + 1e-12 * static_cast<double>(row));
  }
  for (const Tooth& tooth : teeth) {
    // A burst inside each fall, and larger ones outside every event.
    series.kinetic_energy[tooth.peak + 1] = 1e-6 * tooth.drop;
    series.kinetic_energy[tooth.peak - 10] = 1e-3;
    series.kinetic_energy[trough_row(tooth) + 5] = 1e-3;
  }
  return series;
}

SlipSettings sawtooth_settings() {
  SlipSettings settings;
  settings.threshold = 0.01;
  settings.merge_steps = 50000;  // 50 rows; troughs and next peaks are >= 97 rows apart
  settings.reversal = sawtooth_reversal;
  return settings;
}

// Breakage times around the events, in no order: at exactly the start and
// end times (counted), one ulp outside them (not counted), inside, and
// between events.
std::vector<double> sawtooth_breakage_times(const Series& series) {
  const auto& time = series.time;
  return {
      std::nextafter(time[303], infinity),   // just after slip 1's end: no
      0.5 * (time[101] + time[102]),         // inside slip 0
      time[200],                             // between events
      time[300],                             // slip 1's start: yes
      time[452],                             // inside microslip 0
      std::nextafter(time[300], -infinity),  // just before slip 1's start: no
      time[1303],                            // slip 4's end: yes
      0.5 * (time[101] + time[102]),         // inside slip 0, again
      time[303],                             // slip 1's end: yes
      time[301],                             // inside slip 1
      std::nextafter(time[453], infinity),   // just after microslip 0: no
      time[500],                             // between events
  };
}

// find_drops on the noisy sawtooth: exactly the eight teeth, at their rows,
// of their sizes to the noise bound. With reversal 0 the noise makes hundreds
// of drops, so the first half fails if the reversal tolerance does not work
// on noise.
TEST(NoisySawtooth, DropsAreTheTeeth) {
  const Series series = noisy_sawtooth();
  const auto drops = find_drops(series.friction, sawtooth_reversal);
  ASSERT_EQ(drops.size(), teeth.size());
  for (std::size_t k = 0; k < teeth.size(); ++k) {
    EXPECT_EQ(drops[k].peak, teeth[k].peak) << "tooth " << k;
    EXPECT_EQ(drops[k].trough, trough_row(teeth[k])) << "tooth " << k;
    EXPECT_NEAR(drops[k].size, teeth[k].drop, noise_bound) << "tooth " << k;
    EXPECT_DOUBLE_EQ(drops[k].size,
                     series.friction[teeth[k].peak] - series.friction[trough_row(teeth[k])]);
  }
  EXPECT_GT(find_drops(series.friction, 0.0).size(), 100u);
}

// find_slip_events on the noisy sawtooth: the five teeth above 0.01 (0.03,
// 0.05, 0.012, 0.02, 0.04), none merged, each with its known rows, times,
// steps, friction drop (to the noise bound), changes end − start of
// thickness and energies, kinetic peak inside the event (the larger bursts
// lie outside), and broken grains in [start_time, end_time] inclusive. Fails
// on a wrong threshold, merge, row, sign of a change (thickness and elastic
// energy fall in a slip), or an exclusive/inclusive slip in the time window.
TEST(NoisySawtooth, SlipEvents) {
  const Series series = noisy_sawtooth();
  const auto breakage_times = sawtooth_breakage_times(series);
  const auto events = find_slip_events(series.view(), breakage_times, sawtooth_settings());

  const std::vector<std::size_t> slip_teeth{0, 1, 3, 5, 7};
  const std::vector<std::int64_t> broken{2, 3, 0, 0, 1};
  ASSERT_EQ(events.size(), slip_teeth.size());
  for (std::size_t k = 0; k < events.size(); ++k) {
    const SlipEvent& event = events[k];
    const Tooth& tooth = teeth[slip_teeth[k]];
    const std::size_t start = tooth.peak, end = trough_row(tooth);
    EXPECT_EQ(event.start, start) << "slip " << k;
    EXPECT_EQ(event.end, end) << "slip " << k;
    EXPECT_EQ(event.start_time, series.time[start]) << "slip " << k;
    EXPECT_EQ(event.end_time, series.time[end]) << "slip " << k;
    EXPECT_EQ(event.start_step, static_cast<std::int64_t>(1000 * start)) << "slip " << k;
    EXPECT_EQ(event.end_step, static_cast<std::int64_t>(1000 * end)) << "slip " << k;
    EXPECT_NEAR(event.friction_drop, tooth.drop, noise_bound) << "slip " << k;
    EXPECT_DOUBLE_EQ(event.friction_drop, series.friction[start] - series.friction[end]);
    EXPECT_DOUBLE_EQ(event.thickness_change, series.thickness[end] - series.thickness[start]);
    EXPECT_LT(event.thickness_change, 0.0) << "slip " << k;
    EXPECT_DOUBLE_EQ(event.elastic_energy_change,
                     series.elastic_energy[end] - series.elastic_energy[start]);
    EXPECT_LT(event.elastic_energy_change, 0.0) << "slip " << k;
    EXPECT_DOUBLE_EQ(event.kinetic_energy_change,
                     series.kinetic_energy[end] - series.kinetic_energy[start]);
    EXPECT_NEAR(event.kinetic_energy_change, 1e-12 * static_cast<double>(end - start), 1e-20);
    EXPECT_DOUBLE_EQ(event.kinetic_energy_peak, 1e-6 * tooth.drop) << "slip " << k;
    EXPECT_EQ(event.broken, broken[k]) << "slip " << k;
  }

  // No breakage times: nothing broken.
  const auto quiet = find_slip_events(series.view(), {}, sawtooth_settings());
  ASSERT_EQ(quiet.size(), slip_teeth.size());
  for (const SlipEvent& event : quiet)
    EXPECT_EQ(event.broken, 0);
}

// find_microslips on the noisy sawtooth with microslip_min 0.005: the teeth of
// 0.008 and 0.007 only (0.0038 is below microslip_min, the others above the
// threshold), with their rows and broken grains. Fails if slips or the
// smaller drop leak in, or the window is wrong.
TEST(NoisySawtooth, Microslips) {
  const Series series = noisy_sawtooth();
  const auto breakage_times = sawtooth_breakage_times(series);
  const auto microslips =
      find_microslips(series.view(), breakage_times, sawtooth_settings(), 0.005);
  const std::vector<std::size_t> micro_teeth{2, 6};
  const std::vector<std::int64_t> broken{1, 0};
  ASSERT_EQ(microslips.size(), micro_teeth.size());
  for (std::size_t k = 0; k < microslips.size(); ++k) {
    const SlipEvent& event = microslips[k];
    const Tooth& tooth = teeth[micro_teeth[k]];
    EXPECT_EQ(event.start, tooth.peak) << "microslip " << k;
    EXPECT_EQ(event.end, trough_row(tooth)) << "microslip " << k;
    EXPECT_EQ(event.start_time, series.time[tooth.peak]) << "microslip " << k;
    EXPECT_EQ(event.end_time, series.time[trough_row(tooth)]) << "microslip " << k;
    EXPECT_NEAR(event.friction_drop, tooth.drop, noise_bound) << "microslip " << k;
    EXPECT_EQ(event.broken, broken[k]) << "microslip " << k;
  }
}

// Recurrence of the sawtooth's slips: they start at rows 100, 300, 700,
// 1000, 1300, so the intervals are 200, 400, 300, 300 rows = 0.004, 0.008,
// 0.006, 0.006 s; mean 0.006 s; sample deviation √(8e-6 / 3) s (the
// population one, √2e-3, would fail). Fails if intervals are taken between
// ends, or the deviation divides by n.
TEST(NoisySawtooth, Recurrence) {
  const Series series = noisy_sawtooth();
  const auto events = find_slip_events(series.view(), {}, sawtooth_settings());
  const Recurrence result = recurrence(events);
  const std::vector<double> expected{0.004, 0.008, 0.006, 0.006};
  ASSERT_EQ(result.intervals.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(result.intervals[k], expected[k], 1e-12) << "interval " << k;
  EXPECT_NEAR(result.mean, 0.006, 1e-12);
  EXPECT_NEAR(result.deviation, std::sqrt(8e-6 / 3.0), 1e-12);
}

// ---------------------------------------------------------------------------
// Merging

// Two drops with partial recovery: 0.65 → 0.62 (row 3 → 5), up to 0.635,
// 0.635 → 0.60 (row 8 → 10). The rows after the first trough are shifted by
// `extra` steps, so the gap trough → next peak is 3000 + extra steps.
Series two_drops(std::int64_t extra) {
  Series series = plain_series(
      {0.600, 0.620, 0.640, 0.650, 0.635, 0.620, 0.625, 0.630, 0.635, 0.615, 0.600, 0.610, 0.620});
  for (std::size_t row = 6; row < series.step.size(); ++row) {
    series.step[row] += extra;
    series.time[row] = static_cast<double>(series.step[row]) * 1e-8;
  }
  return series;
}

// A gap of exactly merge_steps (50 000) merges the two drops into one event
// from the first peak (row 3) to the last trough (row 10) whose friction drop
// is the largest fall inside, 0.65 − 0.60 = 0.05 (not the larger drop 0.035,
// nor the sum 0.065); a breakage at the middle peak counts in it. A gap of
// 50 001 gives two events of 0.03 and 0.035. Fails if "within" is exclusive,
// if merging is ignored, or the merged drop is not the largest fall; and,
// through the kinetic peak, if the event's last row is left out of it.
TEST(Merge, TwoDropsWithinMergeStepsAreOneEvent) {
  SlipSettings settings;
  settings.threshold = 0.01;
  settings.merge_steps = 50000;
  settings.reversal = 0.0;

  const Series near = two_drops(47000);
  ASSERT_EQ(near.step[8] - near.step[5], 50000);
  const std::vector<double> breakage{near.time[8]};
  auto events = find_slip_events(near.view(), breakage, settings);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].start, 3u);
  EXPECT_EQ(events[0].end, 10u);
  EXPECT_EQ(events[0].start_step, 3000);
  EXPECT_EQ(events[0].end_step, 10000 + 47000);
  EXPECT_EQ(events[0].start_time, near.time[3]);
  EXPECT_EQ(events[0].end_time, near.time[10]);
  EXPECT_NEAR(events[0].friction_drop, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(events[0].thickness_change, near.thickness[10] - near.thickness[3]);
  // Kinetic energy rises by row here: its largest value in rows [3, 10] is the last row's.
  EXPECT_EQ(events[0].kinetic_energy_peak, near.kinetic_energy[10]);
  EXPECT_EQ(events[0].broken, 1);

  const Series far = two_drops(47001);
  ASSERT_EQ(far.step[8] - far.step[5], 50001);
  events = find_slip_events(far.view(), breakage, settings);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].start, 3u);
  EXPECT_EQ(events[0].end, 5u);
  EXPECT_NEAR(events[0].friction_drop, 0.03, 1e-12);
  EXPECT_EQ(events[1].start, 8u);
  EXPECT_EQ(events[1].end, 10u);
  EXPECT_NEAR(events[1].friction_drop, 0.035, 1e-12);
  EXPECT_EQ(events[0].broken + events[1].broken, 0);  // far.time[8] is later than near.time[8]

  // The same by the setting: the near series with merge_steps one below its gap.
  settings.merge_steps = 49999;
  EXPECT_EQ(find_slip_events(near.view(), {}, settings).size(), 2u);
}

// The largest fall is over i < j only: with over-recovery (0.65 → 0.62, up
// to 0.67 → 0.645) the merged event's drop is 0.03, the first drop, not the
// first peak minus the last trough (0.005) nor the highest minus the lowest
// (0.05, which rises). Three drops each within merge_steps of the next chain
// into one event. Fails if the drop is taken end to end or as max − min.
TEST(Merge, LargestFallIsForward) {
  SlipSettings settings;
  settings.threshold = 0.01;
  settings.merge_steps = 50000;
  settings.reversal = 0.0;

  const Series over = plain_series(
      {0.600, 0.630, 0.650, 0.635, 0.620, 0.640, 0.660, 0.670, 0.655, 0.645, 0.650, 0.660});
  auto events = find_slip_events(over.view(), {}, settings);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].start, 2u);
  EXPECT_EQ(events[0].end, 9u);
  EXPECT_NEAR(events[0].friction_drop, 0.03, 1e-12);

  // Peaks 2, 5, 8; troughs 3, 6, 9; every gap 2000 steps: one event of
  // 0.66 − 0.60 = 0.06.
  const Series chain = plain_series(
      {0.600, 0.630, 0.660, 0.640, 0.645, 0.650, 0.620, 0.625, 0.630, 0.600, 0.610, 0.620});
  events = find_slip_events(chain.view(), {}, settings);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].start, 2u);
  EXPECT_EQ(events[0].end, 9u);
  EXPECT_NEAR(events[0].friction_drop, 0.06, 1e-12);
}

// ---------------------------------------------------------------------------
// Threshold and microslip_min

// Noise-free drops of 0.0099 and 0.0101 with threshold 0.01: the second is
// the only slip, the first the only microslip (microslip_min 0.005). Fails
// if the threshold is misapplied by even 1 %.
TEST(Threshold, DropsJustUnderAndJustOver) {
  const Series series = plain_series({0.60, 0.62, 0.64, 0.6301, 0.64, 0.65, 0.6399, 0.645, 0.66});
  SlipSettings settings;
  settings.threshold = 0.01;
  settings.reversal = 0.0;
  const auto events = find_slip_events(series.view(), {}, settings);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].start, 5u);
  EXPECT_EQ(events[0].end, 6u);
  EXPECT_NEAR(events[0].friction_drop, 0.0101, 1e-12);

  const auto microslips = find_microslips(series.view(), {}, settings, 0.005);
  ASSERT_EQ(microslips.size(), 1u);
  EXPECT_EQ(microslips[0].start, 2u);
  EXPECT_EQ(microslips[0].end, 3u);
  EXPECT_NEAR(microslips[0].friction_drop, 0.0099, 1e-12);
}

// find_slip_events applies `reversal` to its drops: 0.65 → 0.64, a rise of
// 0.0015, → 0.62 is one drop of 0.03 (a slip at threshold 0.015, from row 2)
// with reversal 0.002, but with reversal 0 two drops of 0.01 (no slip) and
// 0.0215 (a slip from row 4). Fails if the setting is not passed on.
TEST(Threshold, SlipEventsUseTheReversal) {
  const Series series = plain_series({0.60, 0.63, 0.65, 0.64, 0.6415, 0.63, 0.62, 0.625, 0.64});
  SlipSettings settings;
  settings.threshold = 0.015;
  settings.reversal = 0.002;
  auto events = find_slip_events(series.view(), {}, settings);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].start, 2u);
  EXPECT_EQ(events[0].end, 6u);
  EXPECT_NEAR(events[0].friction_drop, 0.03, 1e-12);

  settings.reversal = 0.0;
  events = find_slip_events(series.view(), {}, settings);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].start, 4u);
  EXPECT_EQ(events[0].end, 6u);
  EXPECT_NEAR(events[0].friction_drop, 0.0215, 1e-12);
}

// Exact boundaries, on multiples of 2^-10 (exact in floating point):
// threshold 2^-6, microslip_min 2^-8; drops of 16, 17, 4 and 3 units of
// 2^-10. A drop of exactly the threshold is not a slip but a microslip, one
// unit more is a slip; a drop of exactly microslip_min is a microslip, one
// unit less nothing. The two microslips are 4000 steps apart (< merge_steps)
// and stay two. Fails on a wrong comparison (< vs <=) at either end, or if
// microslips are merged.
TEST(Threshold, ExactBoundaries) {
  const double unit = 0x1.0p-10;
  std::vector<double> friction;
  for (const double units : {600.0, 640.0, 624.0, 660.0, 643.0, 680.0, 676.0, 700.0, 697.0, 720.0})
    friction.push_back(units * unit);
  const Series series = plain_series(friction);
  SlipSettings settings;
  settings.threshold = 16 * unit;
  settings.merge_steps = 50000;
  settings.reversal = 0.0;

  const auto events = find_slip_events(series.view(), {}, settings);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].start, 3u);
  EXPECT_EQ(events[0].end, 4u);
  EXPECT_EQ(events[0].friction_drop, 17 * unit);

  const auto microslips = find_microslips(series.view(), {}, settings, 4 * unit);
  ASSERT_EQ(microslips.size(), 2u);
  EXPECT_EQ(microslips[0].start, 1u);
  EXPECT_EQ(microslips[0].end, 2u);
  EXPECT_EQ(microslips[0].friction_drop, 16 * unit);
  EXPECT_EQ(microslips[1].start, 5u);
  EXPECT_EQ(microslips[1].end, 6u);
  EXPECT_EQ(microslips[1].friction_drop, 4 * unit);
}

// ---------------------------------------------------------------------------
// Recurrence

SlipEvent starting_at(double start_time) {
  SlipEvent event;
  event.start_time = start_time;
  event.end_time = start_time + 0.01;
  return event;
}

// Events starting at 1, 3, 4, 8 s: intervals 2, 1, 4 s, mean 7/3 s, sample
// deviation √(((−1/3)² + (−4/3)² + (5/3)²) / 2) = √(7/3) s. Fails if the
// intervals use end times (they differ by the same 0.01, so the mean would
// still hold but this checks them one by one) or the deviation divides by n.
TEST(Recurrence, HandMadeIntervals) {
  const std::vector<SlipEvent> events{starting_at(1.0), starting_at(3.0), starting_at(4.0),
                                      starting_at(8.0)};
  const Recurrence result = recurrence(events);
  ASSERT_EQ(result.intervals.size(), 3u);
  EXPECT_DOUBLE_EQ(result.intervals[0], 2.0);
  EXPECT_DOUBLE_EQ(result.intervals[1], 1.0);
  EXPECT_DOUBLE_EQ(result.intervals[2], 4.0);
  EXPECT_NEAR(result.mean, 7.0 / 3.0, 1e-12);
  EXPECT_NEAR(result.deviation, std::sqrt(7.0 / 3.0), 1e-12);
}

// With no interval (0 or 1 event) mean and deviation are NaN; with one
// interval (2 events) the mean is that interval and the deviation NaN.
// Fails if a 0 or a division by zero's inf is returned instead.
TEST(Recurrence, TooFewEventsGiveNaN) {
  const Recurrence none = recurrence(std::vector<SlipEvent>{});
  EXPECT_TRUE(none.intervals.empty());
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.deviation));

  const Recurrence one = recurrence(std::vector<SlipEvent>{starting_at(0.3)});
  EXPECT_TRUE(one.intervals.empty());
  EXPECT_TRUE(std::isnan(one.mean));
  EXPECT_TRUE(std::isnan(one.deviation));

  const Recurrence two = recurrence(std::vector<SlipEvent>{starting_at(0.25), starting_at(0.75)});
  ASSERT_EQ(two.intervals.size(), 1u);
  EXPECT_DOUBLE_EQ(two.intervals[0], 0.5);
  EXPECT_DOUBLE_EQ(two.mean, 0.5);
  EXPECT_TRUE(std::isnan(two.deviation));
}

}  // namespace
}  // namespace gouge::analysis
