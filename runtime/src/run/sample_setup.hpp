#pragma once
// The sample a run starts from (DESIGN §4): grains read from
// sample.particle_file, or inserted at random without overlaps.

#include <random>
#include <vector>

#include "config/config.hpp"
#include "sample/grain.hpp"

namespace gouge::run {

// Random sequential insertion jams near a solid fraction of 0.38; grains are
// inserted into a region tall enough to hold them at this fraction, or
// sample.thickness when that is taller, and the compaction brings them to the
// stress (the paper's 1.5 mm layer is the compacted one).
inline constexpr double insertion_fraction = 0.30;

// Grains only (kind "grain"), above y = 0, with their bottoms at y ≥ 0; or the
// file's particles, plates included. Throws config::ConfigError naming
// sample.particle_file or sample.grains when the sample cannot be made.
std::vector<sample::Grain> make_sample(const config::Config& config, std::mt19937_64& random);

}  // namespace gouge::run
