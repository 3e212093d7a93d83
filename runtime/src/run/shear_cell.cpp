// Building the shear cell (shear_cell.hpp).

#include "run/shear_cell.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/core.h>

namespace gouge::run {

namespace {

using config::Config;
using config::ConfigError;

// Plates are placed this far from the grains they hold (surface to surface), m,
// so no contact starts overlapped.
constexpr double plate_gap = 1e-6;

MaterialTable shear_cell_materials(const Config& config, Phase phase) {
  const double youngs_modulus = phase_youngs_modulus(config, phase);
  const double density = config.sample.density, poisson = config.material.poisson_ratio;
  MaterialTable table;
  const int grain = table.add({"grain", youngs_modulus, poisson, density});
  const int fragment = table.add({"fragment", youngs_modulus, poisson, density});
  const int plate = table.add({"plate", youngs_modulus, poisson, density});
  const int wall = table.add({"wall", youngs_modulus, poisson, density});
  const double restitution = config.material.restitution;
  const auto& m = config.material;
  const bool shearing = phase == Phase::shearing || phase == Phase::finished;
  const double preparation = config.loading.compaction_friction;
  table.set_interaction(grain, grain, {shearing ? m.grain_friction : preparation, restitution});
  table.set_interaction(fragment, fragment,
                        {shearing ? m.fragment_friction : preparation, restitution});
  table.set_interaction(grain, fragment,
                        {shearing ? m.fragment_friction : preparation, restitution});
  table.set_interaction(plate, grain, {m.plate_friction, restitution});
  table.set_interaction(plate, fragment, {m.plate_friction, restitution});
  table.set_interaction(wall, grain, {m.wall_friction, restitution});
  table.set_interaction(wall, fragment, {m.wall_friction, restitution});
  return table;
}

int material_of_kind(const std::string& kind, std::size_t row) {
  if (kind == "grain") return grain_material;
  if (kind == "fragment") return fragment_material;
  throw ConfigError(fmt::format(
      "sample.particle_file: particle {} has kind '{}'; allowed: grain, fragment, bottom_plate, "
      "top_plate",
      row + 1, kind));
}

void add_generated_plate(Simulation& simulation, const Config& config, int group, double y) {
  const config::PlateLattice lattice = config::plate_lattice(config);
  for (int i = 0; i < lattice.count_x; ++i) {
    for (int k = 0; k < lattice.count_z; ++k) {
      ParticleSpec spec;
      spec.position = {(i + 0.5) * lattice.spacing_x, y, lattice.first_z + k * lattice.spacing_z};
      spec.radius = 0.5 * config.plates.sphere_diameter;
      spec.material = plate_material;
      spec.group = group;
      simulation.add_particle(spec);
    }
  }
}

}  // namespace

double phase_youngs_modulus(const Config& config, Phase phase) {
  return phase == Phase::compaction ? config.loading.compaction_youngs_modulus
                                    : config.material.youngs_modulus;
}

bool phase_materials_differ(const Config& config, Phase a, Phase b) {
  const MaterialTable first = shear_cell_materials(config, a);
  const MaterialTable second = shear_cell_materials(config, b);
  for (int i = 0; i < first.size(); ++i) {
    if (first.material(i).youngs_modulus != second.material(i).youngs_modulus) return true;
    for (int j = 0; j < first.size(); ++j)
      if (first.interaction(i, j).friction != second.interaction(i, j).friction) return true;
  }
  return false;
}

double phase_time_step(const Config& config, Phase phase) {
  return phase == Phase::compaction ? config.loading.compaction_time_step
                                    : config.integration.time_step;
}

std::unique_ptr<Simulation> make_simulation(const Config& config, Phase phase, int threads) {
  SimulationSettings settings;
  settings.time_step = phase_time_step(config, phase);
  settings.skin = config.integration.skin;
  settings.box = {true, config.sample.length};
  settings.threads = threads;
  settings.track_energy = true;
  return std::make_unique<Simulation>(settings, shear_cell_materials(config, phase));
}

void populate_shear_cell(Simulation& simulation, const Config& config,
                         std::span<const sample::Grain> grains) {
  const double length = config.sample.length, width = config.sample.width;
  simulation.add_wall({"z_low", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, wall_material});
  simulation.add_wall({"z_high", {0.0, 0.0, -1.0}, -width, {0.0, 0.0, 0.0}, wall_material});
  RigidGroup bottom;
  bottom.name = "bottom_plate";
  RigidGroup top;
  top.name = "top_plate";
  simulation.add_group(bottom);
  simulation.add_group(top);
  simulation.particles().add_field(generation_field, 0.0);
  simulation.particles().add_field(strength_field, std::numeric_limits<double>::infinity());

  bool has_bottom = false, has_top = false;
  double lowest = std::numeric_limits<double>::infinity();
  double highest = -std::numeric_limits<double>::infinity();
  for (std::size_t row = 0; row < grains.size(); ++row) {
    const sample::Grain& grain = grains[row];
    ParticleSpec spec;
    spec.position = grain.position;
    spec.position.x() -= length * std::floor(spec.position.x() / length);
    spec.velocity = grain.velocity;
    spec.radius = 0.5 * grain.diameter;
    spec.id = grain.id;
    if (grain.kind == "bottom_plate" || grain.kind == "top_plate") {
      const bool is_bottom = grain.kind == "bottom_plate";
      (is_bottom ? has_bottom : has_top) = true;
      spec.group = is_bottom ? bottom_plate : top_plate;
      spec.material = plate_material;
      spec.velocity.setZero();
    } else {
      spec.material = material_of_kind(grain.kind, row);
      if (grain.position.z() < 0.0 || grain.position.z() > width) {
        throw ConfigError(fmt::format(
            "sample.particle_file: particle {} (id {}) has z = {:.6g} m, outside the side walls; "
            "allowed: z in [0, sample.width = {:.6g} m]",
            row + 1, grain.id, grain.position.z(), width));
      }
      lowest = std::min(lowest, grain.position.y() - spec.radius);
      highest = std::max(highest, grain.position.y() + spec.radius);
    }
    simulation.add_particle(spec);
  }
  if (has_bottom != has_top) {
    throw ConfigError(
        "sample.particle_file: it holds spheres of one plate only; allowed: both bottom_plate and "
        "top_plate spheres, or none (the plates are then generated)");
  }
  if (!has_bottom) {
    if (!std::isfinite(lowest))
      throw ConfigError("sample: no grains to shear; allowed: at least one grain");
    const double plate_radius = 0.5 * config.plates.sphere_diameter;
    add_generated_plate(simulation, config, bottom_plate, lowest - plate_radius - plate_gap);
    add_generated_plate(simulation, config, top_plate, highest + plate_radius + plate_gap);
  }
  // With breakage on, backing walls in the plane of each plate's sphere
  // centres. A grain cannot reach them (one of 90 µm rests at least 56 µm above
  // that plane in the plate's pockets), but a small fragment could slip
  // through the gaps of the corrugation (about 31 µm wide) and out of the
  // layer. Without breakage they are left out: each wall costs a little of
  // every step (its law runs on the grains within the skin of it).
  if (!config.breakage.enabled) return;
  const PlatePositions plates = plate_positions(simulation);
  simulation.add_wall(
      {"bottom_backing", {0.0, 1.0, 0.0}, plates.bottom, {0.0, 0.0, 0.0}, wall_material});
  simulation.add_wall(
      {"top_backing", {0.0, -1.0, 0.0}, -plates.top, {0.0, 0.0, 0.0}, wall_material});
}

void follow_top_plate(Simulation& simulation) {
  if (simulation.walls().size() <= static_cast<std::size_t>(top_backing_wall)) return;
  simulation.walls()[top_backing_wall].offset = -plate_positions(simulation).top;
}

PlatePositions plate_positions(const Simulation& simulation) {
  const ParticleStore& particles = simulation.particles();
  PlatePositions plates;
  bool found_bottom = false, found_top = false;
  for (std::size_t p = particles.size(); p-- > 0 && !(found_bottom && found_top);) {
    if (particles.group[p] == bottom_plate && !found_bottom) {
      plates.bottom = particles.position_y[p];
      found_bottom = true;
    } else if (particles.group[p] == top_plate && !found_top) {
      plates.top = particles.position_y[p];
      found_top = true;
    }
  }
  return plates;
}

std::int64_t grain_count(const Simulation& simulation) {
  const ParticleStore& particles = simulation.particles();
  std::int64_t grains = 0;
  for (std::size_t p = 0; p < particles.size(); ++p)
    grains += particles.group[p] < 0 ? 1 : 0;
  return grains;
}

double plate_area(const Config& config) {
  return config.sample.length * config.sample.width;
}

}  // namespace gouge::run
