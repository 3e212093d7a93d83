#include "gouge/particles.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <type_traits>

namespace gouge {

template <class Visitor>
void ParticleStore::for_each_array(Visitor&& visit) {
  for (auto* array :
       {&position_x, &position_y, &position_z, &velocity_x, &velocity_y, &velocity_z,
        &angular_velocity_x, &angular_velocity_y, &angular_velocity_z, &force_x, &force_y, &force_z,
        &torque_x, &torque_y, &torque_z, &radius, &inverse_mass, &inverse_inertia}) {
    visit(*array);
  }
  visit(material);
  visit(group);
  visit(id);
  for (auto& field : fields_)
    visit(field.values);
}

void ParticleStore::append(const ParticleSpec& spec, double density) {
  if (!(spec.radius > 0.0) || !std::isfinite(spec.radius)) {
    throw std::invalid_argument("particle radius = " + std::to_string(spec.radius) +
                                " m is out of range; allowed: a finite value > 0");
  }
  if (!spec.position.allFinite() || !spec.velocity.allFinite() ||
      !spec.angular_velocity.allFinite()) {
    throw std::invalid_argument("particle position, velocity and angular velocity must be finite");
  }
  // The largest int64 is no id: the next free one would not exist.
  constexpr std::int64_t largest_id = std::numeric_limits<std::int64_t>::max() - 1;
  if (spec.id > largest_id)
    throw std::invalid_argument("particle id = " + std::to_string(spec.id) +
                                " is out of range; allowed: 0 to " + std::to_string(largest_id) +
                                ", or < 0 for the next free id");
  const std::int64_t identifier = spec.id >= 0 ? spec.id : next_id_;
  if (identifier > largest_id)
    throw std::invalid_argument("no free particle id is left (the largest is " +
                                std::to_string(largest_id) + ")");
  next_id_ = std::max(next_id_, identifier + 1);
  const bool rigid_member = spec.group >= 0;
  const double mass =
      4.0 / 3.0 * std::numbers::pi * spec.radius * spec.radius * spec.radius * density;

  position_x.push_back(spec.position.x());
  position_y.push_back(spec.position.y());
  position_z.push_back(spec.position.z());
  velocity_x.push_back(spec.velocity.x());
  velocity_y.push_back(spec.velocity.y());
  velocity_z.push_back(spec.velocity.z());
  angular_velocity_x.push_back(rigid_member ? 0.0 : spec.angular_velocity.x());
  angular_velocity_y.push_back(rigid_member ? 0.0 : spec.angular_velocity.y());
  angular_velocity_z.push_back(rigid_member ? 0.0 : spec.angular_velocity.z());
  for (auto* array : {&force_x, &force_y, &force_z, &torque_x, &torque_y, &torque_z})
    array->push_back(0.0);
  radius.push_back(spec.radius);
  inverse_mass.push_back(rigid_member ? 0.0 : 1.0 / mass);
  // Solid sphere: I = 2/5 m r².
  inverse_inertia.push_back(rigid_member ? 0.0 : 1.0 / (0.4 * mass * spec.radius * spec.radius));
  material.push_back(spec.material);
  group.push_back(spec.group);
  id.push_back(identifier);
  for (auto& field : fields_)
    field.values.push_back(field.initial_value);
}

int ParticleStore::add_field(const std::string& name, double initial_value) {
  if (field_index(name) >= 0)
    throw std::invalid_argument("particle field '" + name + "' exists already");
  fields_.push_back(Field{name, initial_value, AlignedVector<double>(size(), initial_value)});
  return static_cast<int>(fields_.size()) - 1;
}

void ParticleStore::set_next_id(std::int64_t next) {
  for (const std::int64_t present : id) {
    if (present >= next) {
      throw std::invalid_argument("next particle id = " + std::to_string(next) +
                                  " is not above the id " + std::to_string(present) +
                                  " of a particle present");
    }
  }
  next_id_ = next;
}

int ParticleStore::field_index(const std::string& name) const {
  for (std::size_t k = 0; k < fields_.size(); ++k)
    if (fields_[k].name == name) return static_cast<int>(k);
  return -1;
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  // One spare buffer per element type (permute_through): one allocation per
  // type instead of one per array, fresh memory being dear (kernel/src/neighbour.hpp).
  std::tuple<AlignedVector<double>, AlignedVector<std::int32_t>, AlignedVector<std::int64_t>>
      spares;
  for_each_array([&](auto& array) {
    permute_through(array, order, std::get<std::remove_reference_t<decltype(array)>>(spares));
  });
}

void ParticleStore::remove_if(const std::vector<bool>& remove) {
  for_each_array([&](auto& array) {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < array.size(); ++k)
      if (!remove[k]) array[kept++] = array[k];
    array.resize(kept);
  });
}

}  // namespace gouge
