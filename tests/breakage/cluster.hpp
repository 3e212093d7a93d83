#pragma once
// Small static clusters for the breakage tests: a simulation of the shear8k
// grain material (physics.hpp), and each particle's stress, q and potential
// energy looked up by id (the kernel reorders particles at rebuilds).

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "gouge/breakage/particle_stress.hpp"
#include "gouge/breakage/potential_energy.hpp"
#include "gouge/simulation.hpp"
#include "physics.hpp"

namespace gouge::test {

// One grain material (index 0) with the given grain–grain friction and restitution.
inline std::unique_ptr<Simulation> cluster_simulation(int threads = 1, Box box = {},
                                                      double friction = 0.5,
                                                      double restitution = 0.87) {
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  materials.set_interaction(grain, grain, {friction, restitution});
  SimulationSettings settings;
  settings.time_step = 1e-9;
  settings.skin = 5e-6;
  settings.threads = threads;
  settings.box = box;
  return std::make_unique<Simulation>(settings, std::move(materials));
}

// A sphere of the given material. Spelled out because `{}` for an Eigen vector
// in a ParticleSpec initialiser leaves it uninitialised, not zero.
inline ParticleSpec grain_spec(const Eigen::Vector3d& position, double radius,
                               const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero(),
                               const Eigen::Vector3d& spin = Eigen::Vector3d::Zero(),
                               std::int64_t id = -1, int material = 0) {
  ParticleSpec spec;
  spec.position = position;
  spec.velocity = velocity;
  spec.angular_velocity = spin;
  spec.radius = radius;
  spec.material = material;
  spec.id = id;
  return spec;
}

struct Loads {
  Eigen::Matrix3d stress;   // σ, Pa
  double octahedral_shear;  // q, Pa
  double potential_energy;  // J
};

// Every particle's loads at the current state (after a force pass), by id.
inline std::map<std::int64_t, Loads> loads_by_id(const Simulation& simulation) {
  std::vector<WallContact> walls;
  simulation.wall_contacts(walls);
  breakage::ParticleStress stress;
  breakage::particle_stress(simulation, walls, stress);
  std::vector<double> energy;
  breakage::particle_potential_energy(simulation, walls, energy);
  std::map<std::int64_t, Loads> loads;
  for (std::size_t q = 0; q < simulation.particles().size(); ++q)
    loads[simulation.particles().id[q]] = {stress.tensor(q), stress.octahedral_shear[q], energy[q]};
  return loads;
}

// The largest |component| of a tensor, for relative tolerances.
inline double largest(const Eigen::Matrix3d& tensor) {
  return tensor.cwiseAbs().maxCoeff();
}

// q from the components (σ1−σ2)² + (σ2−σ3)² + (σ1−σ3)² = (σxx−σyy)² + (σyy−σzz)² + (σzz−σxx)²
// + 6(σxy² + σyz² + σxz²): the invariant form, with no eigen solver.
inline double octahedral_from_components(const Eigen::Matrix3d& s) {
  const double a = s(0, 0) - s(1, 1), b = s(1, 1) - s(2, 2), c = s(2, 2) - s(0, 0);
  const double shear = s(0, 1) * s(0, 1) + s(1, 2) * s(1, 2) + s(0, 2) * s(0, 2);
  return std::sqrt(a * a + b * b + c * c + 6.0 * shear) / 3.0;
}

}  // namespace gouge::test
