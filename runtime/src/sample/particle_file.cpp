#include "sample/particle_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>

namespace gouge::sample {

namespace {

// What a column holds. The order is that of the header write_particle_file writes.
enum class Field { id, kind, x, y, z, diameter, vx, vy, vz };
constexpr std::size_t field_count = 9;

struct ColumnName {
  std::string_view name;
  Field field;
};

// Every accepted header name; the first name of a field is its canonical one.
constexpr std::array<ColumnName, 12> column_names = {{
    {"id", Field::id},
    {"kind", Field::kind},
    {"x", Field::x},
    {"y", Field::y},
    {"z", Field::z},
    {"diameter", Field::diameter},
    {"vx", Field::vx},
    {"vy", Field::vy},
    {"vz", Field::vz},
    {"velocity_x", Field::vx},
    {"velocity_y", Field::vy},
    {"velocity_z", Field::vz},
}};

constexpr std::string_view allowed_columns =
    "the columns are x, y, z, diameter (required) and id, kind, vx, vy, vz (optional; "
    "velocity_x, velocity_y, velocity_z are accepted for vx, vy, vz)";

std::string_view canonical_name(Field field) {
  return column_names[static_cast<std::size_t>(field)].name;
}

std::optional<Field> field_named(std::string_view name) {
  for (const ColumnName& column : column_names) {
    if (column.name == name) return column.field;
  }
  return std::nullopt;
}

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (;;) {
    const auto comma = line.find(',');
    fields.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return fields;
    line.remove_prefix(comma + 1);
  }
}

// The file's lines, numbered from 1, without the blank and comment ones.
struct Line {
  std::int64_t number;
  std::string_view text;
};

std::vector<Line> content_lines(std::string_view content) {
  // A UTF-8 byte order mark (spreadsheets write one) is not part of the first column's name.
  if (content.starts_with("\xEF\xBB\xBF")) content.remove_prefix(3);
  std::vector<Line> lines;
  std::int64_t number = 0;
  while (!content.empty()) {
    const auto end = content.find('\n');
    std::string_view text = content.substr(0, end);
    content.remove_prefix(end == std::string_view::npos ? content.size() : end + 1);
    ++number;
    if (text.ends_with('\r')) text.remove_suffix(1);
    const std::string_view trimmed = trim(text);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    lines.push_back({number, text});
  }
  return lines;
}

std::string read_whole_file(const std::filesystem::path& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) {
    throw ParticleFileError(path, 0, "", "no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw ParticleFileError(path, 0, "", "is a directory, not a particle file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParticleFileError(path, 0, "", "cannot be opened for reading (permissions?)");
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw ParticleFileError(path, 0, "", "could not be read");
  return std::move(content).str();
}

// The header: which field each position holds.
struct Header {
  std::int64_t line = 0;
  std::string text;
  std::vector<Field> fields;       // per position in a row
  std::vector<std::string> names;  // per position, as the file spells them
  std::array<std::optional<std::size_t>, field_count> at{};  // per field, its position
};

Header parse_header(const std::filesystem::path& path, const Line& line) {
  Header header;
  header.line = line.number;
  header.text = std::string(trim(line.text));
  std::vector<std::string_view> spelt(field_count);
  const std::vector<std::string_view> names = split_fields(line.text);
  for (std::size_t position = 0; position < names.size(); ++position) {
    const std::string_view name = names[position];
    if (name.empty()) {
      throw ParticleFileError(path, line.number, "",
                              fmt::format("header '{}': column {} has no name (a stray comma?); {}",
                                          header.text, position + 1, allowed_columns));
    }
    const std::optional<Field> field = field_named(name);
    if (!field) {
      throw ParticleFileError(path, line.number, std::string(name),
                              fmt::format("unknown column '{}'; {}", name, allowed_columns));
    }
    const auto index = static_cast<std::size_t>(*field);
    if (header.at[index]) {
      const std::string_view first = spelt[index];
      throw ParticleFileError(
          path, line.number, std::string(name),
          first == name ? fmt::format("column '{}' appears twice (columns {} and {}); name each "
                                      "column once",
                                      name, *header.at[index] + 1, position + 1)
                        : fmt::format("column '{}' (column {}) is the same as '{}' (column {}); "
                                      "name each column once",
                                      name, position + 1, first, *header.at[index] + 1));
    }
    header.at[index] = position;
    spelt[index] = name;
    header.fields.push_back(*field);
    header.names.emplace_back(name);
  }
  for (const Field required : {Field::x, Field::y, Field::z, Field::diameter}) {
    if (!header.at[static_cast<std::size_t>(required)]) {
      const std::string_view name = canonical_name(required);
      throw ParticleFileError(path, line.number, std::string(name),
                              fmt::format("the header '{}' has no column '{}'; {}", header.text,
                                          name, allowed_columns));
    }
  }
  const std::array<Field, 3> velocity = {Field::vx, Field::vy, Field::vz};
  for (const Field given : velocity) {
    if (!header.at[static_cast<std::size_t>(given)]) continue;
    for (const Field other : velocity) {
      if (header.at[static_cast<std::size_t>(other)]) continue;
      throw ParticleFileError(
          path, line.number, std::string(canonical_name(other)),
          fmt::format("the header '{}' has '{}' but no '{}': velocity columns come all three "
                      "(vx, vy, vz) or none",
                      header.text, spelt[static_cast<std::size_t>(given)], canonical_name(other)));
    }
  }
  return header;
}

// Reads one row's fields, naming the file, line and column in every error.
class RowReader {
 public:
  RowReader(const std::filesystem::path& path, std::int64_t line) : path_(path), line_(line) {}

  double number(std::string_view text, std::string_view column, std::string_view unit) const {
    std::string_view digits = text;
    // from_chars takes no '+', which some writers put in front of positive numbers.
    if (digits.starts_with('+') && !digits.starts_with("+-") && !digits.starts_with("++")) {
      digits.remove_prefix(1);
    }
    double value = 0.0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (digits.empty() || error == std::errc::invalid_argument ||
        end != digits.data() + digits.size()) {
      fail(column, fmt::format("'{}' is not a number; write a decimal number in {} such as "
                               "1.5e-4 (no units, no thousands separators)",
                               text, unit));
    }
    if (error == std::errc::result_out_of_range) {
      fail(column,
           fmt::format("'{}' is out of the range of a double (about 1e-308 to 1e308)", text));
    }
    if (!std::isfinite(value)) {
      fail(column,
           fmt::format("'{}' is not a finite number; write a decimal number in {}", text, unit));
    }
    return value;
  }

  std::int64_t id(std::string_view text) const {
    std::int64_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || error == std::errc::invalid_argument || end != text.data() + text.size()) {
      fail("id", fmt::format("'{}' is not an id; ids are whole numbers >= 0", text));
    }
    if (error == std::errc::result_out_of_range) {
      fail("id", fmt::format("'{}' is too large for an id (at most 9223372036854775807)", text));
    }
    if (value < 0) fail("id", fmt::format("'{}' is negative; ids are whole numbers >= 0", text));
    return value;
  }

  [[noreturn]] void fail(std::string_view column, const std::string& problem) const {
    throw ParticleFileError(path_, line_, std::string(column), problem);
  }

 private:
  const std::filesystem::path& path_;
  std::int64_t line_;
};

std::string header_list(const Header& header) {
  std::string list;
  for (const std::string& name : header.names) {
    if (!list.empty()) list += ',';
    list += name;
  }
  return list;
}

Grain parse_row(const std::filesystem::path& path, const Header& header, const Line& line) {
  const RowReader reader(path, line.number);
  const std::vector<std::string_view> fields = split_fields(line.text);
  if (fields.size() != header.fields.size()) {
    if (fields.size() < header.fields.size()) {
      const std::string_view missing = header.names[fields.size()];
      reader.fail(missing,
                  fmt::format("{} fields, but the header (line {}) names {} columns ({}); column "
                              "'{}' and any after it are missing",
                              fields.size(), header.line, header.fields.size(), header_list(header),
                              missing));
    }
    reader.fail("",
                fmt::format("{} fields, but the header (line {}) names {} columns ({}); the "
                            "extra field {} is '{}'",
                            fields.size(), header.line, header.fields.size(), header_list(header),
                            header.fields.size() + 1, fields[header.fields.size()]));
  }
  Grain grain;
  for (std::size_t position = 0; position < fields.size(); ++position) {
    const Field field = header.fields[position];
    const std::string_view column = header.names[position];
    const std::string_view text = fields[position];
    switch (field) {
      case Field::id:
        grain.id = reader.id(text);
        break;
      case Field::kind:
        if (text.empty()) {
          reader.fail(column,
                      "empty kind; write a name such as grain, bottom_plate, top_plate "
                      "or fragment");
        }
        grain.kind = std::string(text);
        break;
      case Field::x:
        grain.position.x() = reader.number(text, column, "m");
        break;
      case Field::y:
        grain.position.y() = reader.number(text, column, "m");
        break;
      case Field::z:
        grain.position.z() = reader.number(text, column, "m");
        break;
      case Field::diameter:
        grain.diameter = reader.number(text, column, "m");
        if (!(grain.diameter > 0.0)) {
          reader.fail(column,
                      fmt::format("diameter '{}' is not > 0; diameters are positive, in m", text));
        }
        break;
      case Field::vx:
        grain.velocity.x() = reader.number(text, column, "m/s");
        break;
      case Field::vy:
        grain.velocity.y() = reader.number(text, column, "m/s");
        break;
      case Field::vz:
        grain.velocity.z() = reader.number(text, column, "m/s");
        break;
    }
  }
  return grain;
}

[[noreturn]] void invalid_grain(std::size_t index, const std::string& problem) {
  throw std::invalid_argument(fmt::format("particle file: grain {} (0-based): {}", index, problem));
}

bool is_positive_zero(double value) {
  return value == 0.0 && !std::signbit(value);
}

}  // namespace

ParticleFileError::ParticleFileError(const std::filesystem::path& path, std::int64_t line,
                                     const std::string& column, const std::string& problem)
    : std::runtime_error(path.string() + (line > 0 ? fmt::format(", line {}", line) : "") +
                         (column.empty() ? "" : ", column '" + column + "'") + ": " + problem),
      path_(path),
      line_(line),
      column_(column),
      problem_(problem) {}

std::vector<Grain> read_particle_file(const std::filesystem::path& path) {
  const std::string content = read_whole_file(path);
  const std::vector<Line> lines = content_lines(content);
  if (lines.empty()) {
    throw ParticleFileError(path, 0, "",
                            "empty file: no header line (only blank lines and '#' comments); the "
                            "first line names the columns, e.g. id,kind,x,y,z,diameter");
  }
  const Header header = parse_header(path, lines.front());
  if (lines.size() == 1) {
    throw ParticleFileError(path, header.line, "",
                            "the header is the last line: the file holds no particle");
  }
  std::vector<Grain> grains;
  grains.reserve(lines.size() - 1);
  std::unordered_map<std::int64_t, std::int64_t> line_of_id;
  const bool has_id = header.at[static_cast<std::size_t>(Field::id)].has_value();
  for (std::size_t row = 1; row < lines.size(); ++row) {
    Grain grain = parse_row(path, header, lines[row]);
    if (has_id) {
      const auto [where, inserted] = line_of_id.emplace(grain.id, lines[row].number);
      if (!inserted) {
        throw ParticleFileError(path, lines[row].number, "id",
                                fmt::format("id {} is already used on line {}; ids must be unique",
                                            grain.id, where->second));
      }
    }
    grains.push_back(std::move(grain));
  }
  return grains;
}

void write_particle_file(const std::filesystem::path& path, std::span<const Grain> grains) {
  bool any_id = false;
  bool any_velocity = false;
  for (const Grain& grain : grains) {
    any_id = any_id || grain.id != -1;
    for (const double component : grain.velocity) {
      any_velocity = any_velocity || !is_positive_zero(component);
    }
  }
  // Refuse what read_particle_file would reject, so a written file always reads back.
  std::unordered_set<std::int64_t> ids;
  for (std::size_t index = 0; index < grains.size(); ++index) {
    const Grain& grain = grains[index];
    if (any_id) {
      if (grain.id < 0) {
        invalid_grain(index,
                      fmt::format("id {}: ids must be >= 0 (or -1 for every grain)", grain.id));
      }
      if (!ids.insert(grain.id).second) {
        invalid_grain(index, fmt::format("id {} is used twice", grain.id));
      }
    }
    const std::string_view kind = grain.kind;
    if (kind.empty() || kind.find_first_of(",#\r\n") != std::string_view::npos ||
        trim(kind) != kind) {
      invalid_grain(index, fmt::format("kind '{}': must be non-empty, without commas, '#' or line "
                                       "breaks, and without spaces at either end",
                                       kind));
    }
    if (!grain.position.allFinite() || !grain.velocity.allFinite() ||
        !std::isfinite(grain.diameter)) {
      invalid_grain(index, "position, velocity and diameter must be finite");
    }
    if (!(grain.diameter > 0.0)) {
      invalid_grain(index, fmt::format("diameter {} m: must be > 0", grain.diameter));
    }
  }

  std::string text;
  auto out = std::back_inserter(text);
  fmt::format_to(out, "{}kind,x,y,z,diameter{}\n", any_id ? "id," : "",
                 any_velocity ? ",vx,vy,vz" : "");
  for (const Grain& grain : grains) {
    if (any_id) fmt::format_to(out, "{},", grain.id);
    // %.17g: 17 significant digits identify every double, so the file reads back bit for bit.
    fmt::format_to(out, "{},{:.17g},{:.17g},{:.17g},{:.17g}", grain.kind, grain.position.x(),
                   grain.position.y(), grain.position.z(), grain.diameter);
    if (any_velocity) {
      fmt::format_to(out, ",{:.17g},{:.17g},{:.17g}", grain.velocity.x(), grain.velocity.y(),
                     grain.velocity.z());
    }
    text += '\n';
  }

  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) {
    throw ParticleFileError(path, 0, "",
                            "cannot be opened for writing (does the directory exist? "
                            "permissions?)");
  }
  file.write(text.data(), static_cast<std::streamsize>(text.size()));
  file.close();
  if (!file) throw ParticleFileError(path, 0, "", "could not be written (disk full?)");
}

}  // namespace gouge::sample
