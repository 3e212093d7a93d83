// Saving and restoring the complete state (gouge/state.hpp).

#include <algorithm>
#include <stdexcept>
#include <string>

#include "gouge/simulation.hpp"
#include "neighbour.hpp"

namespace gouge {

KernelState Simulation::save_state() const {
  KernelState state;
  state.particles = particles_;
  const auto real = [&](const auto& array) {
    return std::decay_t<decltype(array)>(array.begin(),
                                         array.begin() + static_cast<std::ptrdiff_t>(pairs_.count));
  };
  state.pair_first = real(pairs_.first);
  state.pair_second = real(pairs_.second);
  state.pair_shift_x = real(pairs_.shift_x);
  state.spring_x = real(pairs_.spring_x);
  state.spring_y = real(pairs_.spring_y);
  state.spring_z = real(pairs_.spring_z);
  state.built_x = built_x_;
  state.built_y = built_y_;
  state.built_z = built_z_;
  state.walls = walls_;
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
  for (const auto* array : {&state.pair_second}) {
    if (array->size() != count)
      throw std::invalid_argument("kernel state: pair arrays differ in length");
  }
  for (const auto* array :
       {&state.pair_shift_x, &state.spring_x, &state.spring_y, &state.spring_z}) {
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
  }
  if (!state.rebuild_due &&
      (state.built_x.size() != n || state.built_y.size() != n || state.built_z.size() != n)) {
    throw std::invalid_argument("kernel state: build positions do not match the particles");
  }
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

  particles_ = state.particles;
  walls_ = state.walls;
  groups_ = state.groups;
  wall_springs_.clear();
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const std::string prefix = "wall_spring_" + std::to_string(w) + "_";
    std::array<int, 3> fields{particles_.field_index(prefix + "x"),
                              particles_.field_index(prefix + "y"),
                              particles_.field_index(prefix + "z")};
    if (fields[0] < 0 || fields[1] < 0 || fields[2] < 0) {
      throw std::invalid_argument("kernel state: the particles carry no spring fields for wall " +
                                  std::to_string(w));
    }
    wall_springs_.push_back(fields);
  }
  free_count_ = static_cast<std::size_t>(std::count_if(
      particles_.group.begin(), particles_.group.end(), [](std::int32_t g) { return g < 0; }));

  pairs_.resize(count);
  std::copy(state.pair_first.begin(), state.pair_first.end(), pairs_.first.begin());
  std::copy(state.pair_second.begin(), state.pair_second.end(), pairs_.second.begin());
  std::copy(state.pair_shift_x.begin(), state.pair_shift_x.end(), pairs_.shift_x.begin());
  std::copy(state.spring_x.begin(), state.spring_x.end(), pairs_.spring_x.begin());
  std::copy(state.spring_y.begin(), state.spring_y.end(), pairs_.spring_y.begin());
  std::copy(state.spring_z.begin(), state.spring_z.end(), pairs_.spring_z.begin());
  detail::build_gather_lists(pairs_, n);
  refresh_coefficients();
  assign_slices();

  built_x_ = state.built_x;
  built_y_ = state.built_y;
  built_z_ = state.built_z;
  time_ = state.time;
  step_count_ = state.step;
  set_time_step(state.time_step);
  rebuild_due_ = state.rebuild_due;
  forces_due_ = state.forces_due;
  kinematics_current_ = false;
}

}  // namespace gouge
