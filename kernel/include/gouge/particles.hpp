#pragma once
// Structure-of-arrays particle store. Grains and the spheres of rigid groups
// (the corrugated plates) live in the same arrays; a rigid member has group ≥ 0
// and zero inverse mass and inertia, so one contact kernel serves every pair.
// Identifiers are stable; indices change when the kernel reorders particles.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gouge/aligned.hpp"

namespace gouge {

struct ParticleSpec {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s
  double radius = 0.0;                                         // m
  int material = 0;                                            // index into the MaterialTable
  int group = -1;        // rigid group index, or -1 for a free grain
  std::int64_t id = -1;  // stable identifier; -1 assigns the next free one
};

class ParticleStore {
 public:
  // Kinematics, SI.
  AlignedVector<double> position_x, position_y, position_z;
  AlignedVector<double> velocity_x, velocity_y, velocity_z;
  AlignedVector<double> angular_velocity_x, angular_velocity_y, angular_velocity_z;
  AlignedVector<double> force_x, force_y, force_z;     // N, total on the particle
  AlignedVector<double> torque_x, torque_y, torque_z;  // N·m
  // Properties.
  AlignedVector<double> radius;           // m
  AlignedVector<double> inverse_mass;     // 1/kg; 0 for rigid-group members
  AlignedVector<double> inverse_inertia;  // 1/(kg m²), I = 2/5 m r²; 0 for members
  AlignedVector<std::int32_t> material;   // material index
  AlignedVector<std::int32_t> group;      // rigid group, −1 for free grains
  AlignedVector<std::int64_t> id;         // stable identifier

  std::size_t size() const { return id.size(); }

  // Appends one particle with mass from the material density (m = 4/3 π r³ ρ).
  // Rigid-group members get zero inverse mass and inertia.
  void append(const ParticleSpec& spec, double density);

  // Named per-particle scalar fields owned by the caller (breakage strength,
  // generation, a wall's spring history, …); they move with the particles
  // when the kernel reorders, adds or removes them. Returns the field index.
  int add_field(const std::string& name, double initial_value = 0.0);
  int field_index(const std::string& name) const;  // −1 when absent
  AlignedVector<double>& field(int index) {
    return fields_[static_cast<std::size_t>(index)].values;
  }
  const AlignedVector<double>& field(int index) const {
    return fields_[static_cast<std::size_t>(index)].values;
  }
  const std::string& field_name(int index) const {
    return fields_[static_cast<std::size_t>(index)].name;
  }
  int field_count() const { return static_cast<int>(fields_.size()); }
  // The value a field takes for particles appended later.
  double field_initial_value(int index) const {
    return fields_[static_cast<std::size_t>(index)].initial_value;
  }

  // Reorders every array: new index k holds the particle at old index order[k].
  void permute(const std::vector<std::uint32_t>& order);
  // Removes the particles whose flag is true, keeping the order of the rest.
  void remove_if(const std::vector<bool>& remove);

  // Highest identifier used so far plus one.
  std::int64_t next_id() const { return next_id_; }
  // Restores next_id() (a checkpoint's store is rebuilt array by array, so ids
  // of removed particles are never handed out again). Throws std::invalid_argument
  // unless next is above every identifier present.
  void set_next_id(std::int64_t next);

 private:
  struct Field {
    std::string name;
    double initial_value;
    AlignedVector<double> values;
  };
  std::vector<Field> fields_;
  std::int64_t next_id_ = 0;

  template <class Visitor>
  void for_each_array(Visitor&& visit);
};

}  // namespace gouge
