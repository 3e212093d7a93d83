// The scalar reference pair and wall passes: the same loops, one contact at a time.
#include "pair_pass_impl.hpp"
#include "wall_pass_impl.hpp"

namespace gouge::detail {

EnergyFlow pair_pass_scalar(const PairPassArguments& args, std::size_t begin, std::size_t end) {
  return pair_pass<double>(args, begin, end);
}

EnergyFlow wall_pass_scalar(const PairPassArguments& args, const WallPassWall& wall,
                            std::size_t begin, std::size_t end, std::size_t real_end) {
  return wall_pass<double>(args, wall, begin, end, real_end);
}

}  // namespace gouge::detail
