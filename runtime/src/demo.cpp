// The kernel demo: a few thousand spheres (90–150 µm) between corrugated plates,
// compressed by the top plate to the target stress, then held there by a
// force-driven plate. It prints what happened and how fast it ran.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include <fmt/core.h>

#include "commands.hpp"
#include "gouge/simulation.hpp"

namespace gouge::cli {

namespace {

constexpr double length = 4e-3;            // m, period in x
constexpr double width = 0.8e-3;           // m, between the frictionless z walls
constexpr double plate_diameter = 150e-6;  // m
constexpr double density = 2900.0;         // kg/m³
constexpr double compaction_speed = 5.0;   // m/s, top plate during compaction

// A uniform double in [0, 1) from the top 53 bits (the same on every platform,
// unlike std::uniform_real_distribution).
double uniform(std::mt19937_64& random) {
  return static_cast<double>(random() >> 11) * 0x1.0p-53;
}

struct Layer {
  double bottom = 0.0, top = 0.0;  // m, y of the plate-sphere centres
};

// Corrugated plate: one layer of plate spheres on a square lattice commensurate with the period.
void add_plate(Simulation& simulation, int group, double y, int material) {
  const int along_x = static_cast<int>(std::round(length / plate_diameter));
  const int along_z = static_cast<int>(std::floor(width / plate_diameter));
  const double spacing_z = width / along_z;
  for (int i = 0; i < along_x; ++i) {
    for (int k = 0; k < along_z; ++k) {
      ParticleSpec spec;
      spec.position = {(i + 0.5) * length / along_x, y, (k + 0.5) * spacing_z};
      spec.radius = 0.5 * plate_diameter;
      spec.material = material;
      spec.group = group;
      simulation.add_particle(spec);
    }
  }
}

double top_plate_y(const Simulation& simulation, int top) {
  const ParticleStore& p = simulation.particles();
  for (std::size_t q = 0; q < p.size(); ++q)
    if (p.group[q] == top) return p.position_y[q];
  return 0.0;
}

}  // namespace

int run_demo(const DemoOptions& options) {
  MaterialTable materials;
  const int grain = materials.add({"grain", 65e9, 0.25, density});
  const int wall = materials.add({"wall", 65e9, 0.25, density});
  materials.set_interaction(grain, grain, {0.5, 0.87});
  materials.set_interaction(grain, wall, {0.0, 0.87});

  SimulationSettings settings;
  settings.time_step = 1e-8;
  settings.skin = 10e-6;
  settings.box = {true, length};
  settings.threads = options.threads;
  Simulation simulation(settings, std::move(materials));

  RigidGroup bottom_plate;
  bottom_plate.name = "bottom_plate";
  const int bottom = simulation.add_group(bottom_plate);
  RigidGroup top_plate;
  top_plate.name = "top_plate";
  top_plate.velocity = {0.0, -compaction_speed, 0.0};
  const int top = simulation.add_group(top_plate);
  PlanarWall low{"z_low", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, wall};
  PlanarWall high{"z_high", {0.0, 0.0, -1.0}, -width, {0.0, 0.0, 0.0}, wall};
  simulation.add_wall(low);
  simulation.add_wall(high);

  // Grains on a loose lattice of sites 152 µm or more apart (no overlaps),
  // diameters uniform in [90, 150] µm, jittered by up to 1 µm.
  std::mt19937_64 random(options.seed);
  const int sites_x = static_cast<int>(length / 152e-6), sites_z = static_cast<int>(width / 152e-6);
  const double site_x = length / sites_x, site_z = width / sites_z;
  const double first_row = plate_diameter + 1e-6;
  double highest = 0.0;
  for (int n = 0; n < options.grains; ++n) {
    const int layer = n / (sites_x * sites_z), in_layer = n % (sites_x * sites_z);
    ParticleSpec spec;
    spec.radius = 0.5 * (90e-6 + 60e-6 * uniform(random));
    spec.position = {(in_layer % sites_x + 0.5) * site_x + 1e-6 * (uniform(random) - 0.5),
                     first_row + layer * 152e-6 + 1e-6 * (uniform(random) - 0.5),
                     (in_layer / sites_x + 0.5) * site_z + 1e-6 * (uniform(random) - 0.5)};
    spec.material = grain;
    simulation.add_particle(spec);
    highest = std::max(highest, spec.position.y());
  }
  const Layer start{0.0, highest + plate_diameter + 1e-6};
  add_plate(simulation, bottom, start.bottom, grain);
  add_plate(simulation, top, start.top, grain);

  const double target_force = options.stress * length * width;  // N on the top plate
  fmt::print(
      "gouge demo: {} grains (90-150 um) between corrugated plates, x periodic {:.1f} mm, z walls "
      "{:.1f} mm apart\n",
      options.grains, length * 1e3, width * 1e3);
  fmt::print("            force kernel {}, {} thread(s), dt = {:.1e} s\n",
             force_kernel_name(simulation.force_kernel()), simulation.threads(),
             settings.time_step);

  const auto started = std::chrono::steady_clock::now();
  // 1. Compaction: the top plate descends at constant speed until the grains push back with the
  // target force.
  std::int64_t compaction_steps = 0;
  constexpr std::int64_t check_every = 100, compaction_limit = 2'000'000;
  while (simulation.group(top).contact_force.y() < target_force &&
         compaction_steps < compaction_limit) {
    simulation.run(check_every);
    compaction_steps += check_every;
  }
  const double compacted_top = top_plate_y(simulation, top);
  fmt::print(
      "compaction: top plate {:.3f} -> {:.3f} mm at {:.0f} m/s in {} steps; it now carries {:.1f} "
      "MPa\n",
      start.top * 1e3, compacted_top * 1e3, compaction_speed, compaction_steps,
      simulation.group(top).contact_force.y() / (length * width) * 1e-6);

  // 2. Hold: a force-driven top plate with the mass of its spheres under the target load.
  RigidGroup& held = simulation.group(top);
  held.motion = RigidGroup::Motion::force_driven;
  held.velocity.setZero();
  const int plate_spheres = static_cast<int>(std::round(length / plate_diameter)) *
                            static_cast<int>(width / plate_diameter);
  held.mass = plate_spheres * density * std::numbers::pi / 6.0 * std::pow(plate_diameter, 3);
  held.external_force = {0.0, -target_force, 0.0};
  held.free_axes = {false, true, false};
  constexpr std::int64_t hold_steps = 20000, average_last = 5000;
  double force_sum = 0.0;
  for (std::int64_t s = 0; s < hold_steps; ++s) {
    simulation.step();
    if (s >= hold_steps - average_last) force_sum += simulation.group(top).contact_force.y();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const double thickness =
      top_plate_y(simulation, top) - start.bottom - plate_diameter;  // between plate surfaces
  double grain_volume = 0.0;
  for (std::size_t q = 0; q < simulation.particles().size(); ++q)
    if (simulation.particles().group[q] < 0)
      grain_volume += 4.0 / 3.0 * std::numbers::pi * std::pow(simulation.particles().radius[q], 3);
  fmt::print(
      "hold at {:.1f} MPa: {} steps; mean stress on the top plate over the last {} steps {:.2f} "
      "MPa\n",
      options.stress * 1e-6, hold_steps, average_last,
      force_sum / average_last / (length * width) * 1e-6);
  fmt::print(
      "layer: thickness {:.3f} mm between plate surfaces, solid fraction {:.3f}, {:.2f} contacts "
      "per grain, "
      "kinetic energy {:.3e} J\n",
      thickness * 1e3, grain_volume / (thickness * length * width),
      2.0 * static_cast<double>(simulation.contact_count()) / options.grains,
      simulation.kinetic_energy());

  const std::int64_t steps = compaction_steps + hold_steps;
  const PhaseTimes& t = simulation.phase_times();
  const double per_grain_step = 1e9 / (static_cast<double>(steps) * options.grains);
  fmt::print(
      "speed: {} steps in {:.1f} s = {:.0f} steps/s, {:.1f} ns per grain-step "
      "(integrate {:.1f}, neighbour {:.1f} in {} rebuilds, force {:.1f}, gather {:.1f})\n",
      steps, seconds, static_cast<double>(steps) / seconds, seconds * per_grain_step,
      t.integrate * per_grain_step, t.neighbour * per_grain_step, t.rebuilds,
      t.force * per_grain_step, t.gather * per_grain_step);
  return 0;
}

}  // namespace gouge::cli
