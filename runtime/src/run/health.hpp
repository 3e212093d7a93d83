#pragma once
// Blow-up detection: a run that has gone wrong stops with a message naming
// the particle, the step and the likely cause, before a bad state reaches a
// checkpoint.

#include <cstdint>
#include <optional>
#include <string>

#include "config/config.hpp"
#include "gouge/simulation.hpp"

namespace gouge::run {

// Largest overlap a contact may have, as a fraction of the smaller radius. At
// 10 MPa a typical contact of 120 µm glass-like grains overlaps by about 1% of
// the radius (Hertz); 20% is far beyond any sane load and means the contact
// law is being outrun.
inline constexpr double largest_sane_overlap = 0.2;

struct HealthLimits {
  double width = 0.0;              // m, between the side walls
  double initial_thickness = 0.0;  // m, plate centre to centre at the start
  double largest_overlap = largest_sane_overlap;
};

// The first problem found, or nothing: a non-finite position or velocity, a
// grain outside the plates or the side walls, an overlap beyond
// largest_overlap, or plates that have lost the layer.
std::optional<std::string> check_health(const Simulation& simulation, const config::Config& config,
                                        const HealthLimits& limits);

}  // namespace gouge::run
