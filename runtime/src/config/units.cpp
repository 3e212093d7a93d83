#include "config/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <system_error>

#include <fmt/core.h>

namespace gouge::config {

namespace {

constexpr std::array<Unit, 5> length_units{
    {{"m", 0}, {"cm", -2}, {"mm", -3}, {"um", -6}, {"nm", -9}}};
constexpr std::array<Unit, 4> time_units{{{"s", 0}, {"ms", -3}, {"us", -6}, {"ns", -9}}};
constexpr std::array<Unit, 4> stress_units{{{"Pa", 0}, {"kPa", 3}, {"MPa", 6}, {"GPa", 9}}};
constexpr std::array<Unit, 4> velocity_units{
    {{"m/s", 0}, {"cm/s", -2}, {"mm/s", -3}, {"um/s", -6}}};
constexpr std::array<Unit, 2> density_units{{{"kg/m^3", 0}, {"g/cm^3", 3}}};
constexpr std::array<Unit, 4> mass_units{{{"kg", 0}, {"g", -3}, {"mg", -6}, {"ug", -9}}};

constexpr std::array<Dimension, 6> all_dimensions{Dimension::length,  Dimension::time,
                                                  Dimension::stress,  Dimension::velocity,
                                                  Dimension::density, Dimension::mass};

// 10^n for 0 <= n <= 22, every one exact in a double.
double power_of_ten(int n) {
  double result = 1.0;
  for (int i = 0; i < n; ++i)
    result *= 10.0;
  return result;
}

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

// One spelling per unit: no spaces, "µ" (micro sign) and "μ" (Greek mu) as "u", "³" and a bare
// trailing "m3" as "m^3". (Built by appending only: GCC 12 warns falsely about
// std::string::replace and insert at -O3.)
std::string normalise_unit(std::string_view text) {
  std::string unit;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::string_view rest = text.substr(i);
    if (rest.starts_with("\xC2\xB5") || rest.starts_with("\xCE\xBC")) {  // U+00B5, U+03BC
      unit += 'u';
      ++i;
    } else if (rest.starts_with("\xC2\xB3")) {  // U+00B3 superscript three
      unit += "^3";
      ++i;
    } else if (rest == "m3") {
      unit += "m^3";
      break;
    } else if (text[i] != ' ' && text[i] != '\t') {
      unit += text[i];
    }
  }
  return unit;
}

const Unit* lookup(Dimension dimension, std::string_view name) {
  for (const Unit& unit : units_of(dimension))
    if (unit.name == name) return &unit;
  return nullptr;
}

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c + 32) : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

// Reads a number at the start of `text` (an optional sign, then what std::from_chars reads:
// decimal, exponent, inf, nan); returns the rest, or throws.
std::string_view read_number(std::string_view text, double& value) {
  bool negative = false;
  std::string_view digits = text;
  if (!digits.empty() && (digits.front() == '+' || digits.front() == '-')) {
    negative = digits.front() == '-';
    digits.remove_prefix(1);
  }
  if (digits.empty() || digits.front() == '+' || digits.front() == '-')
    throw UnitError("no number");
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) throw UnitError("the number is out of range");
  if (error != std::errc{}) throw UnitError("no number");
  if (negative) value = -value;
  return digits.substr(static_cast<std::size_t>(end - digits.data()));
}

// "1e-08" -> "1e-8", "1e+16" -> "1e16".
std::string tidy_exponent(const std::string& number) {
  const auto e = number.find_first_of("eE");
  if (e == std::string::npos) return number;
  std::string tidy = number.substr(0, e + 1);
  std::size_t at = e + 1;
  if (at < number.size() && (number[at] == '+' || number[at] == '-')) {
    if (number[at] == '-') tidy += '-';
    ++at;
  }
  while (at + 1 < number.size() && number[at] == '0')
    ++at;
  tidy += number.substr(at);
  return tidy;
}

}  // namespace

std::string shortest_number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (std::isnan(value)) return "nan";
  return tidy_exponent(fmt::format("{}", value));
}

std::span<const Unit> units_of(Dimension dimension) {
  switch (dimension) {
    case Dimension::length:
      return length_units;
    case Dimension::time:
      return time_units;
    case Dimension::stress:
      return stress_units;
    case Dimension::velocity:
      return velocity_units;
    case Dimension::density:
      return density_units;
    case Dimension::mass:
      return mass_units;
  }
  return {};
}

std::string_view dimension_name(Dimension dimension) {
  switch (dimension) {
    case Dimension::length:
      return "a length";
    case Dimension::time:
      return "a time";
    case Dimension::stress:
      return "a stress";
    case Dimension::velocity:
      return "a velocity";
    case Dimension::density:
      return "a density";
    case Dimension::mass:
      return "a mass";
  }
  return "a quantity";
}

std::string expected_text(Dimension dimension) {
  std::string text = fmt::format("expected {} (", dimension_name(dimension));
  bool first = true;
  for (const Unit& unit : units_of(dimension)) {
    text += first ? "" : ", ";
    text += unit.name;
    first = false;
  }
  return text + ")";
}

double to_unit(double value_in_si, const Unit& unit) {
  return unit.power_of_ten >= 0 ? value_in_si / power_of_ten(unit.power_of_ten)
                                : value_in_si * power_of_ten(-unit.power_of_ten);
}

double from_unit(double value, const Unit& unit) {
  return unit.power_of_ten >= 0 ? value * power_of_ten(unit.power_of_ten)
                                : value / power_of_ten(-unit.power_of_ten);
}

const Unit& find_unit(Dimension dimension, std::string_view name) {
  if (const Unit* unit = lookup(dimension, normalise_unit(name))) return *unit;
  throw std::invalid_argument(
      fmt::format("'{}' is not a unit of {}", name, dimension_name(dimension)));
}

double parse_quantity(std::string_view text, Dimension dimension, bool allow_infinity) {
  const std::string_view trimmed = trim(text);
  if (trimmed.empty()) throw UnitError("empty; " + expected_text(dimension));
  double value = 0.0;
  std::string_view rest;
  try {
    rest = read_number(trimmed, value);
  } catch (const UnitError& error) {
    throw UnitError(fmt::format("{}; {}", error.what(), expected_text(dimension)));
  }
  if (std::isnan(value)) throw UnitError("nan is not a value; " + expected_text(dimension));
  if (std::isinf(value) && !allow_infinity)
    throw UnitError("must be finite; " + expected_text(dimension));
  const std::string unit_name = normalise_unit(rest);
  if (unit_name.empty()) return value;  // a plain number: SI
  if (const Unit* unit = lookup(dimension, unit_name)) return from_unit(value, *unit);
  for (Dimension other : all_dimensions) {
    if (other != dimension && lookup(other, unit_name)) {
      throw UnitError(fmt::format("{}; '{}' is {}", expected_text(dimension), unit_name,
                                  dimension_name(other)));
    }
  }
  for (const Unit& unit : units_of(dimension)) {
    if (equal_ignoring_case(unit.name, unit_name)) {
      throw UnitError(fmt::format("unknown unit '{}' (did you mean '{}'?); {}", unit_name,
                                  unit.name, expected_text(dimension)));
    }
  }
  throw UnitError(fmt::format("unknown unit '{}'; {}", unit_name, expected_text(dimension)));
}

std::string format_quantity(double value_in_si, Dimension dimension, std::string_view unit_name) {
  const Unit& si = units_of(dimension).front();
  if (!std::isfinite(value_in_si)) return shortest_number(value_in_si);
  const Unit& unit = find_unit(dimension, unit_name);
  const double scaled = to_unit(value_in_si, unit);
  for (int precision = 1; precision <= 17; ++precision) {
    const std::string digits = fmt::format("{:.{}g}", scaled, precision);
    double candidate = 0.0;
    const auto [end, error] =
        std::from_chars(digits.data(), digits.data() + digits.size(), candidate);
    if (error == std::errc{} && from_unit(candidate, unit) == value_in_si)
      return fmt::format("{} {}", shortest_number(candidate), unit.name);
  }
  return fmt::format("{} {}", shortest_number(value_in_si), si.name);
}

std::string describe_quantity(double value_in_si, Dimension dimension, std::string_view unit_name) {
  const Unit& unit = find_unit(dimension, unit_name);
  return fmt::format("{} {}", tidy_exponent(fmt::format("{:.4g}", to_unit(value_in_si, unit))),
                     unit.name);
}

}  // namespace gouge::config
