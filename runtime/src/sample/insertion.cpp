#include "sample/insertion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>

#include <fmt/format.h>

#include "sample/random.hpp"

namespace gouge::sample {

namespace {

double sphere_volume(double diameter) {
  return std::numbers::pi / 6.0 * diameter * diameter * diameter;
}

bool finite_positive(double value) {
  return std::isfinite(value) && value > 0.0;
}

[[noreturn]] void invalid(const std::string& message) {
  throw std::invalid_argument("sphere insertion: " + message);
}

void check_diameters(double diameter_min, double diameter_max) {
  if (!finite_positive(diameter_min)) {
    invalid(fmt::format("diameter_min = {} m: must be a finite number > 0", diameter_min));
  }
  if (!finite_positive(diameter_max)) {
    invalid(fmt::format("diameter_max = {} m: must be a finite number > 0", diameter_max));
  }
  if (diameter_max < diameter_min) {
    invalid(fmt::format("diameter_max = {} m is smaller than diameter_min = {} m: swap them",
                        diameter_max, diameter_min));
  }
}

void check(const InsertionSettings& settings, const InsertionRegion& region) {
  if (settings.count < 1) invalid(fmt::format("count = {}: must be at least 1", settings.count));
  check_diameters(settings.diameter_min, settings.diameter_max);
  if (!(std::isfinite(settings.gap) && settings.gap >= 0.0)) {
    invalid(fmt::format("gap = {} m: must be a finite number >= 0", settings.gap));
  }
  if (settings.max_attempts_per_grain < 1) {
    invalid(fmt::format("max_attempts_per_grain = {}: must be at least 1",
                        settings.max_attempts_per_grain));
  }
  if (!finite_positive(region.length)) {
    invalid(fmt::format("region length = {} m: must be a finite number > 0", region.length));
  }
  if (!finite_positive(region.width)) {
    invalid(fmt::format("region width = {} m: must be a finite number > 0", region.width));
  }
  if (!(std::isfinite(region.y_low) && std::isfinite(region.y_high))) {
    invalid(fmt::format("region y_low = {} m, y_high = {} m: both must be finite", region.y_low,
                        region.y_high));
  }
  const double height = region.y_high - region.y_low;
  const double largest = settings.diameter_max;
  if (!(height >= largest)) {
    invalid(fmt::format(
        "region height y_high - y_low = {} - {} = {} m is less than diameter_max = {} m: the "
        "largest sphere does not fit",
        region.y_high, region.y_low, height, largest));
  }
  if (region.width < largest) {
    invalid(fmt::format(
        "region width = {} m is less than diameter_max = {} m: the largest sphere does not fit",
        region.width, largest));
  }
  if (region.length < largest + settings.gap) {
    invalid(fmt::format(
        "region length = {} m is less than diameter_max + gap = {} m: the largest sphere would "
        "overlap its own periodic image",
        region.length, largest + settings.gap));
  }
}

// The spheres placed so far, binned in a uniform grid of cells at least as wide as the longest
// reach between two centres (diameter_max + gap), so a candidate meets only the spheres of its own
// and the 26 neighbouring cells: one test costs O(1) on average, not O(N). The grid wraps along x.
class CellGrid {
 public:
  CellGrid(const InsertionRegion& region, double reach, std::int64_t capacity)
      : region_(region), period_(region.length) {
    const std::array<double, 3> extent = {region.length, region.y_high - region.y_low,
                                          region.width};
    // A sparse region (a few spheres in a large box) would have far more cells than spheres; wider
    // cells keep the memory O(N) and the test correct.
    const double cell_limit = std::max(4096.0, 8.0 * static_cast<double>(capacity));
    double cell = reach;
    for (;;) {
      double cells = 1.0;
      for (int axis = 0; axis < 3; ++axis)
        cells *= std::max(1.0, std::floor(extent[axis] / cell));
      if (cells <= cell_limit) break;
      cell *= 1.5;
    }
    for (int axis = 0; axis < 3; ++axis) {
      cells_[axis] = static_cast<std::int64_t>(std::max(1.0, std::floor(extent[axis] / cell)));
      // >= cell >= reach, as the extent holds cells_ cells of at least `cell`.
      cell_width_[axis] = extent[axis] / static_cast<double>(cells_[axis]);
    }
    head_.assign(static_cast<std::size_t>(cells_[0] * cells_[1] * cells_[2]), -1);
    placed_.reserve(static_cast<std::size_t>(capacity));
    next_.reserve(static_cast<std::size_t>(capacity));
  }

  // True when a sphere of radius `radius` at `centre` is at least `gap` from every placed one.
  bool is_free(const Eigen::Vector3d& centre, double radius, double gap) const {
    const std::array<std::int64_t, 3> home = cell_of(centre);
    // Neighbouring columns along x, wrapped and without repeats (there may be only one or two).
    std::array<std::int64_t, 3> columns{};
    int column_count = 0;
    for (std::int64_t offset = -1; offset <= 1; ++offset) {
      const std::int64_t column = (home[0] + offset + cells_[0]) % cells_[0];
      if (std::find(columns.begin(), columns.begin() + column_count, column) ==
          columns.begin() + column_count) {
        columns[column_count++] = column;
      }
    }
    const double half_period = 0.5 * period_;
    for (int c = 0; c < column_count; ++c) {
      for (std::int64_t j = std::max<std::int64_t>(0, home[1] - 1);
           j <= std::min(cells_[1] - 1, home[1] + 1); ++j) {
        for (std::int64_t k = std::max<std::int64_t>(0, home[2] - 1);
             k <= std::min(cells_[2] - 1, home[2] + 1); ++k) {
          for (std::int64_t other = head_[index(columns[c], j, k)]; other >= 0;
               other = next_[other]) {
            const Placed& sphere = placed_[other];
            // Minimum image: both x are in [0, period), so one shift folds dx into
            // [-period/2, period/2].
            double dx = centre.x() - sphere.x;
            if (dx > half_period) {
              dx -= period_;
            } else if (dx < -half_period) {
              dx += period_;
            }
            const double dy = centre.y() - sphere.y;
            const double dz = centre.z() - sphere.z;
            const double reach = radius + sphere.radius + gap;
            if (dx * dx + dy * dy + dz * dz < reach * reach) return false;
          }
        }
      }
    }
    return true;
  }

  void add(const Eigen::Vector3d& centre, double radius) {
    const std::array<std::int64_t, 3> home = cell_of(centre);
    const std::int64_t cell = index(home[0], home[1], home[2]);
    placed_.push_back({centre.x(), centre.y(), centre.z(), radius});
    next_.push_back(head_[cell]);
    head_[cell] = static_cast<std::int64_t>(placed_.size()) - 1;
  }

 private:
  struct Placed {
    double x, y, z, radius;
  };

  std::array<std::int64_t, 3> cell_of(const Eigen::Vector3d& centre) const {
    const std::array<double, 3> offset = {centre.x(), centre.y() - region_.y_low, centre.z()};
    std::array<std::int64_t, 3> cell{};
    for (int axis = 0; axis < 3; ++axis) {
      // Centres on the upper face (or a rounding past it) belong to the last cell.
      const double position = std::floor(offset[axis] / cell_width_[axis]);
      cell[axis] =
          std::clamp(static_cast<std::int64_t>(position), std::int64_t{0}, cells_[axis] - 1);
    }
    return cell;
  }

  std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return (i * cells_[1] + j) * cells_[2] + k;
  }

  InsertionRegion region_;
  double period_;
  std::array<std::int64_t, 3> cells_{};
  std::array<double, 3> cell_width_{};
  std::vector<std::int64_t> head_;  // per cell, the last sphere added to it; -1: none
  std::vector<std::int64_t> next_;  // per sphere, the one added to its cell before it; -1: none
  std::vector<Placed> placed_;      // in placement order
};

}  // namespace

InsertionError::InsertionError(std::int64_t placed, std::int64_t requested, double solid_fraction,
                               const std::string& message)
    : std::runtime_error(message),
      placed_(placed),
      requested_(requested),
      solid_fraction_(solid_fraction) {}

std::vector<Grain> insert_grains(const InsertionSettings& settings, const InsertionRegion& region,
                                 std::mt19937_64& random) {
  check(settings, region);
  const auto count = static_cast<std::size_t>(settings.count);
  const double height = region.y_high - region.y_low;

  std::vector<Grain> grains(count);
  for (Grain& grain : grains) {
    grain.diameter = uniform_between(random, settings.diameter_min, settings.diameter_max);
    // Rounding in uniform_between can land an ulp outside; the range is a promise.
    grain.diameter = std::clamp(grain.diameter, settings.diameter_min, settings.diameter_max);
  }
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return grains[a].diameter > grains[b].diameter;
  });

  CellGrid grid(region, settings.diameter_max + settings.gap, settings.count);
  double placed_volume = 0.0;
  for (std::size_t placed = 0; placed < count; ++placed) {
    Grain& grain = grains[order[placed]];
    const double radius = 0.5 * grain.diameter;
    bool found = false;
    for (std::int64_t attempt = 0; attempt < settings.max_attempts_per_grain && !found; ++attempt) {
      // Three draws per attempt, always, in the order x, y, z.
      const double u = uniform_unit(random);
      const double v = uniform_unit(random);
      const double w = uniform_unit(random);
      Eigen::Vector3d centre;
      centre.x() = region.length * u;
      if (centre.x() >= region.length) centre.x() -= region.length;
      centre.y() =
          std::min(region.y_low + radius + (height - 2.0 * radius) * v, region.y_high - radius);
      centre.z() = std::min(radius + (region.width - 2.0 * radius) * w, region.width - radius);
      if (grid.is_free(centre, radius, settings.gap)) {
        grid.add(centre, radius);
        grain.position = centre;
        found = true;
      }
    }
    if (!found) {
      const double fraction = placed_volume / (region.length * region.width * height);
      throw InsertionError(
          static_cast<std::int64_t>(placed), settings.count, fraction,
          fmt::format(
              "sphere insertion: placed {} of {} grains (solid fraction {:.3f} of the region, "
              "length {} m, height {} m, width {} m) before a grain of diameter {:.4g} m "
              "found no free place in {} attempts. Random insertion jams near a solid "
              "fraction of 0.38: use a taller region (region_height_for_fraction with a "
              "fraction of about 0.30) or fewer grains",
              placed, settings.count, fraction, region.length, height, region.width, grain.diameter,
              settings.max_attempts_per_grain));
    }
    placed_volume += sphere_volume(grain.diameter);
  }
  return grains;
}

double region_height_for_fraction(std::int64_t count, double diameter_min, double diameter_max,
                                  double length, double width, double fraction) {
  if (count < 1) invalid(fmt::format("count = {}: must be at least 1", count));
  check_diameters(diameter_min, diameter_max);
  if (!finite_positive(length)) {
    invalid(fmt::format("length = {} m: must be a finite number > 0", length));
  }
  if (!finite_positive(width)) {
    invalid(fmt::format("width = {} m: must be a finite number > 0", width));
  }
  if (!(fraction > 0.0 && fraction <= 1.0)) {
    invalid(fmt::format("solid fraction = {}: must be in (0, 1]", fraction));
  }
  // E[d³] for d uniform in [a, b] is (b⁴ − a⁴) / (4 (b − a)); divided out, it is the sum below,
  // which has no cancellation when b is close to a and gives a³ when b == a.
  const double a = diameter_min;
  const double b = diameter_max;
  const double mean_cube = (a * a * a + a * a * b + a * b * b + b * b * b) / 4.0;
  const double solid_volume = static_cast<double>(count) * std::numbers::pi / 6.0 * mean_cube;
  return solid_volume / (fraction * length * width);
}

}  // namespace gouge::sample
