// Saving and restoring the complete state (gouge/state.hpp).

#include <algorithm>
#include <stdexcept>
#include <string>

#include "gouge/simulation.hpp"
#include "kinematics.hpp"
#include "neighbour.hpp"

namespace gouge {

KernelState Simulation::save_state() const {
  require_current_store("save_state()");
  KernelState state;
  state.particles = particles_;
  const auto real = [&](const auto& array) {
    return std::decay_t<decltype(array)>(array.begin(),
                                         array.begin() + static_cast<std::ptrdiff_t>(pairs_.count));
  };
  const auto real_count = static_cast<std::ptrdiff_t>(pairs_.count);
  state.pair_first.assign(pairs_.first.begin(), pairs_.first.begin() + real_count);
  state.pair_second.assign(pairs_.second.begin(), pairs_.second.begin() + real_count);
  state.pair_shift_x = real(pairs_.shift_x);
  state.spring_x = real(pairs_.spring_x);
  state.spring_y = real(pairs_.spring_y);
  state.spring_z = real(pairs_.spring_z);
  state.dissipated_normal = real(pairs_.dissipated_normal);
  state.dissipated_tangential = real(pairs_.dissipated_tangential);
  state.contact_work = real(pairs_.contact_work);
  state.retired_normal = energy_totals_.normal;
  state.retired_tangential = energy_totals_.tangential;
  state.retired_work = energy_totals_.work;
  state.initial_elastic_energy = initial_elastic_energy_;
  state.budget_started = budget_started_;
  state.last_force_x = real(pairs_.last_force_x);
  state.last_force_y = real(pairs_.last_force_y);
  state.last_force_z = real(pairs_.last_force_z);
  state.retired_wall_work = energy_totals_.wall_work;
  state.built_x = built_x_;
  state.built_y = built_y_;
  state.built_z = built_z_;
  state.walls = walls_;
  state.built_walls = built_walls_;
  state.groups = groups_;
  state.time = time_;
  state.step = step_count_;
  state.time_step = settings_.time_step;
  state.rebuild_due = rebuild_due_;
  state.forces_due = forces_due_;
  return state;
}

void Simulation::restore_state(const KernelState& state) {
  const std::size_t n = state.particles.size();
  const std::size_t count = state.pair_first.size();
  if (n > detail::largest_particle_count)
    throw std::invalid_argument("kernel state: " + std::to_string(n) +
                                " particles, more than a simulation holds (" +
                                std::to_string(detail::largest_particle_count) + ")");
  for (const auto* array : {&state.pair_second}) {
    if (array->size() != count)
      throw std::invalid_argument("kernel state: pair arrays differ in length");
  }
  for (const auto* array :
       {&state.pair_shift_x, &state.spring_x, &state.spring_y, &state.spring_z,
        &state.dissipated_normal, &state.dissipated_tangential, &state.contact_work,
        &state.last_force_x, &state.last_force_y, &state.last_force_z}) {
    if (array->size() != count)
      throw std::invalid_argument("kernel state: pair arrays differ in length");
  }
  for (std::size_t k = 0; k < count; ++k) {
    if (state.pair_first[k] < 0 || state.pair_second[k] < 0 ||
        static_cast<std::size_t>(state.pair_first[k]) >= n ||
        static_cast<std::size_t>(state.pair_second[k]) >= n) {
      throw std::invalid_argument("kernel state: pair " + std::to_string(k) +
                                  " names a particle that does not exist");
    }
    // The half list's order, on which the pass's sums rely (pair_pass_impl.hpp).
    if (state.pair_first[k] >= state.pair_second[k]) {
      throw std::invalid_argument("kernel state: pair " + std::to_string(k) + " joins particle " +
                                  std::to_string(state.pair_first[k]) + " to " +
                                  std::to_string(state.pair_second[k]) +
                                  "; a pair's first particle must come before its second");
    }
  }
  if (!state.rebuild_due &&
      (state.built_x.size() != n || state.built_y.size() != n || state.built_z.size() != n)) {
    throw std::invalid_argument("kernel state: build positions do not match the particles");
  }
  if (!state.rebuild_due && state.built_walls.size() != state.walls.size())
    throw std::invalid_argument("kernel state: the walls at the last build do not match the walls");
  for (const auto& group : state.groups) {
    if (group.motion == RigidGroup::Motion::force_driven && !(group.mass > 0.0)) {
      throw std::invalid_argument("kernel state: force-driven group '" + group.name +
                                  "' has no mass");
    }
  }
  for (std::size_t q = 0; q < n; ++q) {
    if (state.particles.material[q] < 0 || state.particles.material[q] >= materials_.size()) {
      throw std::invalid_argument("kernel state: particle id " +
                                  std::to_string(state.particles.id[q]) +
                                  " has a material this simulation does not know");
    }
    if (state.particles.group[q] >= static_cast<int>(state.groups.size())) {
      throw std::invalid_argument("kernel state: particle id " +
                                  std::to_string(state.particles.id[q]) +
                                  " belongs to a rigid group that does not exist");
    }
  }

  // The named per-particle fields the kernel itself keeps (wall energy, wall springs).
  const ParticleStore& incoming = state.particles;
  const std::array<int, 4> energy_fields{incoming.field_index("wall_dissipated_normal"),
                                         incoming.field_index("wall_dissipated_tangential"),
                                         incoming.field_index("wall_contact_work"),
                                         incoming.field_index("wall_work")};
  for (int field : energy_fields) {
    if (field < 0)
      throw std::invalid_argument("kernel state: the particles carry no wall energy fields");
  }
  std::vector<std::array<int, 3>> spring_fields, force_fields;
  for (std::size_t w = 0; w < state.walls.size(); ++w) {
    const std::string prefix = "wall_spring_" + std::to_string(w) + "_";
    const std::array<int, 3> fields{incoming.field_index(prefix + "x"),
                                    incoming.field_index(prefix + "y"),
                                    incoming.field_index(prefix + "z")};
    if (fields[0] < 0 || fields[1] < 0 || fields[2] < 0) {
      throw std::invalid_argument("kernel state: the particles carry no spring fields for wall " +
                                  std::to_string(w));
    }
    spring_fields.push_back(fields);
    const std::string force = "wall_force_" + std::to_string(w) + "_";
    const std::array<int, 3> last{incoming.field_index(force + "x"),
                                  incoming.field_index(force + "y"),
                                  incoming.field_index(force + "z")};
    if (last[0] < 0 || last[1] < 0 || last[2] < 0) {
      throw std::invalid_argument("kernel state: the particles carry no force fields for wall " +
                                  std::to_string(w));
    }
    force_fields.push_back(last);
  }

  store_current_ = true;  // the state's store is whole
  particles_ = state.particles;
  walls_ = state.walls;
  groups_ = state.groups;
  wall_energy_fields_ = energy_fields;
  wall_springs_ = spring_fields;
  wall_last_forces_ = force_fields;
  free_count_ = static_cast<std::size_t>(std::count_if(
      particles_.group.begin(), particles_.group.end(), [](std::int32_t g) { return g < 0; }));

  pairs_.resize(count, last_particle(particles_.size()));
  std::copy(state.pair_first.begin(), state.pair_first.end(), pairs_.first.begin());
  std::copy(state.pair_second.begin(), state.pair_second.end(), pairs_.second.begin());
  std::copy(state.pair_shift_x.begin(), state.pair_shift_x.end(), pairs_.shift_x.begin());
  std::copy(state.spring_x.begin(), state.spring_x.end(), pairs_.spring_x.begin());
  std::copy(state.spring_y.begin(), state.spring_y.end(), pairs_.spring_y.begin());
  std::copy(state.spring_z.begin(), state.spring_z.end(), pairs_.spring_z.begin());
  std::copy(state.dissipated_normal.begin(), state.dissipated_normal.end(),
            pairs_.dissipated_normal.begin());
  std::copy(state.dissipated_tangential.begin(), state.dissipated_tangential.end(),
            pairs_.dissipated_tangential.begin());
  std::copy(state.contact_work.begin(), state.contact_work.end(), pairs_.contact_work.begin());
  std::copy(state.last_force_x.begin(), state.last_force_x.end(), pairs_.last_force_x.begin());
  std::copy(state.last_force_y.begin(), state.last_force_y.end(), pairs_.last_force_y.begin());
  std::copy(state.last_force_z.begin(), state.last_force_z.end(), pairs_.last_force_z.begin());
  energy_totals_ = {state.retired_normal, state.retired_tangential, state.retired_work,
                    state.retired_wall_work};
  initial_elastic_energy_ = state.initial_elastic_energy;
  budget_started_ = state.budget_started;
  detail::build_gather_lists(pairs_, n);
  refresh_coefficients();
  // The wall candidates (assign_slices) are found from the built positions and walls.
  built_x_ = state.built_x;
  built_y_ = state.built_y;
  built_z_ = state.built_z;
  built_walls_ = state.built_walls;
  assign_slices();

  time_ = state.time;
  step_count_ = state.step;
  set_time_step(state.time_step);
  rebuild_due_ = state.rebuild_due;
  forces_due_ = state.forces_due;
  kinematics_current_ = false;
  grains_ahead_ = false;
  pair_results_current_ = false;  // not saved: the next force pass writes them
}

}  // namespace gouge
