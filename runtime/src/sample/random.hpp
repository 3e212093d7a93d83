#pragma once
// Random numbers that are the same bits on every platform. std::mt19937_64 is fully specified by
// the standard, but std::uniform_real_distribution is not (each library maps the integers to
// doubles its own way), so gouge maps them itself.

#include <random>

namespace gouge::sample {

// A double uniform in [0, 1): the top 53 bits of one draw, times 2^-53. Every value is a multiple
// of 2^-53, so the result is exact and never 1.
double uniform_unit(std::mt19937_64& random);

// A double uniform in [low, high] (high itself can come out through rounding): one draw.
double uniform_between(std::mt19937_64& random, double low, double high);

}  // namespace gouge::sample
