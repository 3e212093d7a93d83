// The sample a run starts from (sample_setup.hpp).

#include "run/sample_setup.hpp"

#include <algorithm>

#include <fmt/core.h>

#include "sample/insertion.hpp"
#include "sample/particle_file.hpp"

namespace gouge::run {

std::vector<sample::Grain> make_sample(const config::Config& config, std::mt19937_64& random) {
  const config::SampleConfig& s = config.sample;
  if (!s.particle_file.empty()) {
    try {
      return sample::read_particle_file(s.particle_file);
    } catch (const sample::ParticleFileError& error) {
      throw config::ConfigError(
          fmt::format("sample.particle_file = '{}': {}", s.particle_file, error.what()));
    }
  }
  const double height = std::max(
      s.thickness, sample::region_height_for_fraction(s.grains, s.diameter_min, s.diameter_max,
                                                      s.length, s.width, insertion_fraction));
  sample::InsertionSettings settings;
  settings.count = s.grains;
  settings.diameter_min = s.diameter_min;
  settings.diameter_max = s.diameter_max;
  const sample::InsertionRegion region{s.length, s.width, 0.0, height};
  try {
    return sample::insert_grains(settings, region, random);
  } catch (const sample::InsertionError& error) {
    throw config::ConfigError(fmt::format("sample.grains = {}: {}", s.grains, error.what()));
  }
}

}  // namespace gouge::run
