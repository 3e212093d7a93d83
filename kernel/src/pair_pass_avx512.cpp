// The pair and wall passes for avx512; this file is compiled with that instruction set enabled.
#define GOUGE_PAIR_PASS_SIMD 1
#include "pair_pass_impl.hpp"
#include "wall_pass_impl.hpp"

namespace gouge::detail {

EnergyFlow pair_pass_avx512(const PairPassArguments& args, std::size_t begin, std::size_t end) {
  return pair_pass<xsimd::batch<double, xsimd::avx512f>>(args, begin, end);
}

EnergyFlow wall_pass_avx512(const PairPassArguments& args, const WallPassWall& wall,
                            std::size_t begin, std::size_t end, std::size_t real_end) {
  return wall_pass<xsimd::batch<double, xsimd::avx512f>>(args, wall, begin, end, real_end);
}

}  // namespace gouge::detail
