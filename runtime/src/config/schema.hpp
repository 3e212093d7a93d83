#pragma once
// The table of every configuration key (schema.cpp): where it lives in Config, its type, unit,
// allowed range, meaning and its value in each preset. Loading, validation, presets and
// `gouge config` all read this one table.

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "config/config.hpp"
#include "config/units.hpp"

namespace gouge::config {

enum class Kind {
  quantity,  // a double with a dimension: "10 MPa" or a plain number in SI
  number,    // a dimensionless double
  integer,   // std::int64_t
  boolean,
  text,    // any string
  choice,  // one string of a list
};

// An interval; infinite bounds are no bounds.
struct Range {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false, upper_open = false;

  bool contains(double value) const;
  std::string describe() const;  // "> 0", ">= 1", "in [0, 0.5)"
};

using RealField = double& (*)(Config&);
using IntegerField = std::int64_t& (*)(Config&);
using BooleanField = bool& (*)(Config&);
using TextField = std::string& (*)(Config&);
using Field = std::variant<RealField, IntegerField, BooleanField, TextField>;

struct Key {
  std::string_view section, name;
  Field field;
  Kind kind = Kind::number;
  Dimension dimension = Dimension::length;    // quantity
  std::string_view unit;                      // quantity: the unit `gouge config` writes
  Range range;                                // quantity, number, integer
  bool allow_infinity = false;                // quantity: "inf" is a value
  std::span<const std::string_view> choices;  // choice
  bool allow_empty = false;                   // text
  bool is_path = false;  // text: relative paths in a file are relative to the file's directory
  std::string_view default_value, paper_value;  // the presets, written as on the command line
  std::string_view meaning;

  std::string full_name() const { return std::string(section) + "." + std::string(name); }
  double& real(Config& c) const { return std::get<RealField>(field)(c); }
  std::int64_t& integer(Config& c) const { return std::get<IntegerField>(field)(c); }
  bool& boolean(Config& c) const { return std::get<BooleanField>(field)(c); }
  std::string& text(Config& c) const { return std::get<TextField>(field)(c); }
  double real(const Config& c) const { return real(const_cast<Config&>(c)); }
  std::int64_t integer(const Config& c) const { return integer(const_cast<Config&>(c)); }
  bool boolean(const Config& c) const { return boolean(const_cast<Config&>(c)); }
  const std::string& text(const Config& c) const { return text(const_cast<Config&>(c)); }
};

struct Section {
  std::string_view name, meaning;
};

// Sections and keys in the order `gouge config` writes them.
std::span<const Section> sections();
std::span<const Key> schema();

const Key* find_key(std::string_view section, std::string_view name);
const Key* find_key(std::string_view dotted_name);  // "sample.grains"
const Key& key(std::string_view dotted_name);       // throws std::logic_error if there is none

// The known "section.key" nearest to `dotted_name` (edit distance), or empty when none is close.
std::string nearest_key(std::string_view dotted_name);
// The known section nearest to `section`, or empty when none is close.
std::string nearest_section(std::string_view section);

std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace gouge::config
