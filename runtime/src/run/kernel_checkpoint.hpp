#pragma once
// A kernel state (gouge/state.hpp) in a checkpoint file, bit for bit: every
// array and value of KernelState under the group "kernel/", so that a run
// restored from it continues exactly as the one that wrote it.

#include <string_view>

#include "gouge/state.hpp"
#include "output/checkpoint.hpp"

namespace gouge::run {

void put_kernel_state(output::Checkpoint& checkpoint, const KernelState& state);

// Throws output::OutputError naming the entry when one is missing or of the
// wrong type, and std::invalid_argument when the arrays do not fit together.
KernelState get_kernel_state(const output::Checkpoint& checkpoint);

}  // namespace gouge::run
