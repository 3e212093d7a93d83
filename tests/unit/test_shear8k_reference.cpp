// shear8k against its documented reference run (bench/data/shear8k.md, "State of
// the file"): the packing carries 86.7 N on the top plate at t = 0; after 20000
// steps of shear at 12 mm/s the top plate has moved down about 0.44 µm, its
// contact force has risen to 88.1 N and it has nearly stopped (0.004 m/s).
// Those figures come from an independent implementation of the same contact
// law and loading, so this checks the whole step: law, plates, walls, periodic x.

#include <gtest/gtest.h>

#include <cmath>

#include "shear8k.hpp"

namespace {

double top_plate_y(const gouge::Simulation& simulation) {
  const auto& p = simulation.particles();
  for (std::size_t q = 0; q < p.size(); ++q)
    if (p.group[q] == 1) return p.position_y[q];
  return 0.0;
}

TEST(Shear8kReference, TopPlateSettlesAsTheReferenceRun) {
  gouge::bench::Shear8kOptions options;
  options.threads = 2;
  auto simulation = gouge::bench::make_shear8k(options);
  simulation->compute_forces();
  // Hertz normal forces of the grains on the top plate at t = 0: 86.7 N.
  EXPECT_NEAR(simulation->group(1).contact_force.y(), 86.7, 0.05);

  const double start_y = top_plate_y(*simulation);
  simulation->run(20000);
  const double moved = top_plate_y(*simulation) - start_y;         // m
  EXPECT_NEAR(moved, -0.44e-6, 0.03e-6);                           // "about 0.44 µm" down
  EXPECT_NEAR(simulation->group(1).contact_force.y(), 88.1, 0.2);  // rises to 88.1 N
  EXPECT_LT(std::fabs(simulation->group(1).velocity.y()), 0.01);   // 0.004 m/s at the end
  // 25 rebuilds in 20000 steps in the reference; ours differs only by when the
  // first (forced) build is counted and rounding at the skin/2 threshold.
  EXPECT_NEAR(static_cast<double>(simulation->phase_times().rebuilds), 25.0, 2.0);
}

}  // namespace
