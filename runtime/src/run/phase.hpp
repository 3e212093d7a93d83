#pragma once
// The stages of a shear-cell run, in order. A checkpoint stores the phase, so a
// resumed run rebuilds the simulation with that phase's modulus and time step.

#include <string_view>

namespace gouge::run {

enum class Phase : int {
  compaction = 0,  // the top plate descends at loading.compaction_velocity
  settling = 1,    // the servo holds the stress, the bottom plate at rest
  shearing = 2,    // the bottom plate moves at loading.shear_velocity
  finished = 3,
};

inline std::string_view phase_name(Phase phase) {
  switch (phase) {
    case Phase::compaction:
      return "compaction";
    case Phase::settling:
      return "settling";
    case Phase::shearing:
      return "shearing";
    case Phase::finished:
      return "finished";
  }
  return "unknown";
}

}  // namespace gouge::run
