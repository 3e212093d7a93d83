// Reading and expanding a sweep file (sweep.hpp).
#include "gouge/jobs/sweep.hpp"

#include <algorithm>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

namespace gouge::jobs {

namespace {

// A TOML value as the config's set_value reads it.
std::string value_text(const toml::node& node, const std::string& where) {
  if (const auto* text = node.as_string()) return text->get();
  if (const auto* integer = node.as_integer()) return fmt::format("{}", integer->get());
  if (const auto* real = node.as_floating_point()) return fmt::format("{}", real->get());
  if (const auto* boolean = node.as_boolean()) return boolean->get() ? "true" : "false";
  throw SweepError(
      fmt::format("{}: a {} value; allowed: a string, number or boolean", where,
                  toml::impl::node_type_friendly_names[static_cast<int>(node.type())]));
}

std::string text_key(const toml::table& table, std::string_view key, const std::string& section,
                     std::string fallback) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return fallback;
  if (const auto* text = node->as_string()) return text->get();
  throw SweepError(fmt::format("{}.{}: allowed: a string", section, key));
}

void refuse_unknown(const toml::table& table, const std::string& section,
                    std::initializer_list<std::string_view> known) {
  for (const auto& [key, node] : table)
    if (std::find(known.begin(), known.end(), key.str()) == known.end())
      throw SweepError(fmt::format("{}.{}: unknown key; allowed: {}", section, key.str(),
                                   fmt::join(known, ", ")));
}

// "breakage.critical_strength=25 MPa" -> "q25MPa"-like pieces of a directory name.
std::string name_piece(const std::string& key, const std::string& value) {
  std::string name = key.substr(key.find('.') + 1) + "=" + value;
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '=' ||
          c == '_'))
      c = c == ' ' ? '_' : '-';
  name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
  return name;
}

}  // namespace

std::vector<std::string> default_strengths() {
  return {"25 MPa", "40 MPa", "60 MPa", "80 MPa", "inf"};
}

Sweep read_sweep(const std::filesystem::path& file) {
  Sweep sweep;
  sweep.file = std::filesystem::absolute(file);
  if (!std::filesystem::is_regular_file(file))
    throw SweepError(fmt::format("{}: no such sweep file", file.string()));
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& error) {
    throw SweepError(fmt::format("{}: not valid TOML: {} (line {})", file.string(),
                                 error.description(), error.source().begin.line));
  }
  for (const auto& [key, node] : root)
    if (key.str() != "sweep" && key.str() != "base" && key.str() != "axes" && key.str() != "slurm")
      throw SweepError(
          fmt::format("{}: unknown table [{}]; allowed: [sweep], [base.*], [axes], "
                      "[slurm]",
                      file.string(), key.str()));

  // [sweep]
  const toml::table empty;
  const toml::table& head = root["sweep"].as_table() ? *root["sweep"].as_table() : empty;
  refuse_unknown(head, "sweep", {"name", "base", "preset"});
  sweep.name = text_key(head, "name", "sweep", file.stem().string());
  const std::string base_file = text_key(head, "base", "sweep", "");
  const std::string preset = text_key(head, "preset", "sweep", "default");
  const std::filesystem::path directory = sweep.file.parent_path();

  // [slurm]
  if (const toml::table* slurm = root["slurm"].as_table()) {
    refuse_unknown(*slurm, "slurm", {"partition", "time", "memory", "cpus_per_task"});
    sweep.slurm.partition = text_key(*slurm, "partition", "slurm", "");
    sweep.slurm.time = text_key(*slurm, "time", "slurm", sweep.slurm.time);
    sweep.slurm.memory = text_key(*slurm, "memory", "slurm", sweep.slurm.memory);
    if (const toml::node* cpus = slurm->get("cpus_per_task")) {
      const auto* integer = cpus->as_integer();
      if (integer == nullptr || integer->get() < 1)
        throw SweepError("slurm.cpus_per_task: allowed: an integer >= 1");
      sweep.slurm.cpus_per_task = integer->get();
    }
  }

  // [axes]
  if (const toml::node* axes_node = root.get("axes")) {
    const toml::table* axes = axes_node->as_table();
    if (axes == nullptr) throw SweepError("axes: allowed: a table of key = [values]");
    for (const auto& [key, node] : *axes) {
      const std::string where = fmt::format("axes.\"{}\"", key.str());
      const toml::array* values = node.as_array();
      if (values == nullptr)
        throw SweepError(
            fmt::format("{}: allowed: an array of values, e.g. [\"25 MPa\", \"inf\"]", where));
      if (values->empty())
        throw SweepError(fmt::format("{} is empty; allowed: at least one value", where));
      Axis axis{std::string(key.str()), {}};
      for (const toml::node& value : *values)
        axis.values.push_back(value_text(value, where));
      sweep.axes.push_back(std::move(axis));
    }
  }
  const bool strength_axis = std::any_of(sweep.axes.begin(), sweep.axes.end(), [](const Axis& a) {
    return a.key == "breakage.critical_strength";
  });
  if (!strength_axis)
    sweep.axes.insert(sweep.axes.begin(), {"breakage.critical_strength", default_strengths()});

  // The base: preset, then the base file, then the inline [base] sections.
  const toml::table* inline_base = nullptr;
  if (const toml::node* node = root.get("base")) {
    inline_base = node->as_table();
    if (inline_base == nullptr) throw SweepError("base: allowed: config sections, [base.run] …");
  }
  config::Config base;
  try {
    std::optional<std::filesystem::path> path;
    if (!base_file.empty()) {
      path = directory / base_file;
      if (!std::filesystem::is_regular_file(*path))
        throw SweepError(
            fmt::format("sweep.base = \"{}\": no such file ({}); allowed: a config "
                        "file, relative to the sweep file",
                        base_file, path->string()));
    }
    base = config::load_config(path, {}, preset);
    if (inline_base != nullptr) {
      // Inline keys go on top of the file: merged key by key into its rendering, whose parse
      // then reports their problems with their names.
      toml::table merged = toml::parse(config::render_config(base));
      for (const auto& [section, node] : *inline_base) {
        const toml::table* keys = node.as_table();
        if (keys == nullptr)
          throw SweepError(fmt::format("base.{}: allowed: a config section ([base.{}])",
                                       section.str(), section.str()));
        if (!merged.contains(section.str())) merged.insert(section.str(), toml::table{});
        for (const auto& [key, value] : *keys)
          merged[section.str()].as_table()->insert_or_assign(key.str(), value);
      }
      std::ostringstream text;
      text << merged;
      base = config::parse_config(text.str(), {}, preset, file.string() + " [base]", directory);
    }
  } catch (const config::ConfigError& error) {
    throw SweepError(fmt::format("the base configuration of {} does not validate: {}",
                                 file.string(), error.what()));
  }
  if (!base.breakage.enabled)
    throw SweepError(fmt::format(
        "breakage.enabled = false in the base configuration of {}: a sweep over "
        "breakage.critical_strength would break nothing; allowed: breakage.enabled = true (set it "
        "in [base.breakage])",
        file.string()));

  // The product of the axes, the last axis fastest.
  std::vector<std::size_t> index(sweep.axes.size(), 0);
  while (true) {
    SweepRun run;
    run.config = base;
    std::vector<std::string> pieces;
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      const Axis& axis = sweep.axes[a];
      const std::string& value = axis.values[index[a]];
      try {
        config::set_value(run.config, axis.key, value);
      } catch (const config::ConfigError& error) {
        throw SweepError(fmt::format("axes.\"{}\" = \"{}\": {}", axis.key, value, error.what()));
      }
      run.values.emplace_back(axis.key, value);
      pieces.push_back(name_piece(axis.key, value));
    }
    try {
      config::validate(run.config);
    } catch (const config::ConfigError& error) {
      throw SweepError(fmt::format("run {} of {} does not validate: {}", sweep.runs.size(),
                                   file.string(), error.what()));
    }
    run.name = fmt::format("{:03d}-{}", sweep.runs.size(), fmt::join(pieces, "-"));
    sweep.runs.push_back(std::move(run));
    std::size_t a = sweep.axes.size();
    while (a > 0 && ++index[a - 1] == sweep.axes[a - 1].values.size())
      index[--a] = 0;
    if (a == 0) break;
  }
  return sweep;
}

}  // namespace gouge::jobs
