#pragma once
// One row of the run's time series (DESIGN §4): what the plates feel, the
// layer's thickness, its energies and its contacts, at the end of a step.
// Everything is read from the simulation; nothing here changes the trajectory.

#include <cstdint>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "gouge/simulation.hpp"
#include "run/phase.hpp"

namespace gouge::run {

// What a row needs besides the simulation: the run's phase and where shearing
// started.
struct SeriesContext {
  Phase phase = Phase::compaction;
  double shear_start_displacement = 0.0;  // m, bottom plate's x displacement when shear began
  double area = 0.0;                      // m², the plates' nominal area (length × width)
  std::int64_t broken = 0;                // grains broken so far
  std::int64_t breaks_given_up = 0;       // breaks given up so far
  std::int64_t breaks_unconverged = 0;    // breaks taken so far without a converged projection
  std::int64_t breaks_waiting = 0;        // grains waiting for a retry at the last pass
  double breakage_dissipation = 0.0;      // J, kinetic + elastic energy the breakage passes removed
};

// Contacts between particles (δ > 0), walls excluded.
struct ContactStatistics {
  std::int64_t contacts = 0;
  // Mean contacts per free grain: each grain–grain contact counts for both,
  // a grain–plate contact for the grain.
  double coordination = 0.0;
  double mean_normal_force = 0.0;      // N, mean |F·n|
  double mean_tangential_force = 0.0;  // N, mean |F − (F·n) n|
};
ContactStatistics contact_statistics(const Simulation& simulation);

// The values of one row by column name (output::default_series_columns()).
struct SeriesSample {
  double time = 0.0;                                  // s, simulated time since the run began
  double shear_displacement = 0.0;                    // m, of the bottom plate since shearing began
  double friction = 0.0;                              // μ = F_x / F_y on the top plate
  double thickness = 0.0;                             // m, top minus bottom plate (sphere centres)
  double normal_stress = 0.0;                         // Pa, F_y on the top plate over the area
  double kinetic_energy = 0.0, elastic_energy = 0.0;  // J
  ContactStatistics contacts;
  std::int64_t grains = 0, broken = 0;
  std::int64_t breaks_given_up = 0, breaks_unconverged = 0, breaks_waiting = 0;
  double time_step = 0.0;             // s
  EnergyBudget budget;                // J, since the start of the run (or the modulus switch)
  double breakage_dissipation = 0.0;  // J
  std::int64_t step = 0;
  Phase phase = Phase::compaction;
};
SeriesSample sample_series(const Simulation& simulation, const SeriesContext& context);

// The sample's values in the order of `columns`; throws std::invalid_argument
// for a column it does not know.
std::vector<double> series_row(const SeriesSample& sample, const std::vector<std::string>& columns);

}  // namespace gouge::run
