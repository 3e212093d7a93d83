// Two glass-like spheres meet head on and rebound: the smallest use of the kernel.
#include <cstdio>

#include <gouge/gouge.hpp>

int main() {
  gouge::MaterialTable materials;
  const int glass = materials.add({"glass", 65e9, 0.25, 2900.0});
  materials.set_interaction(glass, glass, {0.5, 0.87});
  gouge::SimulationSettings settings;
  settings.time_step = 1e-9;
  settings.threads = 1;
  gouge::Simulation simulation(settings, std::move(materials));
  gouge::ParticleSpec left, right;
  left.radius = right.radius = 60e-6;
  left.position = {-61e-6, 0.0, 0.0};
  right.position = {61e-6, 0.0, 0.0};
  left.velocity = {1.0, 0.0, 0.0};
  right.velocity = {-1.0, 0.0, 0.0};
  const auto id = simulation.add_particle(left);
  simulation.add_particle(right);
  simulation.run(5000);
  const double v =
      simulation.particles().velocity_x[static_cast<std::size_t>(simulation.index_of(id))];
  std::printf("rebound speed %.4f m/s (restitution 0.87 expected)\n", -v);
  return (v < -0.8 && v > -0.95) ? 0 : 1;
}
