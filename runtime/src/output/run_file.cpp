#include "output/run_file.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "output/hdf5_support.hpp"
#include "output/output_error.hpp"
#include "output/xdmf.hpp"

namespace gouge::output {

namespace fs = std::filesystem;
using detail::Handle;
using detail::Layout;

std::vector<std::string> default_series_columns() {
  return {"time",
          "shear_displacement",
          "friction",
          "thickness",
          "normal_stress",
          "kinetic_energy",
          "elastic_energy",
          "coordination",
          "mean_normal_force",
          "mean_tangential_force",
          "grains",
          "broken",
          "breaks_given_up",
          "breaks_unconverged",
          "breaks_waiting",
          "time_step",
          "plate_work",
          "normal_damping_dissipation",
          "tangential_damping_dissipation",
          "friction_dissipation",
          "breakage_dissipation",
          "step",
          "phase"};
}

namespace {

// Snapshot arrays are chunked so that one chunk of a 3-vector (393 kB) fits
// HDF5's default 1 MB chunk cache: writing a vector component by component
// then compresses each chunk once.
constexpr hsize_t snapshot_chunk_rows = 16384;

// The event datasets, one per field of BreakageEvent.
enum EventField : size_t {
  event_time,
  event_step,
  event_parent_id,
  event_parent_diameter,
  event_q,
  event_strength,
  event_fragment_ids,
  event_position,
  event_field_count
};
struct EventColumn {
  const char* name;
  hsize_t width;  // values per event; 0 makes a 1-D dataset
  bool integer;   // int64, else float64
};
constexpr EventColumn event_columns[event_field_count] = {
    {"time", 0, false},        {"step", 0, true},
    {"parent_id", 0, true},    {"parent_diameter", 0, false},
    {"q", 0, false},           {"strength", 0, false},
    {"fragment_ids", 4, true}, {"position", 3, false}};
constexpr size_t event_column_count = event_field_count;

// Appends an event's values of a float64 field.
void append_values(size_t field, const BreakageEvent& event, std::vector<double>& out) {
  switch (field) {
    case event_time:
      out.push_back(event.time);
      break;
    case event_parent_diameter:
      out.push_back(event.parent_diameter);
      break;
    case event_q:
      out.push_back(event.q);
      break;
    case event_strength:
      out.push_back(event.strength);
      break;
    case event_position:
      out.insert(out.end(), event.position.begin(), event.position.end());
      break;
    default:
      break;
  }
}
void append_values(size_t field, const BreakageEvent& event, std::vector<std::int64_t>& out) {
  switch (field) {
    case event_step:
      out.push_back(event.step);
      break;
    case event_parent_id:
      out.push_back(event.parent_id);
      break;
    case event_fragment_ids:
      out.insert(out.end(), event.fragment_ids.begin(), event.fragment_ids.end());
      break;
    default:
      break;
  }
}
// Sets an event's field from its values as read.
void take_values(size_t field, const double* values, BreakageEvent& event) {
  switch (field) {
    case event_time:
      event.time = values[0];
      break;
    case event_parent_diameter:
      event.parent_diameter = values[0];
      break;
    case event_q:
      event.q = values[0];
      break;
    case event_strength:
      event.strength = values[0];
      break;
    case event_position:
      std::copy_n(values, 3, event.position.begin());
      break;
    default:
      break;
  }
}
void take_values(size_t field, const std::int64_t* values, BreakageEvent& event) {
  switch (field) {
    case event_step:
      event.step = values[0];
      break;
    case event_parent_id:
      event.parent_id = values[0];
      break;
    case event_fragment_ids:
      std::copy_n(values, 4, event.fragment_ids.begin());
      break;
    default:
      break;
  }
}

// Writes one event field of `events` from row `first` on.
template <class T>
void write_event_field(hid_t dataset, size_t field, hsize_t first,
                       const std::vector<BreakageEvent>& events, const fs::path& file) {
  std::vector<T> values;
  for (const BreakageEvent& event : events)
    append_values(field, event, values);
  detail::write_rows<T>(dataset, first, events.size(), values.data(), file);
}

// Fills one field of `events` (already sized) from its dataset.
template <class T>
void read_event_field(hid_t dataset, size_t field, std::vector<BreakageEvent>& events,
                      const fs::path& file) {
  const std::vector<T> values = detail::read_dataset<T>(
      dataset, "/events/breakage/" + std::string(event_columns[field].name), file);
  const size_t width = std::max<size_t>(event_columns[field].width, 1);
  for (size_t k = 0; k < events.size(); ++k)
    take_values(field, &values[width * k], events[k]);
}

std::string snapshot_group_name(int index) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%06d", index);
  return buffer;
}

void validate_columns(const fs::path& file, const std::vector<std::string>& columns) {
  if (columns.empty()) throw OutputError(file, "a run needs at least one series column");
  for (size_t k = 0; k < columns.size(); ++k) {
    const std::string& name = columns[k];
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos) {
      throw OutputError(file, "'" + name + "' is not a valid series column name");
    }
    if (std::find(columns.begin(), columns.begin() + static_cast<std::ptrdiff_t>(k), name) !=
        columns.begin() + static_cast<std::ptrdiff_t>(k)) {
      throw OutputError(file, "series column '" + name + "' is listed twice");
    }
  }
}

hsize_t chunk_rows_of(hid_t dataset) {
  const hid_t properties = H5Dget_create_plist(dataset);
  if (properties < 0) return 0;
  hsize_t chunk[2] = {0, 0};
  const int rank = H5Pget_chunk(properties, 2, chunk);
  H5Pclose(properties);
  if (rank < 0) detail::take_error_detail();
  return rank > 0 ? chunk[0] : 0;
}

// A per-particle 3-vector after checking its sizes.
struct CheckedVector {
  bool present = false;
  std::span<const double> interleaved;
  std::span<const double> components[3];
};

CheckedVector check_vector(const fs::path& file, const VectorField& field, size_t particles,
                           const char* name, bool required) {
  CheckedVector result;
  const bool has_components = !field.x.empty() || !field.y.empty() || !field.z.empty();
  if (!field.interleaved.empty() && has_components) {
    throw OutputError(
        file, std::string("snapshot: '") + name + "' is given both interleaved and as components");
  }
  if (!field.interleaved.empty()) {
    if (field.interleaved.size() != 3 * particles) {
      throw OutputError(file, std::string("snapshot: '") + name + "' has " +
                                  std::to_string(field.interleaved.size()) + " values, expected " +
                                  std::to_string(3 * particles) + " (3 per particle)");
    }
    result.present = true;
    result.interleaved = field.interleaved;
  } else if (has_components) {
    for (const auto& component : {field.x, field.y, field.z}) {
      if (component.size() != particles) {
        throw OutputError(file, std::string("snapshot: a component of '") + name + "' has " +
                                    std::to_string(component.size()) + " values for " +
                                    std::to_string(particles) + " particles");
      }
    }
    result.present = true;
    result.components[0] = field.x;
    result.components[1] = field.y;
    result.components[2] = field.z;
  } else if (required && particles > 0) {
    throw OutputError(file, std::string("snapshot: '") + name + "' is required");
  }
  result.present = result.present || required;
  return result;
}

// Whether an optional per-particle (or per-contact) array is to be written:
// it must have `expected` values, or none.
template <class T>
bool check_array(const fs::path& file, std::span<const T> values, size_t expected, const char* name,
                 bool required) {
  if (values.size() == expected && (required || !values.empty())) return true;
  if (values.empty() && !required) return false;
  if (values.empty()) throw OutputError(file, std::string("snapshot: '") + name + "' is required");
  throw OutputError(file, std::string("snapshot: '") + name + "' has " +
                              std::to_string(values.size()) + " values, expected " +
                              std::to_string(expected));
}

}  // namespace

struct RunFile::State {
  // The file first, so that it is closed after every object in it.
  Handle file;
  fs::path directory, hdf5_path, xdmf_path;
  bool writable = false;
  bool closed = false;
  int snapshot_compression_level = 4;
  hsize_t chunk_rows = 4096;

  Handle series_group, snapshots_group, events_group;
  std::vector<std::string> columns;
  std::vector<Handle> column_datasets;
  hsize_t written_rows = 0;
  std::vector<std::vector<double>> pending_rows;  // per column

  Handle event_datasets[event_column_count];
  hsize_t written_events = 0;
  std::vector<BreakageEvent> pending_events;

  std::vector<SnapshotSummary> snapshots;
  // 0, 1, 2, … for the XDMF topology (see xdmf.hpp); grown to the largest
  // snapshot.
  Handle vertex_index;
  hsize_t vertex_count = 0;

  // Uncompressed: see RunFileSettings::snapshot_compression_level.
  Layout series_layout() const { return Layout{chunk_rows, 0, /*extendible=*/true}; }
  Layout snapshot_layout() const {
    // Uncompressed snapshots are stored contiguously: chunks buy nothing then.
    const int level = snapshot_compression_level;
    return Layout{level > 0 ? snapshot_chunk_rows : 0, level, false};
  }
  size_t pending_row_count() const { return pending_rows.empty() ? 0 : pending_rows[0].size(); }

  void write_pending() {
    const size_t rows = pending_row_count();
    if (rows > 0) {
      // The buffer is emptied only when every column is written, so that a
      // failed flush can be retried without mixing up rows.
      for (size_t c = 0; c < columns.size(); ++c) {
        detail::write_rows<double>(column_datasets[c].get(), written_rows, rows,
                                   pending_rows[c].data(), hdf5_path);
      }
      for (std::vector<double>& column : pending_rows)
        column.clear();
      written_rows += rows;
    }
    if (!pending_events.empty()) {
      for (size_t field = 0; field < event_column_count; ++field) {
        const hid_t dataset = event_datasets[field].get();
        if (event_columns[field].integer) {
          write_event_field<std::int64_t>(dataset, field, written_events, pending_events,
                                          hdf5_path);
        } else {
          write_event_field<double>(dataset, field, written_events, pending_events, hdf5_path);
        }
      }
      written_events += pending_events.size();
      pending_events.clear();
    }
  }

  void write_xdmf_file() const { write_xdmf(xdmf_path, hdf5_path, snapshots, vertex_count); }

  void create_vertex_index() {
    vertex_index = detail::create_dataset(file.get(), vertex_index_dataset, H5T_STD_I32LE, 0, 0,
                                          Layout{65536, 0, /*extendible=*/true}, hdf5_path);
  }
  void grow_vertex_index(hsize_t particles) {
    if (particles <= vertex_count) return;
    std::vector<std::int32_t> indices(particles - vertex_count);
    for (hsize_t k = 0; k < indices.size(); ++k) {
      indices[k] = static_cast<std::int32_t>(vertex_count + k);
    }
    detail::write_rows<std::int32_t>(vertex_index.get(), vertex_count, indices.size(),
                                     indices.data(), hdf5_path);
    vertex_count = particles;
  }
};

RunFile::RunFile(std::unique_ptr<State> state) : state_(std::move(state)) {}
RunFile::RunFile(RunFile&& other) noexcept = default;

RunFile& RunFile::operator=(RunFile&& other) noexcept {
  if (this != &other) {
    try {
      if (state_ && state_->writable && !state_->closed) flush();
    } catch (...) {
      // Nothing can be reported from a move; close() is the way to see errors.
    }
    state_ = std::move(other.state_);
  }
  return *this;
}

RunFile::~RunFile() {
  try {
    if (state_ && state_->writable && !state_->closed) flush();
  } catch (...) {
    // A destructor must not throw; close() reports the same failure.
  }
}

RunFile::State& RunFile::state() const {
  if (!state_) throw std::logic_error("use of a moved-from gouge::output::RunFile");
  if (state_->closed) throw OutputError(state_->hdf5_path, "the run file is closed");
  return *state_;
}

RunFile::State& RunFile::writable_state() const {
  State& s = state();
  if (!s.writable) throw OutputError(s.hdf5_path, "the run file was opened read-only");
  return s;
}

RunFile RunFile::create(const fs::path& run_directory, const RunFileSettings& settings) {
  auto state = std::make_unique<State>();
  state->directory = run_directory;
  state->hdf5_path = run_directory / "run.h5";
  state->xdmf_path = run_directory / "run.xmf";
  state->writable = true;
  state->snapshot_compression_level = std::clamp(settings.snapshot_compression_level, 0, 9);
  state->chunk_rows = std::max<hsize_t>(settings.chunk_rows, 1);
  validate_columns(state->hdf5_path, settings.series_columns);
  std::error_code error;
  fs::create_directories(run_directory, error);
  if (error)
    throw OutputError(run_directory, "cannot create the run directory: " + error.message());

  const fs::path& file = state->hdf5_path;
  state->file = detail::create_file(file, settings.overwrite);
  const hid_t root = state->file.get();
  detail::write_format(root, file, format_name, format_version);
  detail::write_string_attribute(root, "config", settings.config, file);

  state->series_group = detail::create_group(root, "series", file);
  state->columns = settings.series_columns;
  detail::write_string_list_attribute(state->series_group.get(), "columns", state->columns, file);
  for (const std::string& column : state->columns) {
    state->column_datasets.push_back(detail::create_dataset(
        state->series_group.get(), column, H5T_IEEE_F64LE, 0, 0, state->series_layout(), file));
  }
  state->pending_rows.resize(state->columns.size());

  state->snapshots_group = detail::create_group(root, "snapshots", file);
  // Kept in the file so that a resumed run writes its snapshots alike.
  detail::write_scalar_attribute<std::int64_t>(state->snapshots_group.get(), "compression_level",
                                               state->snapshot_compression_level, file);
  state->events_group = detail::create_group(root, "events/breakage", file);
  for (size_t column = 0; column < event_column_count; ++column) {
    const EventColumn& spec = event_columns[column];
    state->event_datasets[column] = detail::create_dataset(
        state->events_group.get(), spec.name, spec.integer ? H5T_STD_I64LE : H5T_IEEE_F64LE, 0,
        spec.width, state->series_layout(), file);
  }
  state->create_vertex_index();
  detail::flush_file(root, file);
  state->write_xdmf_file();
  return RunFile(std::move(state));
}

RunFile RunFile::open(const fs::path& run_directory, Access access) {
  auto state = std::make_unique<State>();
  state->directory = run_directory;
  state->hdf5_path = run_directory / "run.h5";
  state->xdmf_path = run_directory / "run.xmf";
  state->writable = access == Access::append;
  const fs::path& file = state->hdf5_path;
  state->file = detail::open_file(file, state->writable);
  const hid_t root = state->file.get();
  detail::require_format(root, file, format_name, format_version, "a gouge run file");

  const auto require_group = [&](const std::string& name) {
    if (!detail::link_exists(root, name)) {
      throw OutputError(file, "has no /" + name + " group; the file is damaged");
    }
    return detail::open_group(root, name, file);
  };
  state->series_group = require_group("series");
  std::optional<std::vector<std::string>> columns =
      detail::read_string_list_attribute(state->series_group.get(), "columns", file);
  if (!columns) throw OutputError(file, "/series has no 'columns' attribute; the file is damaged");
  state->columns = std::move(*columns);
  hsize_t rows = 0;
  for (size_t c = 0; c < state->columns.size(); ++c) {
    const std::string& column = state->columns[c];
    if (!detail::link_exists(state->series_group.get(), column)) {
      throw OutputError(file, "lists series column '" + column + "' but has no /series/" + column +
                                  "; the file is damaged");
    }
    Handle dataset =
        detail::checked(H5Dopen2(state->series_group.get(), column.c_str(), H5P_DEFAULT), H5Dclose,
                        file, "cannot open /series/" + column);
    const hsize_t length = detail::dataset_shape(dataset.get(), file).at(0);
    rows = c == 0 ? length : std::min(rows, length);
    if (c == 0) state->chunk_rows = std::max<hsize_t>(chunk_rows_of(dataset.get()), 1);
    state->column_datasets.push_back(std::move(dataset));
  }
  state->written_rows = rows;
  state->pending_rows.resize(state->columns.size());

  state->snapshots_group = require_group("snapshots");
  state->snapshot_compression_level =
      static_cast<int>(detail::read_scalar_attribute<std::int64_t>(state->snapshots_group.get(),
                                                                   "compression_level", file)
                           .value_or(4));
  state->events_group = require_group("events/breakage");
  hsize_t events = 0;
  for (size_t column = 0; column < event_column_count; ++column) {
    const char* name = event_columns[column].name;
    if (!detail::link_exists(state->events_group.get(), name)) {
      throw OutputError(file,
                        std::string("has no /events/breakage/") + name + "; the file is damaged");
    }
    state->event_datasets[column] =
        detail::checked(H5Dopen2(state->events_group.get(), name, H5P_DEFAULT), H5Dclose, file,
                        std::string("cannot open /events/breakage/") + name);
    const hsize_t length = detail::dataset_shape(state->event_datasets[column].get(), file).at(0);
    events = column == 0 ? length : std::min(events, length);
  }
  state->written_events = events;

  // A run killed in the middle of a flush can leave columns of unequal
  // length; the shortest is what every column holds, so a resumed run cuts
  // the others back to it.
  // A resume also reads everything once: a file damaged by a kill during a
  // flush is better refused now than found out hours into the resumed run.
  if (state->writable) {
    for (size_t c = 0; c < state->columns.size(); ++c) {
      detail::read_dataset<double>(state->column_datasets[c].get(), "/series/" + state->columns[c],
                                   file);
      detail::set_rows(state->column_datasets[c].get(), rows, file);
    }
    for (size_t column = 0; column < event_column_count; ++column) {
      const hid_t dataset = state->event_datasets[column].get();
      const std::string what = std::string("/events/breakage/") + event_columns[column].name;
      if (event_columns[column].integer) {
        detail::read_dataset<std::int64_t>(dataset, what, file);
      } else {
        detail::read_dataset<double>(dataset, what, file);
      }
      detail::set_rows(dataset, events, file);
    }
  }

  const hid_t snapshots = state->snapshots_group.get();
  const auto read_snapshot = [&](const std::string& name) {
    Handle group = detail::open_group(snapshots, name, file);
    SnapshotSummary summary;
    summary.index = std::stoi(name);
    const std::string where = "/snapshots/" + name;
    const std::optional<double> time =
        detail::read_scalar_attribute<double>(group.get(), "time", file);
    const std::optional<std::int64_t> step =
        detail::read_scalar_attribute<std::int64_t>(group.get(), "step", file);
    if (!time || !step || !detail::link_exists(group.get(), "id")) {
      throw OutputError(file, where + " lacks its time, step or id; the file is damaged");
    }
    summary.time = *time;
    summary.step = *step;
    for (const char* array : {"id", "position", "radius", "velocity", "generation", "strength",
                              "octahedral_stress", "potential_energy", "material"}) {
      if (detail::link_exists(group.get(), array)) summary.particle_arrays.emplace_back(array);
    }
    for (const char* array : {"pair", "normal_force", "tangential_force"}) {
      if (detail::link_exists(group.get(), array)) summary.contact_arrays.emplace_back(array);
    }
    const auto shape_of = [&](const char* array) {
      Handle dataset = detail::checked(H5Dopen2(group.get(), array, H5P_DEFAULT), H5Dclose, file,
                                       "cannot open " + where + "/" + array);
      return detail::dataset_shape(dataset.get(), file);
    };
    summary.particles = shape_of("id").at(0);
    if (detail::link_exists(group.get(), "pair")) summary.contacts = shape_of("pair").at(0);
    if (detail::link_exists(group.get(), "tangential_force")) {
      const std::vector<hsize_t> shape = shape_of("tangential_force");
      summary.tangential_components = shape.size() > 1 ? static_cast<int>(shape[1]) : 1;
    }
    return summary;
  };
  // The newest snapshot may be one a run was killed in the middle of writing:
  // its link reached the file, its group did not (write_snapshot now names a
  // snapshot only once it is on disk; files written before may hold one, and
  // HDF5 may refuse to delete such a link). Every snapshot a checkpoint
  // counts was flushed before the checkpoint was written (Run::write_checkpoint),
  // so an unreadable one is newer than the last checkpoint, and a resumed run
  // writes it again. It is dropped (its link removed when the file is open for
  // appending), not taken for damage: only the newest may be unreadable.
  std::vector<std::string> numbered;
  for (std::string& name : detail::link_names(snapshots, file)) {
    if (!name.empty() &&
        std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; }))
      numbered.push_back(std::move(name));  // the others are not ours; leave them alone
  }
  std::sort(numbered.begin(), numbered.end(),
            [](const std::string& a, const std::string& b) { return std::stoi(a) < std::stoi(b); });
  for (const std::string& name : numbered) {
    try {
      state->snapshots.push_back(read_snapshot(name));
    } catch (const OutputError&) {
      if (&name != &numbered.back()) throw;
      detail::take_error_detail();
      if (state->writable) {
        detail::checked(H5Ldelete(snapshots, name.c_str(), H5P_DEFAULT), file,
                        "cannot remove the unfinished /snapshots/" + name);
      }
    }
  }
  if (detail::link_exists(root, vertex_index_dataset)) {
    state->vertex_index = detail::checked(H5Dopen2(root, vertex_index_dataset, H5P_DEFAULT),
                                          H5Dclose, file, "cannot open /xdmf/vertex_index");
    state->vertex_count = detail::dataset_shape(state->vertex_index.get(), file).at(0);
  } else if (state->writable) {
    state->create_vertex_index();
  }
  if (state->writable) detail::flush_file(root, file);
  return RunFile(std::move(state));
}

const fs::path& RunFile::hdf5_path() const {
  return state().hdf5_path;
}
const fs::path& RunFile::xdmf_path() const {
  return state().xdmf_path;
}
const std::vector<std::string>& RunFile::series_columns() const {
  return state().columns;
}
bool RunFile::writable() const {
  return state().writable;
}

std::string RunFile::config() const {
  State& s = state();
  return detail::read_string_attribute(s.file.get(), "config", s.hdf5_path).value_or("");
}

void RunFile::append_row(std::span<const double> row) {
  State& s = writable_state();
  if (row.size() != s.columns.size()) {
    throw OutputError(s.hdf5_path, "a series row has " + std::to_string(row.size()) +
                                       " values but the run has " +
                                       std::to_string(s.columns.size()) + " columns");
  }
  for (size_t c = 0; c < row.size(); ++c)
    s.pending_rows[c].push_back(row[c]);
  // A chunk's worth at once: the buffer stays bounded and each write fills a
  // whole chunk.
  if (s.pending_row_count() >= s.chunk_rows) flush();
}

size_t RunFile::series_rows() const {
  const State& s = state();
  return s.written_rows + s.pending_row_count();
}

std::vector<double> RunFile::read_series(std::string_view column) const {
  State& s = state();
  const auto found = std::find(s.columns.begin(), s.columns.end(), column);
  if (found == s.columns.end()) {
    std::string known;
    for (const std::string& name : s.columns)
      known += (known.empty() ? "" : ", ") + name;
    throw OutputError(s.hdf5_path, "has no series column '" + std::string(column) +
                                       "' (its columns: " + known + ")");
  }
  const size_t c = static_cast<size_t>(found - s.columns.begin());
  std::vector<double> values = detail::read_dataset<double>(
      s.column_datasets[c].get(), "/series/" + std::string(column), s.hdf5_path);
  values.resize(s.written_rows);
  values.insert(values.end(), s.pending_rows[c].begin(), s.pending_rows[c].end());
  return values;
}

void RunFile::truncate_series(size_t rows) {
  State& s = writable_state();
  flush();
  if (rows > s.written_rows) {
    throw OutputError(s.hdf5_path, "cannot cut the series back to " + std::to_string(rows) +
                                       " rows: it has only " + std::to_string(s.written_rows));
  }
  for (Handle& dataset : s.column_datasets)
    detail::set_rows(dataset.get(), rows, s.hdf5_path);
  s.written_rows = rows;
  detail::flush_file(s.file.get(), s.hdf5_path);
}

void RunFile::append_breakage(const BreakageEvent& event) {
  State& s = writable_state();
  s.pending_events.push_back(event);
  if (s.pending_events.size() >= s.chunk_rows) flush();
}

size_t RunFile::breakage_events() const {
  const State& s = state();
  return s.written_events + s.pending_events.size();
}

std::vector<BreakageEvent> RunFile::read_breakage_events() const {
  State& s = state();
  std::vector<BreakageEvent> events(s.written_events);
  for (size_t field = 0; field < event_column_count; ++field) {
    const hid_t dataset = s.event_datasets[field].get();
    if (event_columns[field].integer) {
      read_event_field<std::int64_t>(dataset, field, events, s.hdf5_path);
    } else {
      read_event_field<double>(dataset, field, events, s.hdf5_path);
    }
  }
  events.insert(events.end(), s.pending_events.begin(), s.pending_events.end());
  return events;
}

void RunFile::truncate_breakage_events(size_t count) {
  State& s = writable_state();
  flush();
  if (count > s.written_events) {
    throw OutputError(s.hdf5_path, "cannot cut the breakage events back to " +
                                       std::to_string(count) + ": there are only " +
                                       std::to_string(s.written_events));
  }
  for (Handle& dataset : s.event_datasets)
    detail::set_rows(dataset.get(), count, s.hdf5_path);
  s.written_events = count;
  detail::flush_file(s.file.get(), s.hdf5_path);
}

int RunFile::write_snapshot(const SnapshotView& snapshot) {
  State& s = writable_state();
  const fs::path& file = s.hdf5_path;

  // Check everything before writing anything, so a bad call leaves no
  // half-written snapshot behind.
  const size_t n = snapshot.id.size();
  const CheckedVector position = check_vector(file, snapshot.position, n, "position", true);
  const CheckedVector velocity = check_vector(file, snapshot.velocity, n, "velocity", false);
  check_array(file, snapshot.radius, n, "radius", true);
  const bool generation = check_array(file, snapshot.generation, n, "generation", false);
  const bool strength = check_array(file, snapshot.strength, n, "strength", false);
  const bool octahedral =
      check_array(file, snapshot.octahedral_stress, n, "octahedral_stress", false);
  const bool potential = check_array(file, snapshot.potential_energy, n, "potential_energy", false);
  const bool material = check_array(file, snapshot.material, n, "material", false);
  if (snapshot.pair.size() % 2 != 0) {
    throw OutputError(file, "snapshot: 'pair' has an odd number of ids (" +
                                std::to_string(snapshot.pair.size()) + ")");
  }
  const size_t m = snapshot.pair.size() / 2;
  const int components = snapshot.tangential_components;
  if (components != 1 && components != 3) {
    throw OutputError(
        file, "snapshot: tangential_components must be 1 or 3, not " + std::to_string(components));
  }
  const bool normal = check_array(file, snapshot.normal_force, m, "normal_force", false);
  const bool tangential =
      check_array(file, snapshot.tangential_force, m * static_cast<size_t>(components),
                  "tangential_force", false);

  flush();  // the series and events up to this snapshot go to disk with it
  SnapshotSummary summary;
  summary.index = s.snapshots.empty() ? 1 : s.snapshots.back().index + 1;
  summary.time = snapshot.time;
  summary.step = snapshot.step;
  summary.particles = n;
  summary.contacts = m;
  summary.tangential_components = components;
  const std::string name = snapshot_group_name(summary.index);
  // Written unnamed and named last, once it is on disk: a run killed while
  // writing leaves unreachable space, not a name for an unfinished group (whose
  // link HDF5 may not even delete: "not valid object type", CI at 85e049f).
  Handle group = detail::create_unnamed_group(s.snapshots_group.get(), file);
  try {
    const hid_t g = group.get();
    const Layout layout = s.snapshot_layout();
    detail::write_scalar_attribute<double>(g, "time", snapshot.time, file);
    detail::write_scalar_attribute<std::int64_t>(g, "step", snapshot.step, file);
    detail::write_scalar_attribute<std::int64_t>(g, "particles", static_cast<std::int64_t>(n),
                                                 file);
    detail::write_scalar_attribute<std::int64_t>(g, "contacts", static_cast<std::int64_t>(m), file);
    const auto write_vector = [&](const char* array, const CheckedVector& vector) {
      if (!vector.present) return;
      if (!vector.interleaved.empty() || n == 0) {
        detail::write_dataset<double>(g, array, vector.interleaved, n, 3, layout, file);
      } else {
        Handle dataset = detail::create_dataset(g, array, H5T_IEEE_F64LE, n, 3, layout, file);
        for (hsize_t k = 0; k < 3; ++k) {
          detail::write_column(dataset.get(), k, vector.components[k], file);
        }
      }
      summary.particle_arrays.emplace_back(array);
    };
    const auto write_array = [&](const char* array, auto values, bool present) {
      if (!present) return;
      using T = typename decltype(values)::value_type;
      detail::write_dataset<T>(g, array, values, values.size(), 0, layout, file);
      summary.particle_arrays.emplace_back(array);
    };
    write_array("id", snapshot.id, true);
    write_vector("position", position);
    write_array("radius", snapshot.radius, true);
    write_vector("velocity", velocity);
    write_array("generation", snapshot.generation, generation);
    write_array("strength", snapshot.strength, strength);
    write_array("octahedral_stress", snapshot.octahedral_stress, octahedral);
    write_array("potential_energy", snapshot.potential_energy, potential);
    write_array("material", snapshot.material, material);

    detail::write_dataset<std::int64_t>(g, "pair", snapshot.pair, m, 2, layout, file);
    summary.contact_arrays.emplace_back("pair");
    if (normal) {
      detail::write_dataset<double>(g, "normal_force", snapshot.normal_force, m, 0, layout, file);
      summary.contact_arrays.emplace_back("normal_force");
    }
    if (tangential) {
      detail::write_dataset<double>(g, "tangential_force", snapshot.tangential_force, m,
                                    components == 3 ? 3 : 0, layout, file);
      summary.contact_arrays.emplace_back("tangential_force");
    }
    detail::flush_file(s.file.get(), file);
    detail::link_group(g, s.snapshots_group.get(), name, file);
  } catch (...) {
    group.reset();  // nothing named it: nothing to remove
    detail::take_error_detail();
    throw;
  }
  group.reset();
  s.grow_vertex_index(n);
  s.snapshots.push_back(std::move(summary));
  detail::flush_file(s.file.get(), file);
  s.write_xdmf_file();
  return s.snapshots.back().index;
}

const std::vector<SnapshotSummary>& RunFile::snapshots() const {
  return state().snapshots;
}

Snapshot RunFile::read_snapshot(int index) const {
  State& s = state();
  const fs::path& file = s.hdf5_path;
  const auto found = std::find_if(s.snapshots.begin(), s.snapshots.end(),
                                  [index](const SnapshotSummary& x) { return x.index == index; });
  if (found == s.snapshots.end()) {
    throw OutputError(file, "has no snapshot " + snapshot_group_name(index) + " (it has " +
                                std::to_string(s.snapshots.size()) + ")");
  }
  const std::string name = snapshot_group_name(index);
  Handle group = detail::open_group(s.snapshots_group.get(), name, file);
  Snapshot result;
  result.index = index;
  result.time = found->time;
  result.step = found->step;
  result.tangential_components = found->tangential_components;
  const auto read = [&](const char* array, auto& out) {
    using T = typename std::decay_t<decltype(out)>::value_type;
    if (!detail::link_exists(group.get(), array)) return;
    Handle dataset = detail::checked(H5Dopen2(group.get(), array, H5P_DEFAULT), H5Dclose, file,
                                     "cannot open /snapshots/" + name + "/" + array);
    out = detail::read_dataset<T>(dataset.get(), "/snapshots/" + name + "/" + array, file);
  };
  read("id", result.id);
  read("position", result.position);
  read("radius", result.radius);
  read("velocity", result.velocity);
  read("generation", result.generation);
  read("strength", result.strength);
  read("octahedral_stress", result.octahedral_stress);
  read("potential_energy", result.potential_energy);
  read("material", result.material);
  read("pair", result.pair);
  read("normal_force", result.normal_force);
  read("tangential_force", result.tangential_force);
  return result;
}

void RunFile::remove_snapshots_after(std::int64_t step) {
  State& s = writable_state();
  const auto later = [step](const SnapshotSummary& x) { return x.step > step; };
  if (std::none_of(s.snapshots.begin(), s.snapshots.end(), later)) return;
  for (const SnapshotSummary& summary : s.snapshots) {
    if (!later(summary)) continue;
    const std::string name = snapshot_group_name(summary.index);
    detail::checked(H5Ldelete(s.snapshots_group.get(), name.c_str(), H5P_DEFAULT), s.hdf5_path,
                    "cannot remove /snapshots/" + name);
  }
  std::erase_if(s.snapshots, later);
  detail::flush_file(s.file.get(), s.hdf5_path);
  s.write_xdmf_file();
}

void RunFile::rewind(size_t series_rows, size_t breakage_events, std::int64_t step) {
  truncate_series(series_rows);
  truncate_breakage_events(breakage_events);
  remove_snapshots_after(step);
}

void RunFile::flush() {
  State& s = state();
  if (!s.writable) return;
  s.write_pending();
  detail::flush_file(s.file.get(), s.hdf5_path);
}

void RunFile::sync() {
  State& s = writable_state();
  s.write_pending();
  detail::sync_file(s.file.get(), s.hdf5_path);
}

void RunFile::close() {
  if (!state_ || state_->closed) return;
  State& s = *state_;
  if (s.writable) s.write_pending();
  s.column_datasets.clear();
  for (Handle& dataset : s.event_datasets)
    dataset.reset();
  s.vertex_index.reset();
  s.series_group.reset();
  s.snapshots_group.reset();
  s.events_group.reset();
  s.closed = true;
  detail::checked(s.file.close(), s.hdf5_path, "cannot close (disk full?)");
}

}  // namespace gouge::output
