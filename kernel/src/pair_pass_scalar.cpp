// The scalar reference pair pass: the same loop, one pair at a time.
#include "pair_pass_impl.hpp"

namespace gouge::detail {

void pair_pass_scalar(const PairPassArguments& args, std::size_t begin, std::size_t end) {
  pair_pass<double>(args, begin, end);
}

}  // namespace gouge::detail
