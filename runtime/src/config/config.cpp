// Loading (preset, TOML file, --set overrides), presets and rendering of the configuration. What
// the keys are comes from the table in schema.cpp.

#include "config/config.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/core.h>
#include <toml++/toml.h>

#include "config/schema.hpp"
#include "config/units.hpp"

namespace gouge::config {

namespace {

std::string join(const std::vector<std::string>& messages) {
  std::string text;
  for (const std::string& message : messages) {
    if (!text.empty()) text += '\n';
    text += message;
  }
  return text;
}

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

// A TOML basic string.
std::string quote(std::string_view text) {
  std::string quoted = "\"";
  for (char c : text) {
    switch (c) {
      case '"':
        quoted += "\\\"";
        break;
      case '\\':
        quoted += "\\\\";
        break;
      case '\n':
        quoted += "\\n";
        break;
      case '\t':
        quoted += "\\t";
        break;
      case '\r':
        quoted += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
          quoted += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
          quoted += c;
    }
  }
  return quoted + "\"";
}

// A TOML float: the shortest exact digits, with a decimal point if they would read as an integer.
std::string float_text(double value) {
  std::string text = shortest_number(value);
  if (text.find_first_of(".eEin") == std::string::npos) text += ".0";
  return text;
}

// A value as it appears in a message: strings quoted, numbers as written.
std::string shown(const toml::node& node) {
  if (const auto* string = node.as_string()) return "'" + string->get() + "'";
  if (const auto* whole = node.as_integer()) return fmt::format("{}", whole->get());
  if (const auto* real = node.as_floating_point()) return float_text(real->get());
  if (const auto* flag = node.as_boolean()) return flag->get() ? "true" : "false";
  if (node.is_table()) return "a table";
  if (node.is_array()) return "an array";
  return "a date or time";
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    default:
      return "a date or time";
  }
}

// Stores `node` into the key's field; returns what is wrong with it, or an empty string.
std::string assign(const Key& key, const toml::node& node, Config& config,
                   const std::filesystem::path& base_directory) {
  switch (key.kind) {
    case Kind::quantity: {
      double value = 0.0;
      if (const auto* string = node.as_string()) {
        try {
          value = parse_quantity(string->get(), key.dimension, key.allow_infinity);
        } catch (const UnitError& error) {
          return error.what();
        }
      } else if (const auto* whole = node.as_integer()) {
        value = static_cast<double>(whole->get());
      } else if (const auto* real = node.as_floating_point()) {
        value = real->get();
        if (std::isnan(value)) return "nan is not a value; " + expected_text(key.dimension);
        if (std::isinf(value) && !key.allow_infinity)
          return "must be finite; " + expected_text(key.dimension);
      } else {
        return fmt::format("{} or a plain number in {}, not {}", expected_text(key.dimension),
                           units_of(key.dimension).front().name, type_name(node));
      }
      key.real(config) = value;
      return {};
    }
    case Kind::number: {
      if (const auto* whole = node.as_integer()) {
        key.real(config) = static_cast<double>(whole->get());
        return {};
      }
      if (const auto* real = node.as_floating_point()) {
        if (std::isnan(real->get())) return "nan is not a value; expected a number";
        key.real(config) = real->get();
        return {};
      }
      return fmt::format("expected a number, not {}", type_name(node));
    }
    case Kind::integer: {
      if (const auto* whole = node.as_integer()) {
        key.integer(config) = whole->get();
        return {};
      }
      if (const auto* real = node.as_floating_point()) {
        const double value = real->get();
        // 9.2e18 is below 2^63, so the cast cannot overflow.
        if (std::isfinite(value) && value == std::trunc(value) && std::abs(value) < 9.2e18) {
          key.integer(config) = static_cast<std::int64_t>(value);
          return {};
        }
        return "expected an integer";
      }
      return fmt::format("expected an integer, not {}", type_name(node));
    }
    case Kind::boolean: {
      if (const auto* flag = node.as_boolean()) {
        key.boolean(config) = flag->get();
        return {};
      }
      return fmt::format("expected true or false, not {}", type_name(node));
    }
    case Kind::text:
    case Kind::choice: {
      const auto* string = node.as_string();
      if (string == nullptr) return fmt::format("expected a string, not {}", type_name(node));
      std::string value = string->get();
      if (key.is_path && !value.empty() && !base_directory.empty() &&
          std::filesystem::path(value).is_relative())
        value = (base_directory / value).lexically_normal().string();
      key.text(config) = std::move(value);
      return {};
    }
  }
  return "unhandled kind of key";
}

std::string unknown_key_message(std::string_view dotted_name) {
  const std::string nearest = nearest_key(dotted_name);
  if (!nearest.empty())
    return fmt::format("unknown key {}; did you mean {}?", dotted_name, nearest);
  const auto dot = dotted_name.find('.');
  const std::string_view section =
      dot == std::string_view::npos ? std::string_view{} : dotted_name.substr(0, dot);
  std::string known;
  for (const Key& key : schema()) {
    if (key.section != section) continue;
    known += known.empty() ? "" : ", ";
    known += key.name;
  }
  if (known.empty()) return fmt::format("unknown key {}", dotted_name);
  return fmt::format("unknown key {}; the keys of [{}] are: {}", dotted_name, section, known);
}

std::string location(std::string_view source_name, const toml::source_region& region) {
  if (region.begin.line == 0) return fmt::format("{}: ", source_name);
  return fmt::format("{}:{}: ", source_name, region.begin.line);
}

// Stores every key of `root`; a message per problem, in the order of the file's lines (a
// toml::table iterates in key order).
void apply_table(Config& config, const toml::table& root, std::string_view source_name,
                 const std::filesystem::path& base_directory, std::vector<std::string>& messages) {
  std::vector<std::pair<std::uint32_t, std::string>> problems;
  const auto report = [&](const toml::node& node, const std::string& message) {
    problems.emplace_back(node.source().begin.line, location(source_name, node.source()) + message);
  };
  for (auto&& [section_key, section_node] : root) {
    const std::string_view section = section_key.str();
    const auto* table = section_node.as_table();
    const bool known_section = std::any_of(sections().begin(), sections().end(),
                                           [&](const Section& s) { return s.name == section; });
    if (table == nullptr) {
      const std::string nearest = nearest_key(section);
      if (known_section) {
        report(section_node, fmt::format("{} = {}: [{}] must be a table of keys", section,
                                         shown(section_node), section));
      } else if (nearest.empty()) {
        report(section_node, fmt::format("unknown key {} outside any section", section));
      } else {
        report(section_node, fmt::format("unknown key {} outside any section; did you mean {}?",
                                         section, nearest));
      }
      continue;
    }
    if (!known_section) {
      const std::string nearest = nearest_section(section);
      std::string known;
      for (const Section& s : sections())
        known += fmt::format("{}[{}]", known.empty() ? "" : ", ", s.name);
      report(section_node,
             nearest.empty()
                 ? fmt::format("unknown section [{}]; the sections are {}", section, known)
                 : fmt::format("unknown section [{}]; did you mean [{}]?", section, nearest));
      continue;
    }
    for (auto&& [name_key, node] : *table) {
      const std::string dotted = fmt::format("{}.{}", section, name_key.str());
      const Key* key = find_key(section, name_key.str());
      if (key == nullptr) {
        report(node, unknown_key_message(dotted));
        continue;
      }
      const std::string problem = assign(*key, node, config, base_directory);
      if (!problem.empty()) report(node, fmt::format("{} = {}: {}", dotted, shown(node), problem));
    }
  }
  std::stable_sort(problems.begin(), problems.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& problem : problems)
    messages.push_back(std::move(problem.second));
}

// set_value with `prefix` before every message ("--set ").
void set_value_with(Config& config, std::string_view dotted_name, std::string_view value,
                    std::string_view prefix) {
  const Key* key = find_key(trim(dotted_name));
  if (key == nullptr)
    throw ConfigError(fmt::format("{}{}", prefix, unknown_key_message(trim(dotted_name))));
  const std::string raw(trim(value));
  // The value as TOML would read it; text that is no TOML value (10 MPa, out/run1) is a string,
  // and so is anything given for a string key that is not a TOML string (a directory named 2024).
  std::optional<toml::table> parsed;
  try {
    parsed = toml::parse("value = " + raw + "\n");
  } catch (const toml::parse_error&) {
    parsed.reset();
  }
  const toml::node* node = nullptr;
  if (parsed && parsed->size() == 1) node = parsed->get("value");
  const bool string_key = key->kind == Kind::text || key->kind == Kind::choice;
  const toml::value<std::string> as_string(raw);
  if (node == nullptr || (string_key && !node->is_string())) node = &as_string;
  const std::string problem = assign(*key, *node, config, {});
  if (!problem.empty())
    throw ConfigError(
        fmt::format("{}{} = {}: {}", prefix, key->full_name(), shown(*node), problem));
}

Config build_preset(bool paper) {
  Config config;
  for (const Key& key : schema()) {
    try {
      set_value(config, key.full_name(), paper ? key.paper_value : key.default_value);
    } catch (const ConfigError& error) {
      throw std::logic_error(
          fmt::format("preset {}: {}", paper ? "paper" : "default", error.what()));
    }
  }
  return config;
}

constexpr std::array<std::string_view, 2> preset_list{"default", "paper"};

// Greedy word wrap into "# " comment lines of at most 100 columns.
void write_comment(std::string& out, std::string_view text) {
  constexpr std::size_t width = 100;
  std::size_t column = 0;  // characters on the current line
  std::size_t at = 0;
  while (at < text.size()) {
    const auto space = text.find(' ', at);
    const std::string_view word =
        text.substr(at, space == std::string_view::npos ? std::string_view::npos : space - at);
    if (column > 0 && column + 1 + word.size() > width) {
      out += '\n';
      column = 0;
    }
    if (column == 0) {
      out += '#';
      column = 1;
    }
    out += ' ';
    out += word;
    column += 1 + word.size();
    if (space == std::string_view::npos) break;
    at = space + 1;
  }
  if (column == 0) out += '#';
  out += '\n';
}

std::string facts(const Key& key) {
  switch (key.kind) {
    case Kind::quantity: {
      std::string units;
      for (const Unit& unit : units_of(key.dimension))
        units += fmt::format("{}{}", units.empty() ? "" : ", ", unit.name);
      return fmt::format("Unit: {} ({}: {}; a plain number is in {}). Allowed: {}{}.", key.unit,
                         dimension_name(key.dimension), units, units_of(key.dimension).front().name,
                         key.range.describe(), key.allow_infinity ? ", or inf" : "");
    }
    case Kind::number:
      return fmt::format("A number. Allowed: {}.", key.range.describe());
    case Kind::integer:
      return fmt::format("An integer. Allowed: {}.", key.range.describe());
    case Kind::boolean:
      return "true or false.";
    case Kind::text:
      return key.allow_empty ? "A string; may be empty." : "A string, not empty.";
    case Kind::choice: {
      std::string list;
      for (std::string_view option : key.choices)
        list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", option);
      return fmt::format("One of {}.", list);
    }
  }
  return {};
}

}  // namespace

ConfigError::ConfigError(std::string message)
    : std::runtime_error(message), messages_{std::move(message)} {}

ConfigError::ConfigError(std::vector<std::string> messages)
    : std::runtime_error(join(messages)), messages_(std::move(messages)) {}

std::span<const std::string_view> preset_names() {
  return preset_list;
}

Config default_config() {
  static const Config config = build_preset(false);
  return config;
}

Config paper_config() {
  static const Config config = build_preset(true);
  return config;
}

Config preset_config(std::string_view name) {
  if (name == "default") return default_config();
  if (name == "paper") return paper_config();
  throw ConfigError(fmt::format("unknown preset '{}'; the presets are default and paper", name));
}

void set_value(Config& config, std::string_view key, std::string_view value) {
  set_value_with(config, key, value, "");
}

void apply_override(Config& config, std::string_view assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string_view::npos || trim(assignment.substr(0, equals)).empty())
    throw ConfigError(fmt::format("--set '{}': expected section.key=value", assignment));
  set_value_with(config, assignment.substr(0, equals), assignment.substr(equals + 1), "--set ");
}

Config parse_config(std::string_view toml, const std::vector<std::string>& overrides,
                    std::string_view preset, std::string_view source_name,
                    const std::filesystem::path& base_directory) {
  Config config = preset_config(preset);
  std::vector<std::string> problems;
  try {
    const toml::table root = toml::parse(toml, source_name);
    apply_table(config, root, source_name, base_directory, problems);
  } catch (const toml::parse_error& error) {
    problems.push_back(fmt::format("{}:{}:{}: TOML syntax error: {}", source_name,
                                   error.source().begin.line, error.source().begin.column,
                                   error.description()));
  }
  for (const std::string& assignment : overrides) {
    try {
      apply_override(config, assignment);
    } catch (const ConfigError& error) {
      problems.insert(problems.end(), error.messages().begin(), error.messages().end());
    }
  }
  if (!problems.empty()) throw ConfigError(std::move(problems));
  validate(config);
  return config;
}

Config load_config(const std::optional<std::filesystem::path>& file,
                   const std::vector<std::string>& overrides, std::string_view preset) {
  if (!file) return parse_config("", overrides, preset, "--set");
  std::error_code error;
  if (std::filesystem::is_directory(*file, error))
    throw ConfigError(fmt::format("configuration file '{}' is a directory", file->string()));
  std::ifstream in(*file, std::ios::binary);
  if (!in) {
    throw ConfigError(fmt::format("cannot read the configuration file '{}': {}", file->string(),
                                  std::strerror(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), overrides, preset, file->string(), file->parent_path());
}

std::string value_text(const Config& config, std::string_view dotted_name) {
  const Key& k = key(dotted_name);
  switch (k.kind) {
    case Kind::quantity: {
      const double value = k.real(config);
      if (std::isinf(value)) return float_text(value);
      return quote(format_quantity(value, k.dimension, k.unit));
    }
    case Kind::number:
      return float_text(k.real(config));
    case Kind::integer:
      return fmt::format("{}", k.integer(config));
    case Kind::boolean:
      return k.boolean(config) ? "true" : "false";
    case Kind::text:
    case Kind::choice:
      return quote(k.text(config));
  }
  return {};
}

std::string render_config(const Config& config) {
  std::string out;
  write_comment(out,
                "gouge configuration: every key, with its meaning, unit and allowed range. A value "
                "with a dimension is a number and a unit in a string (\"10 MPa\", \"12 mm/s\", "
                "\"90 um\", \"1e-8 s\") or a plain number in SI units. Keys left out keep the "
                "preset's value; single keys can be changed with --set section.key=value.");
  for (const Section& section : sections()) {
    out += '\n';
    write_comment(out, section.meaning);
    out += fmt::format("[{}]\n", section.name);
    for (const Key& key : schema()) {
      if (key.section != section.name) continue;
      out += '\n';
      write_comment(out, key.meaning);
      write_comment(out, facts(key));
      out += fmt::format("{} = {}\n", key.name, value_text(config, key.full_name()));
    }
  }
  return out;
}

}  // namespace gouge::config
