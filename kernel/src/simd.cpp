#include "gouge/simd.hpp"

#include <stdexcept>

#include <xsimd/xsimd.hpp>

#include "gather_ahead.hpp"
#include "pair_pass.hpp"
#include "wall_pass.hpp"

namespace gouge {

bool force_kernel_available(ForceKernel kernel) {
  const auto cpu = xsimd::available_architectures();
  switch (kernel) {
    case ForceKernel::automatic:
    case ForceKernel::scalar:
      return true;
    case ForceKernel::sse4_2:
      return cpu.sse4_2;
    case ForceKernel::avx2:
      return cpu.avx2 && cpu.fma3_avx2;
    case ForceKernel::avx512:
      return cpu.avx512f && cpu.avx512dq && cpu.fma3_avx2;
  }
  return false;
}

ForceKernel best_force_kernel() {
  for (ForceKernel kernel : {ForceKernel::avx512, ForceKernel::avx2, ForceKernel::sse4_2})
    if (force_kernel_available(kernel)) return kernel;
  return ForceKernel::scalar;
}

std::string force_kernel_name(ForceKernel kernel) {
  switch (kernel) {
    case ForceKernel::automatic:
      return "auto";
    case ForceKernel::scalar:
      return "scalar";
    case ForceKernel::sse4_2:
      return "sse4.2";
    case ForceKernel::avx2:
      return "avx2";
    case ForceKernel::avx512:
      return "avx512";
  }
  return "unknown";
}

ForceKernel parse_force_kernel(const std::string& name) {
  for (ForceKernel kernel : {ForceKernel::automatic, ForceKernel::scalar, ForceKernel::sse4_2,
                             ForceKernel::avx2, ForceKernel::avx512}) {
    if (force_kernel_name(kernel) == name) return kernel;
  }
  throw std::invalid_argument("force kernel '" + name +
                              "' is not known; allowed: auto, scalar, sse4.2, avx2, avx512");
}

int force_kernel_width(ForceKernel kernel) {
  switch (kernel) {
    case ForceKernel::sse4_2:
      return 2;
    case ForceKernel::avx2:
      return 4;
    case ForceKernel::avx512:
      return 8;
    default:
      return 1;
  }
}

namespace detail {
namespace {
// The implementation of one pass for the kernel: scalar, SSE4.2, AVX2 or AVX-512.
template <class Function>
Function for_kernel(ForceKernel kernel, Function scalar, Function sse4_2, Function avx2,
                    Function avx512) {
  switch (kernel) {
    case ForceKernel::sse4_2:
      return sse4_2;
    case ForceKernel::avx2:
      return avx2;
    case ForceKernel::avx512:
      return avx512;
    default:
      return scalar;
  }
}
}  // namespace

PairPassFunction pair_pass_function(ForceKernel kernel) {
  return for_kernel(kernel, pair_pass_scalar, pair_pass_sse4_2, pair_pass_avx2, pair_pass_avx512);
}

WallPassFunction wall_pass_function(ForceKernel kernel) {
  return for_kernel(kernel, wall_pass_scalar, wall_pass_sse4_2, wall_pass_avx2, wall_pass_avx512);
}

// SSE4.2 and AVX2 take the scalar gather: only an AVX-512 one is written.
GatherAheadFunction gather_ahead_function(ForceKernel kernel) {
  return for_kernel(kernel, gather_ahead_scalar, gather_ahead_scalar, gather_ahead_scalar,
                    gather_ahead_avx512);
}
}  // namespace detail

}  // namespace gouge
