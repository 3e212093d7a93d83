// The pair pass for avx512; this file is compiled with that instruction set enabled.
#define GOUGE_PAIR_PASS_SIMD 1
#include "pair_pass_impl.hpp"

namespace gouge::detail {

void pair_pass_avx512(const PairPassArguments& args, std::size_t begin, std::size_t end) {
  pair_pass<xsimd::batch<double, xsimd::avx512f>>(args, begin, end);
}

}  // namespace gouge::detail
