#pragma once
// Quantities with units in configuration values: "10 MPa", "12 mm/s", "90 um" (also "µm"),
// "2900 kg/m^3", "1e-8 s", or a plain number in SI units.
//
// Every unit is a power of ten of its SI unit, and a value is scaled by multiplying or dividing by
// that exact power of ten, so "90 um" is 90 / 1e6: the same double as the literal 90e-6.

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gouge::config {

// The physical dimension of a configuration value.
enum class Dimension { length, time, stress, velocity, density, mass };

struct Unit {
  std::string_view name;  // as written: "mm/s"
  int power_of_ten;       // size in SI units: mm/s is 10^-3 m/s
};

// The units accepted for a dimension, the SI unit first.
std::span<const Unit> units_of(Dimension dimension);

// "a stress", "a length", ...
std::string_view dimension_name(Dimension dimension);

// "a stress (Pa, kPa, MPa, GPa)": what a value of this dimension may be written as.
std::string expected_text(Dimension dimension);

// Thrown by parse_quantity; the message says what is wrong but not which key (the caller adds it).
class UnitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Parses a number and an optional unit of `dimension` into SI. "inf" (alone or with a unit) is
// accepted only if allow_infinity; "nan" never. Throws UnitError.
double parse_quantity(std::string_view text, Dimension dimension, bool allow_infinity = false);

// Scales an SI value to `unit` and back (both exact powers of ten).
double to_unit(double value_in_si, const Unit& unit);
double from_unit(double value, const Unit& unit);

// The unit of `dimension` named `name`; throws std::invalid_argument if there is none.
const Unit& find_unit(Dimension dimension, std::string_view name);

// "90 um": the shortest text in `unit` that parse_quantity reads back as exactly `value_in_si`;
// when no such text exists, the shortest exact number in the SI unit ("9.000000000000001e-05 m").
// Infinity is written "inf".
std::string format_quantity(double value_in_si, Dimension dimension, std::string_view unit);

// The shortest digits that read back as exactly `value`, the exponent without "+" or leading
// zeros: "0.75", "1e-8", "1.5e16", "inf". Valid as a TOML number once it has a "." or "e".
std::string shortest_number(double value);

// "1.029e-8 s": four significant digits in `unit`, for messages.
std::string describe_quantity(double value_in_si, Dimension dimension, std::string_view unit);

}  // namespace gouge::config
