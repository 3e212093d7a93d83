#pragma once
// The shear8k benchmark case (bench/data/shear8k.md): 7996 grains between two
// corrugated plates at about 10 MPa, periodic in x, frictionless walls in z.

#include <memory>
#include <string>

#include "gouge/simulation.hpp"

namespace gouge::bench {

struct Shear8kOptions {
  std::string csv_path;  // bench/data/shear8k.csv
  int tiles_x = 1;       // copies of the packing along the periodic x axis
  int threads = 1;
  ForceKernel force_kernel = ForceKernel::automatic;
  bool track_energy = false;  // the energy budget (SimulationSettings::track_energy)
};

// Builds the simulation exactly as shear8k.md describes; throws std::runtime_error
// naming the file and line when the CSV cannot be read.
std::unique_ptr<Simulation> make_shear8k(const Shear8kOptions& options);

// Where the packing is: GOUGE_SHEAR8K if set, else the path compiled in.
std::string shear8k_default_path();

}  // namespace gouge::bench
