#include "shear8k.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace gouge::bench {

namespace {
constexpr double period = 11e-3;          // m
constexpr double width = 0.8e-3;          // m, between the z walls
constexpr double normal_force = 88.0;     // N, 10 MPa over 11 mm × 0.8 mm
constexpr double shear_velocity = 0.012;  // m/s
constexpr double plate_sphere_diameter = 150e-6;
constexpr double density = 2900.0;

struct Row {
  std::int64_t id;
  std::string kind;
  double x, y, z, diameter;
};

std::vector<Row> read_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open the shear8k packing '" + path + "'");
  std::string line;
  std::getline(in, line);  // header: id,kind,x,y,z,diameter
  std::vector<Row> rows;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::stringstream fields(line);
    Row row;
    std::string cell;
    try {
      std::getline(fields, cell, ',');
      row.id = std::stoll(cell);
      std::getline(fields, row.kind, ',');
      std::getline(fields, cell, ',');
      row.x = std::stod(cell);
      std::getline(fields, cell, ',');
      row.y = std::stod(cell);
      std::getline(fields, cell, ',');
      row.z = std::stod(cell);
      std::getline(fields, cell, ',');
      row.diameter = std::stod(cell);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(line_number) + ": cannot read '" + line +
                               "'");
    }
    rows.push_back(row);
  }
  return rows;
}
}  // namespace

std::string shear8k_default_path() {
  if (const char* path = std::getenv("GOUGE_SHEAR8K")) return path;
  return GOUGE_SHEAR8K_PATH;
}

std::unique_ptr<Simulation> make_shear8k(const Shear8kOptions& options) {
  const std::vector<Row> rows =
      read_rows(options.csv_path.empty() ? shear8k_default_path() : options.csv_path);
  const double length = period * options.tiles_x;

  MaterialTable materials;
  const int grain = materials.add({"grain", 65e9, 0.25, density});
  const int wall = materials.add({"wall", 65e9, 0.25, density});
  materials.set_interaction(grain, grain, {0.5, 0.87});
  materials.set_interaction(grain, wall, {0.0, 0.87});

  SimulationSettings settings;
  settings.time_step = 1e-8;
  settings.skin = 10e-6;
  settings.box.periodic_x = true;
  settings.box.length_x = length;
  settings.threads = options.threads;
  settings.force_kernel = options.force_kernel;
  settings.track_energy = options.track_energy;
  auto simulation = std::make_unique<Simulation>(settings, std::move(materials));

  RigidGroup bottom;
  bottom.name = "bottom_plate";
  bottom.velocity = {shear_velocity, 0.0, 0.0};
  const int bottom_index = simulation->add_group(bottom);

  // M_top = 365 ρ π/6 d³ per tile, driven by −88 N per tile along y only.
  RigidGroup top;
  top.name = "top_plate";
  top.motion = RigidGroup::Motion::force_driven;
  top.mass = 365.0 * options.tiles_x * density * 3.14159265358979323846 / 6.0 *
             plate_sphere_diameter * plate_sphere_diameter * plate_sphere_diameter;
  top.external_force = {0.0, -normal_force * options.tiles_x, 0.0};
  top.free_axes = {false, true, false};
  const int top_index = simulation->add_group(top);

  PlanarWall front;
  front.name = "z_low";
  front.normal = {0.0, 0.0, 1.0};
  front.offset = 0.0;
  front.material = wall;
  simulation->add_wall(front);
  PlanarWall back = front;
  back.name = "z_high";
  back.normal = {0.0, 0.0, -1.0};
  back.offset = -width;
  simulation->add_wall(back);

  const std::int64_t per_tile = static_cast<std::int64_t>(rows.size());
  for (int tile = 0; tile < options.tiles_x; ++tile) {
    for (const Row& row : rows) {
      ParticleSpec spec;
      spec.position = {row.x + tile * period, row.y, row.z};
      spec.radius = 0.5 * row.diameter;
      spec.material = grain;
      spec.id = row.id + tile * per_tile;
      if (row.kind == "bottom_plate")
        spec.group = bottom_index;
      else if (row.kind == "top_plate")
        spec.group = top_index;
      else if (row.kind != "grain")
        throw std::runtime_error("shear8k: unknown kind '" + row.kind + "'");
      simulation->particles().append(spec, density);
    }
  }
  simulation->invalidate();
  return simulation;
}

}  // namespace gouge::bench
