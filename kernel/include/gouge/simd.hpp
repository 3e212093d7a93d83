#pragma once
// Selection of the force kernel: the scalar reference or an xsimd batch kernel
// compiled for one instruction set and chosen at start-up.

#include <string>

namespace gouge {

enum class ForceKernel { automatic, scalar, sse4_2, avx2, avx512 };

// The best kernel this processor runs (what `automatic` resolves to).
ForceKernel best_force_kernel();
// Whether this processor and build can run the kernel.
bool force_kernel_available(ForceKernel kernel);
std::string force_kernel_name(ForceKernel kernel);
// Parses "auto", "scalar", "sse4.2", "avx2" or "avx512"; throws std::invalid_argument otherwise.
ForceKernel parse_force_kernel(const std::string& name);
// SIMD width in doubles of a kernel (1 for scalar).
int force_kernel_width(ForceKernel kernel);

}  // namespace gouge
