// The time-series row (series.hpp).

#include "run/series.hpp"

#include <cmath>
#include <stdexcept>

#include "run/contact_forces.hpp"
#include "run/shear_cell.hpp"

namespace gouge::run {

ContactStatistics contact_statistics(const Simulation& simulation) {
  const ParticleStore& particles = simulation.particles();
  ContactStatistics statistics;
  std::int64_t grain_ends = 0;
  double normal_sum = 0.0, tangential_sum = 0.0;
  for_each_contact(simulation, [&](const ContactForce& contact) {
    normal_sum += std::abs(contact.normal_force);
    tangential_sum += contact.tangential.norm();
    ++statistics.contacts;
    grain_ends += (particles.group[contact.first] < 0 ? 1 : 0) +
                  (particles.group[contact.second] < 0 ? 1 : 0);
  });
  const std::int64_t grains = grain_count(simulation);
  if (grains > 0)
    statistics.coordination = static_cast<double>(grain_ends) / static_cast<double>(grains);
  if (statistics.contacts > 0) {
    statistics.mean_normal_force = normal_sum / static_cast<double>(statistics.contacts);
    statistics.mean_tangential_force = tangential_sum / static_cast<double>(statistics.contacts);
  }
  return statistics;
}

SeriesSample sample_series(const Simulation& simulation, const SeriesContext& context) {
  SeriesSample sample;
  const RigidGroup& bottom = simulation.groups().at(bottom_plate);
  const RigidGroup& top = simulation.groups().at(top_plate);
  const bool sheared = context.phase == Phase::shearing || context.phase == Phase::finished;
  sample.time = simulation.time();
  sample.shear_displacement =
      sheared ? bottom.displacement.x() - context.shear_start_displacement : 0.0;
  sample.friction =
      top.contact_force.y() != 0.0 ? top.contact_force.x() / top.contact_force.y() : 0.0;
  const PlatePositions plates = plate_positions(simulation);
  sample.thickness = plates.top - plates.bottom;
  sample.normal_stress = top.contact_force.y() / context.area;
  sample.budget = simulation.energy_budget();
  sample.kinetic_energy = sample.budget.kinetic;
  sample.elastic_energy = sample.budget.elastic;
  sample.contacts = contact_statistics(simulation);
  sample.grains = grain_count(simulation);
  sample.broken = context.broken;
  sample.breaks_given_up = context.breaks_given_up;
  sample.breaks_unconverged = context.breaks_unconverged;
  sample.breaks_waiting = context.breaks_waiting;
  sample.breakage_dissipation = context.breakage_dissipation;
  sample.time_step = simulation.settings().time_step;
  sample.step = simulation.step_count();
  sample.phase = context.phase;
  return sample;
}

std::vector<double> series_row(const SeriesSample& sample,
                               const std::vector<std::string>& columns) {
  std::vector<double> row;
  row.reserve(columns.size());
  for (const std::string& column : columns) {
    double value = 0.0;
    if (column == "time")
      value = sample.time;
    else if (column == "shear_displacement")
      value = sample.shear_displacement;
    else if (column == "friction")
      value = sample.friction;
    else if (column == "thickness")
      value = sample.thickness;
    else if (column == "normal_stress")
      value = sample.normal_stress;
    else if (column == "kinetic_energy")
      value = sample.kinetic_energy;
    else if (column == "elastic_energy")
      value = sample.elastic_energy;
    else if (column == "coordination")
      value = sample.contacts.coordination;
    else if (column == "mean_normal_force")
      value = sample.contacts.mean_normal_force;
    else if (column == "mean_tangential_force")
      value = sample.contacts.mean_tangential_force;
    else if (column == "grains")
      value = static_cast<double>(sample.grains);
    else if (column == "broken")
      value = static_cast<double>(sample.broken);
    else if (column == "breaks_given_up")
      value = static_cast<double>(sample.breaks_given_up);
    else if (column == "breaks_unconverged")
      value = static_cast<double>(sample.breaks_unconverged);
    else if (column == "breaks_waiting")
      value = static_cast<double>(sample.breaks_waiting);
    else if (column == "time_step")
      value = sample.time_step;
    else if (column == "plate_work")
      value = sample.budget.boundary_work;
    else if (column == "normal_damping_dissipation")
      value = sample.budget.normal_damping;
    else if (column == "tangential_damping_dissipation")
      value = sample.budget.tangential_damping;
    else if (column == "friction_dissipation")
      value = sample.budget.friction;
    else if (column == "breakage_dissipation")
      value = sample.breakage_dissipation;
    else if (column == "step")
      value = static_cast<double>(sample.step);
    else if (column == "phase")
      value = static_cast<double>(static_cast<int>(sample.phase));
    else
      throw std::invalid_argument("series column '" + column + "' is not one gouge run writes");
    row.push_back(value);
  }
  return row;
}

}  // namespace gouge::run
