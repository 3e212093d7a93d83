#pragma once
// A small sheared packing with plates, walls and frequent neighbour rebuilds,
// and a bitwise state comparison: shared by the determinism tests (threads,
// checkpoint/resume).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>

#include "physics.hpp"
#include "shear8k.hpp"

namespace gouge::test {

// The first quarter in x of the shear8k packing (bench/data): the grains lying
// wholly in 0 ≤ x ≤ 2.75 mm, between frictionless walls at both x cuts and in
// z, on the 180 plate spheres of that range. The bottom plate slides at 1 m/s,
// the top plate holds 22 N (10 MPa over its quarter) as a force-driven rigid
// body. The skin is 1 µm, so the list is rebuilt every few tens of steps.
// wall_friction > 0 makes the side walls frictional (wall springs in play);
// track_energy turns on the energy budget; the particles' ids are the file's
// times id_stride.
// With two_grain_materials, the grains of odd id (in the file) are of a second,
// softer material (Young's modulus and Poisson's ratio differ, so do the
// tangential ratios; μ 0.3 against the first, 0.7 among themselves) and the
// walls are of the first, so frictional (wall_friction must be 0);
// spare_materials adds that many materials no particle uses.
inline std::unique_ptr<Simulation> sheared_packing(int threads, double wall_friction = 0.0,
                                                   bool track_energy = false,
                                                   std::int64_t id_stride = 1,
                                                   bool two_grain_materials = false,
                                                   int spare_materials = 0) {
  constexpr double cut = 2.75e-3, width = 0.8e-3, plate_diameter = 150e-6;  // m
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  int side = grain, soft = grain;
  materials.set_interaction(grain, grain, {0.5, 0.87});
  if (two_grain_materials) {
    EXPECT_EQ(wall_friction, 0.0) << "the walls are of the first grain material";
    soft = materials.add({"soft", 0.5 * youngs, 0.4, density});
    materials.set_interaction(grain, soft, {0.3, 0.87});
    materials.set_interaction(soft, soft, {0.7, 0.87});
  } else {
    side = materials.add({"side", youngs, poisson, density});
    materials.set_interaction(grain, side, {wall_friction, 0.87});
  }
  for (int spare = 0; spare < spare_materials; ++spare)
    materials.add({"spare " + std::to_string(spare), youngs, poisson, density});
  SimulationSettings settings;
  settings.time_step = 1e-8;
  settings.skin = 1e-6;
  settings.threads = threads;
  settings.track_energy = track_energy;
  settings.force_kernel = ForceKernel::automatic;
  auto sim = std::make_unique<Simulation>(settings, std::move(materials));

  RigidGroup bottom;
  bottom.name = "bottom";
  bottom.velocity = {1.0, 0.0, 0.0};
  const int bottom_index = sim->add_group(bottom);
  RigidGroup top;
  top.name = "top";
  top.motion = RigidGroup::Motion::force_driven;
  top.mass = 90.0 * density * std::numbers::pi / 6.0 * std::pow(plate_diameter, 3);  // kg
  top.external_force = {0.0, -22.0, 0.0};                                            // N
  top.free_axes = {false, true, false};
  const int top_index = sim->add_group(top);
  sim->add_wall({"x_low", {1.0, 0.0, 0.0}, 0.0, {0.0, 0.0, 0.0}, side});
  sim->add_wall({"x_high", {-1.0, 0.0, 0.0}, -cut, {0.0, 0.0, 0.0}, side});
  sim->add_wall({"z_low", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, side});
  sim->add_wall({"z_high", {0.0, 0.0, -1.0}, -width, {0.0, 0.0, 0.0}, side});

  std::ifstream in(bench::shear8k_default_path());
  EXPECT_TRUE(in.good()) << "cannot read " << bench::shear8k_default_path();
  std::string line;
  std::getline(in, line);  // id,kind,x,y,z,diameter
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::int64_t id = 0;
    std::string kind;
    double x = 0.0, y = 0.0, z = 0.0, diameter = 0.0;
    if (!(fields >> id >> kind >> x >> y >> z >> diameter)) continue;
    const bool odd = id % 2 != 0;
    id *= id_stride;
    const double r = 0.5 * diameter;
    ParticleSpec spec{{x, y, z}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, r, grain, -1, id};
    if (kind == "grain") {
      if (odd) spec.material = soft;
      if (x - r < 0.0 || x + r > cut) continue;
    } else {
      if (x < 0.0 || x >= cut) continue;
      spec.group = kind == "bottom_plate" ? bottom_index : top_index;
    }
    sim->add_particle(spec);
  }
  return sim;
}

// Bitwise comparison of position, velocity and spin, particle by particle (by id).
inline void expect_bitwise_equal(const Simulation& one, const Simulation& two) {
  const ParticleStore &p = one.particles(), &q = two.particles();
  ASSERT_EQ(p.size(), q.size());
  std::map<std::int64_t, std::size_t> index;
  for (std::size_t k = 0; k < q.size(); ++k)
    index[q.id[k]] = k;
  int differing = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto found = index.find(p.id[k]);
    ASSERT_NE(found, index.end()) << "id " << p.id[k] << " missing";
    const std::size_t m = found->second;
    const double a[9] = {p.position_x[k],         p.position_y[k],         p.position_z[k],
                         p.velocity_x[k],         p.velocity_y[k],         p.velocity_z[k],
                         p.angular_velocity_x[k], p.angular_velocity_y[k], p.angular_velocity_z[k]};
    const double b[9] = {q.position_x[m],         q.position_y[m],         q.position_z[m],
                         q.velocity_x[m],         q.velocity_y[m],         q.velocity_z[m],
                         q.angular_velocity_x[m], q.angular_velocity_y[m], q.angular_velocity_z[m]};
    if (std::memcmp(a, b, sizeof a) != 0 && ++differing <= 5)
      ADD_FAILURE() << "particle id " << p.id[k] << " differs";
  }
  EXPECT_EQ(differing, 0);
  ASSERT_EQ(one.groups().size(), two.groups().size());
  for (std::size_t g = 0; g < one.groups().size(); ++g) {
    EXPECT_EQ(std::memcmp(one.groups()[g].velocity.data(), two.groups()[g].velocity.data(),
                          3 * sizeof(double)),
              0);
    EXPECT_EQ(std::memcmp(one.groups()[g].displacement.data(), two.groups()[g].displacement.data(),
                          3 * sizeof(double)),
              0);
  }
}

}  // namespace gouge::test
