#pragma once
// The few operations the contact law needs, written so that the same source
// compiles for one contact (double, bool) and for a SIMD batch of contacts
// (xsimd::batch<double>, xsimd::batch_bool<double>): for batches the
// xsimd overloads are found by argument-dependent lookup.

#include <cmath>

namespace gouge::lane {

inline double select(bool condition, double if_true, double if_false) {
  return condition ? if_true : if_false;
}
inline double sqrt(double value) {
  return std::sqrt(value);
}
inline double abs(double value) {
  return std::fabs(value);
}
inline double max(double a, double b) {
  return a > b ? a : b;
}
inline bool any(bool condition) {
  return condition;
}
inline bool all(bool condition) {
  return condition;
}

}  // namespace gouge::lane
