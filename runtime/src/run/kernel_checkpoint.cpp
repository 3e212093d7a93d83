// KernelState <-> checkpoint entries. One table of the particle arrays and one
// of the pair arrays serve writing and reading, so the two cannot drift apart.

#include "run/kernel_checkpoint.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace gouge::run {

namespace {

using output::Checkpoint;

template <class Store>
auto double_arrays(Store& particles) {
  return std::array{std::pair{"position_x", &particles.position_x},
                    std::pair{"position_y", &particles.position_y},
                    std::pair{"position_z", &particles.position_z},
                    std::pair{"velocity_x", &particles.velocity_x},
                    std::pair{"velocity_y", &particles.velocity_y},
                    std::pair{"velocity_z", &particles.velocity_z},
                    std::pair{"angular_velocity_x", &particles.angular_velocity_x},
                    std::pair{"angular_velocity_y", &particles.angular_velocity_y},
                    std::pair{"angular_velocity_z", &particles.angular_velocity_z},
                    std::pair{"force_x", &particles.force_x},
                    std::pair{"force_y", &particles.force_y},
                    std::pair{"force_z", &particles.force_z},
                    std::pair{"torque_x", &particles.torque_x},
                    std::pair{"torque_y", &particles.torque_y},
                    std::pair{"torque_z", &particles.torque_z},
                    std::pair{"radius", &particles.radius},
                    std::pair{"inverse_mass", &particles.inverse_mass},
                    std::pair{"inverse_inertia", &particles.inverse_inertia}};
}

template <class State>
auto pair_arrays(State& state) {
  return std::array{std::pair{"shift_x", &state.pair_shift_x},
                    std::pair{"spring_x", &state.spring_x},
                    std::pair{"spring_y", &state.spring_y},
                    std::pair{"spring_z", &state.spring_z},
                    std::pair{"dissipated_normal", &state.dissipated_normal},
                    std::pair{"dissipated_tangential", &state.dissipated_tangential},
                    std::pair{"contact_work", &state.contact_work},
                    std::pair{"last_force_x", &state.last_force_x},
                    std::pair{"last_force_y", &state.last_force_y},
                    std::pair{"last_force_z", &state.last_force_z},
                    std::pair{"built_x", &state.built_x},
                    std::pair{"built_y", &state.built_y},
                    std::pair{"built_z", &state.built_z}};
}

template <class T>
std::span<const T> view(const AlignedVector<T>& values) {
  return {values.data(), values.size()};
}

template <class T>
AlignedVector<T> aligned(const std::vector<T>& values) {
  return AlignedVector<T>(values.begin(), values.end());
}

void put_vector(Checkpoint& checkpoint, const std::string& name, const Eigen::Vector3d& v) {
  checkpoint.put(name, std::span<const double>(v.data(), 3));
}

Eigen::Vector3d get_vector(const Checkpoint& checkpoint, const std::string& name) {
  const std::vector<double> v = checkpoint.get<double>(name);
  if (v.size() != 3) throw std::invalid_argument("checkpoint entry " + name + " is not a 3-vector");
  return {v[0], v[1], v[2]};
}

void put_group(Checkpoint& checkpoint, const std::string& prefix, const RigidGroup& group) {
  checkpoint.put_string(prefix + "name", group.name);
  checkpoint.put_scalar(prefix + "force_driven",
                        group.motion == RigidGroup::Motion::force_driven ? 1 : 0);
  put_vector(checkpoint, prefix + "velocity", group.velocity);
  checkpoint.put_scalar(prefix + "mass", group.mass);
  put_vector(checkpoint, prefix + "external_force", group.external_force);
  const std::array<std::int32_t, 3> free{group.free_axes[0], group.free_axes[1],
                                         group.free_axes[2]};
  checkpoint.put(prefix + "free_axes", std::span<const std::int32_t>(free));
  put_vector(checkpoint, prefix + "contact_force", group.contact_force);
  put_vector(checkpoint, prefix + "displacement", group.displacement);
  checkpoint.put_scalar(prefix + "work", group.work);
}

RigidGroup get_group(const Checkpoint& checkpoint, const std::string& prefix) {
  RigidGroup group;
  group.name = checkpoint.get_string(prefix + "name");
  group.motion = checkpoint.get_scalar<std::int64_t>(prefix + "force_driven") != 0
                     ? RigidGroup::Motion::force_driven
                     : RigidGroup::Motion::prescribed;
  group.velocity = get_vector(checkpoint, prefix + "velocity");
  group.mass = checkpoint.get_scalar<double>(prefix + "mass");
  group.external_force = get_vector(checkpoint, prefix + "external_force");
  const std::vector<std::int32_t> free = checkpoint.get<std::int32_t>(prefix + "free_axes");
  if (free.size() != 3) throw std::invalid_argument("checkpoint entry " + prefix + "free_axes");
  group.free_axes = {free[0] != 0, free[1] != 0, free[2] != 0};
  group.contact_force = get_vector(checkpoint, prefix + "contact_force");
  group.displacement = get_vector(checkpoint, prefix + "displacement");
  group.work = checkpoint.get_scalar<double>(prefix + "work");
  return group;
}

void put_wall(Checkpoint& checkpoint, const std::string& prefix, const PlanarWall& wall) {
  checkpoint.put_string(prefix + "name", wall.name);
  put_vector(checkpoint, prefix + "normal", wall.normal);
  checkpoint.put_scalar(prefix + "offset", wall.offset);
  put_vector(checkpoint, prefix + "velocity", wall.velocity);
  checkpoint.put_scalar(prefix + "material", wall.material);
}

PlanarWall get_wall(const Checkpoint& checkpoint, const std::string& prefix) {
  PlanarWall wall;
  wall.name = checkpoint.get_string(prefix + "name");
  wall.normal = get_vector(checkpoint, prefix + "normal");
  wall.offset = checkpoint.get_scalar<double>(prefix + "offset");
  wall.velocity = get_vector(checkpoint, prefix + "velocity");
  wall.material = static_cast<int>(checkpoint.get_scalar<std::int64_t>(prefix + "material"));
  return wall;
}

}  // namespace

void put_kernel_state(Checkpoint& checkpoint, const KernelState& state) {
  const ParticleStore& particles = state.particles;
  for (const auto& [name, array] : double_arrays(particles))
    checkpoint.put(std::string("kernel/particles/") + name, view(*array));
  checkpoint.put("kernel/particles/material", view(particles.material));
  checkpoint.put("kernel/particles/group", view(particles.group));
  checkpoint.put("kernel/particles/id", view(particles.id));
  checkpoint.put_scalar("kernel/particles/next_id", particles.next_id());
  checkpoint.put_scalar("kernel/particles/field_count", particles.field_count());
  for (int f = 0; f < particles.field_count(); ++f) {
    const std::string prefix = "kernel/fields/" + std::to_string(f) + "/";
    checkpoint.put_string(prefix + "name", particles.field_name(f));
    checkpoint.put_scalar(prefix + "initial_value", particles.field_initial_value(f));
    checkpoint.put(prefix + "values", view(particles.field(f)));
  }

  checkpoint.put("kernel/pairs/first", view(state.pair_first));
  checkpoint.put("kernel/pairs/second", view(state.pair_second));
  for (const auto& [name, array] : pair_arrays(state))
    checkpoint.put(std::string("kernel/pairs/") + name, view(*array));

  checkpoint.put_scalar("kernel/retired_normal", state.retired_normal);
  checkpoint.put_scalar("kernel/retired_tangential", state.retired_tangential);
  checkpoint.put_scalar("kernel/retired_work", state.retired_work);
  checkpoint.put_scalar("kernel/retired_wall_work", state.retired_wall_work);
  checkpoint.put_scalar("kernel/initial_elastic_energy", state.initial_elastic_energy);
  checkpoint.put_scalar("kernel/budget_started", state.budget_started ? 1 : 0);

  checkpoint.put_scalar("kernel/wall_count", static_cast<std::int64_t>(state.walls.size()));
  for (std::size_t w = 0; w < state.walls.size(); ++w)
    put_wall(checkpoint, "kernel/walls/" + std::to_string(w) + "/", state.walls[w]);
  checkpoint.put_scalar("kernel/built_wall_count",
                        static_cast<std::int64_t>(state.built_walls.size()));
  for (std::size_t w = 0; w < state.built_walls.size(); ++w)
    put_wall(checkpoint, "kernel/built_walls/" + std::to_string(w) + "/", state.built_walls[w]);
  checkpoint.put_scalar("kernel/group_count", static_cast<std::int64_t>(state.groups.size()));
  for (std::size_t g = 0; g < state.groups.size(); ++g)
    put_group(checkpoint, "kernel/groups/" + std::to_string(g) + "/", state.groups[g]);

  checkpoint.put_scalar("kernel/time", state.time);
  checkpoint.put_scalar("kernel/step", state.step);
  checkpoint.put_scalar("kernel/time_step", state.time_step);
  checkpoint.put_scalar("kernel/rebuild_due", state.rebuild_due ? 1 : 0);
  checkpoint.put_scalar("kernel/forces_due", state.forces_due ? 1 : 0);
}

KernelState get_kernel_state(const Checkpoint& checkpoint) {
  KernelState state;
  ParticleStore& particles = state.particles;
  const auto field_count = checkpoint.get_scalar<std::int64_t>("kernel/particles/field_count");
  for (std::int64_t f = 0; f < field_count; ++f) {
    const std::string prefix = "kernel/fields/" + std::to_string(f) + "/";
    particles.add_field(checkpoint.get_string(prefix + "name"),
                        checkpoint.get_scalar<double>(prefix + "initial_value"));
  }
  for (const auto& [name, array] : double_arrays(particles))
    *array = aligned(checkpoint.get<double>(std::string("kernel/particles/") + name));
  particles.material = aligned(checkpoint.get<std::int32_t>("kernel/particles/material"));
  particles.group = aligned(checkpoint.get<std::int32_t>("kernel/particles/group"));
  particles.id = aligned(checkpoint.get<std::int64_t>("kernel/particles/id"));
  const std::size_t n = particles.size();
  for (const auto& [name, array] : double_arrays(particles)) {
    if (array->size() != n)
      throw std::invalid_argument(std::string("checkpoint: kernel/particles/") + name + " holds " +
                                  std::to_string(array->size()) + " values for " +
                                  std::to_string(n) + " particles");
  }
  if (particles.material.size() != n || particles.group.size() != n)
    throw std::invalid_argument("checkpoint: particle material or group arrays do not fit");
  for (std::int64_t f = 0; f < field_count; ++f) {
    const int index = static_cast<int>(f);
    particles.field(index) =
        aligned(checkpoint.get<double>("kernel/fields/" + std::to_string(f) + "/values"));
    if (particles.field(index).size() != n)
      throw std::invalid_argument("checkpoint: particle field " + particles.field_name(index) +
                                  " does not fit the particles");
  }
  particles.set_next_id(checkpoint.get_scalar<std::int64_t>("kernel/particles/next_id"));

  state.pair_first = aligned(checkpoint.get<std::int64_t>("kernel/pairs/first"));
  state.pair_second = aligned(checkpoint.get<std::int64_t>("kernel/pairs/second"));
  for (const auto& [name, array] : pair_arrays(state))
    *array = aligned(checkpoint.get<double>(std::string("kernel/pairs/") + name));

  state.retired_normal = checkpoint.get_scalar<double>("kernel/retired_normal");
  state.retired_tangential = checkpoint.get_scalar<double>("kernel/retired_tangential");
  state.retired_work = checkpoint.get_scalar<double>("kernel/retired_work");
  state.retired_wall_work = checkpoint.get_scalar<double>("kernel/retired_wall_work");
  state.initial_elastic_energy = checkpoint.get_scalar<double>("kernel/initial_elastic_energy");
  state.budget_started = checkpoint.get_scalar<std::int64_t>("kernel/budget_started") != 0;

  const auto walls = checkpoint.get_scalar<std::int64_t>("kernel/wall_count");
  for (std::int64_t w = 0; w < walls; ++w)
    state.walls.push_back(get_wall(checkpoint, "kernel/walls/" + std::to_string(w) + "/"));
  // Checkpoints written before the walls at the last build were kept have
  // none: the resumed run rebuilds its neighbour list first (set below).
  const bool has_built_walls = checkpoint.contains("kernel/built_wall_count");
  const auto built_walls =
      has_built_walls ? checkpoint.get_scalar<std::int64_t>("kernel/built_wall_count") : 0;
  for (std::int64_t w = 0; w < built_walls; ++w) {
    state.built_walls.push_back(
        get_wall(checkpoint, "kernel/built_walls/" + std::to_string(w) + "/"));
  }
  const auto groups = checkpoint.get_scalar<std::int64_t>("kernel/group_count");
  for (std::int64_t g = 0; g < groups; ++g)
    state.groups.push_back(get_group(checkpoint, "kernel/groups/" + std::to_string(g) + "/"));

  state.time = checkpoint.get_scalar<double>("kernel/time");
  state.step = checkpoint.get_scalar<std::int64_t>("kernel/step");
  state.time_step = checkpoint.get_scalar<double>("kernel/time_step");
  state.rebuild_due =
      checkpoint.get_scalar<std::int64_t>("kernel/rebuild_due") != 0 || !has_built_walls;
  state.forces_due = checkpoint.get_scalar<std::int64_t>("kernel/forces_due") != 0;
  return state;
}

}  // namespace gouge::run
