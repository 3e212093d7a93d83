#pragma once
// One sphere of a packing, as the insertion makes it and a particle file holds it. Plain data in SI
// units; the runtime turns a list of these into the kernel's particles.

#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace gouge::sample {

struct Grain {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, centre
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s
  double diameter = 0.0;                               // m
  // Free text from the file: "grain", "bottom_plate", "top_plate", "fragment", … The runtime
  // decides what each kind means.
  std::string kind = "grain";
  std::int64_t id = -1;  // -1: not assigned (the caller numbers grains and plates together)
};

}  // namespace gouge::sample
