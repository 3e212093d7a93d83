#include <fmt/core.h>
#include <tbb/info.h>
#include <tbb/version.h>

#include "commands.hpp"
#include "gouge/simd.hpp"

namespace gouge::cli {

int print_info() {
  fmt::print("gouge {}\n", GOUGE_VERSION);
  fmt::print("force kernel: {} (best this processor runs; available:",
             force_kernel_name(best_force_kernel()));
  for (ForceKernel kernel :
       {ForceKernel::scalar, ForceKernel::sse4_2, ForceKernel::avx2, ForceKernel::avx512})
    if (force_kernel_available(kernel)) fmt::print(" {}", force_kernel_name(kernel));
  fmt::print(")\n");
  fmt::print("threads: {} available to TBB {}\n", tbb::info::default_concurrency(),
             TBB_VERSION_STRING);
  return 0;
}

}  // namespace gouge::cli
