#pragma once
// The shear cell of DESIGN §4 as a kernel Simulation: grains between two
// corrugated plates (rigid groups of fixed spheres), x periodic, frictionless
// walls at z = 0 and z = width. Axes: x shear, y layer normal, z width.
//
// Materials: grain, fragment (the same elastic constants, its own friction),
// plate sphere and side wall. The plate spheres are infinitely massive in the
// contact law (rigid-group members), so m* is the grain's mass.

#include <memory>
#include <span>
#include <vector>

#include "config/config.hpp"
#include "gouge/breakage/pass.hpp"
#include "gouge/simulation.hpp"
#include "run/phase.hpp"
#include "sample/grain.hpp"

namespace gouge::run {

// Material indices of the shear cell (the order they are added in).
enum Material : int {
  grain_material = 0,
  fragment_material = 1,
  plate_material = 2,
  wall_material = 3
};
// Rigid-group indices.
inline constexpr int bottom_plate = 0, top_plate = 1;
// Wall indices: the side walls, then (with breakage on) the backing walls behind the plates.
inline constexpr int bottom_backing_wall = 2, top_backing_wall = 3;

// Per-particle fields the runtime keeps beside the kernel's (they move with the
// particles and are checkpointed with them).
// (The breakage pass reads and writes them: gouge/breakage/pass.hpp.)
inline constexpr const char* generation_field = breakage::generation_field;  // 0: original grain
inline constexpr const char* strength_field = breakage::strength_field;  // Pa, q0; inf: unbreakable

// Young's modulus and time step of a phase: compaction may use a softer
// modulus and a larger step (loading.compaction_*), the rest the real ones.
double phase_youngs_modulus(const config::Config& config, Phase phase);
double phase_time_step(const config::Config& config, Phase phase);
// Compaction and settling use loading.compaction_friction between grains
// (a dense layer), shearing material.grain_friction and fragment_friction.
// Whether two phases' material tables differ (the simulation is then rebuilt).
bool phase_materials_differ(const config::Config& config, Phase a, Phase b);

// A Simulation with the shear cell's materials and settings for `phase` but
// no particles, walls or groups yet: restore_state() fills it from a
// checkpoint; populate_shear_cell() from a fresh sample.
std::unique_ptr<Simulation> make_simulation(const config::Config& config, Phase phase, int threads);

// Adds the side walls, the two plates and the grains to an empty simulation.
// Spheres of kind "bottom_plate" and "top_plate" form the plates; when there
// are none, plates are generated on the lattice of config::plate_lattice just
// below and above the grains. Kinds "grain" and "fragment" are free
// particles. Throws config::ConfigError (naming sample.particle_file) for a
// sample that does not fit the box or has an unknown kind.
void populate_shear_cell(Simulation& simulation, const config::Config& config,
                         std::span<const sample::Grain> grains);

// Moves the top plate's backing wall, if there is one, to the plane of its
// sphere centres (the driver calls it between chunks of steps; the plate moves
// nanometres in one).
void follow_top_plate(Simulation& simulation);

// The y of the two plates' sphere centres, m (read from a member of each).
struct PlatePositions {
  double bottom = 0.0, top = 0.0;
};
PlatePositions plate_positions(const Simulation& simulation);

// Free particles: grains and fragments (the plates' spheres excluded).
std::int64_t grain_count(const Simulation& simulation);

// The area the normal stress acts on: length × width, m².
double plate_area(const config::Config& config);

}  // namespace gouge::run
