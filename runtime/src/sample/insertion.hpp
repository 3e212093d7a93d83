#pragma once
// Random sequential addition (RSA) of spheres into the shear cell's box: each sphere is tried at
// uniformly random positions until it overlaps none placed before it. The box is periodic along x
// (the shear direction) and bounded in y (between the plates) and z (between the side walls).
//
//   const double height = region_height_for_fraction(8000, 90e-6, 150e-6, 11e-3, 0.8e-3, 0.30);
//   std::mt19937_64 random(seed);
//   const auto grains = insert_grains({8000, 90e-6, 150e-6}, {11e-3, 0.8e-3, 0.0, height}, random);
//
// RSA jams near a solid fraction of 0.38 (monodisperse spheres); a region chosen for about 0.30
// fills quickly. The packing is loose and unstressed: the runtime compacts it afterwards.

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sample/grain.hpp"

namespace gouge::sample {

// The box, m: x in [0, length) periodic, y in [y_low, y_high], z in [0, width].
struct InsertionRegion {
  double length = 0.0;
  double width = 0.0;
  double y_low = 0.0;
  double y_high = 0.0;
};

struct InsertionSettings {
  std::int64_t count = 0;     // spheres to insert, >= 1
  double diameter_min = 0.0;  // m, > 0; diameters are uniform in [diameter_min, diameter_max]
  double diameter_max = 0.0;  // m, >= diameter_min
  double gap = 0.0;           // m, minimum surface separation between two spheres, >= 0
  std::int64_t max_attempts_per_grain = 100000;  // random positions tried per sphere, >= 1
};

// A packing that could not be completed: some sphere found no free place within its attempts.
class InsertionError : public std::runtime_error {
 public:
  InsertionError(std::int64_t placed, std::int64_t requested, double solid_fraction,
                 const std::string& message);

  std::int64_t placed() const noexcept { return placed_; }
  std::int64_t requested() const noexcept { return requested_; }
  // Volume of the placed spheres over the region's volume when it gave up.
  double solid_fraction() const noexcept { return solid_fraction_; }

 private:
  std::int64_t placed_;
  std::int64_t requested_;
  double solid_fraction_;
};

// Inserts settings.count spheres into the region. Every sphere lies wholly inside in y and z (its
// centre at least its radius from those faces; the gap applies between spheres only) and no two
// overlap, counting the periodic image along x (minimum image).
//
// All diameters are drawn first, then the spheres are placed largest first (ties in draw order):
// small spheres fill the holes the large ones leave, so the packing gets denser before it jams.
// The result is in DRAW order: element i has the i-th diameter drawn, so diameters and indices are
// uncorrelated. Velocities are zero, kinds "grain", ids -1 (unassigned).
//
// The output depends only on the arguments and the generator's state, bit for bit on every
// platform; the generator is advanced by one draw per diameter and three per attempted position.
//
// Throws std::invalid_argument for bad settings or a region that cannot hold the largest sphere,
// and InsertionError when a sphere cannot be placed.
std::vector<Grain> insert_grains(const InsertionSettings& settings, const InsertionRegion& region,
                                 std::mt19937_64& random);

// The height (m, along y) of a length × width box in which the expected volume of `count` spheres
// with diameters uniform in [diameter_min, diameter_max] is `fraction` of the box:
//   count · π/6 · E[d³] / (fraction · length · width),   E[d³] = (b⁴ − a⁴) / (4 (b − a)).
// Use it to choose a region RSA can fill (fraction about 0.30; RSA jams near 0.38). It does not
// check that the height holds the largest sphere: insert_grains does. Throws std::invalid_argument
// for count < 1, diameters <= 0 or reversed, length or width <= 0, fraction outside (0, 1].
double region_height_for_fraction(std::int64_t count, double diameter_min, double diameter_max,
                                  double length, double width, double fraction);

}  // namespace gouge::sample
