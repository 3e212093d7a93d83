#include "sample/random.hpp"

namespace gouge::sample {

double uniform_unit(std::mt19937_64& random) {
  // 64 - 11 = 53 bits: exactly the significand of a double.
  return static_cast<double>(random() >> 11) * 0x1.0p-53;
}

double uniform_between(std::mt19937_64& random, double low, double high) {
  return low + (high - low) * uniform_unit(random);
}

}  // namespace gouge::sample
