#include "output/checkpoint.hpp"

#include <type_traits>
#include <utility>

#include "output/atomic_replace.hpp"
#include "output/hdf5_support.hpp"
#include "output/output_error.hpp"

namespace gouge::output {

namespace fs = std::filesystem;
using detail::Handle;

static_assert(std::is_same_v<hid_t, std::int64_t>, "the header stores hid_t as std::int64_t");

namespace {

// The group part and the last part of "a/b/name" ("" and "name" for "name").
std::pair<std::string, std::string> split_name(std::string_view name) {
  const size_t slash = name.rfind('/');
  if (slash == std::string_view::npos) return {"", std::string(name)};
  return {std::string(name.substr(0, slash)), std::string(name.substr(slash + 1))};
}

void validate_name(const fs::path& file, std::string_view name) {
  bool valid = !name.empty() && name.front() != '/' && name.back() != '/' &&
               name.find("//") == std::string_view::npos;
  const auto [group, leaf] = split_name(name);
  if (group.empty() && (leaf == "format" || leaf == "format_version")) {
    throw OutputError(file, "'" + std::string(name) + "' is reserved for the file format");
  }
  valid = valid && leaf != "." && leaf != "..";
  if (!valid) {
    throw OutputError(file, "'" + std::string(name) +
                                "' is not a valid checkpoint name (parts separated by single "
                                "'/', no leading or trailing '/')");
  }
}

bool is_dataset(hid_t file_id, const std::string& name) {
  if (!detail::link_exists(file_id, name)) return false;
  const hid_t object = H5Oopen(file_id, name.c_str(), H5P_DEFAULT);
  if (object < 0) return false;
  const bool dataset = H5Iget_type(object) == H5I_DATASET;
  H5Oclose(object);
  return dataset;
}

// The stored type of a single value or string, or nothing when absent.
std::optional<std::string> value_type(hid_t file_id, std::string_view name, const fs::path& file) {
  const auto [group, leaf] = split_name(name);
  if (!group.empty() && !detail::link_exists(file_id, group)) return std::nullopt;
  if (!group.empty() && is_dataset(file_id, group)) return std::nullopt;
  Handle location = detail::open_group(file_id, group.empty() ? "/" : group, file);
  return detail::attribute_type_name(location.get(), leaf, file);
}

herr_t collect_dataset(hid_t group, const char* name, const H5L_info_t*, void* data) {
  const hid_t object = H5Oopen(group, name, H5P_DEFAULT);
  if (object < 0) return 0;
  if (H5Iget_type(object) == H5I_DATASET) {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  }
  H5Oclose(object);
  return 0;
}

}  // namespace

Checkpoint::Checkpoint(fs::path path, std::int64_t file, bool writable)
    : path_(std::move(path)), file_(file), writable_(writable) {}

Checkpoint::Checkpoint(Checkpoint&& other) noexcept
    : path_(std::move(other.path_)),
      file_(std::exchange(other.file_, -1)),
      writable_(other.writable_) {}

Checkpoint& Checkpoint::operator=(Checkpoint&& other) noexcept {
  if (this != &other) {
    if (file_ >= 0) H5Fclose(file_);
    path_ = std::move(other.path_);
    file_ = std::exchange(other.file_, -1);
    writable_ = other.writable_;
  }
  return *this;
}

Checkpoint::~Checkpoint() {
  if (file_ >= 0) H5Fclose(file_);
}

Checkpoint Checkpoint::create(const fs::path& path) {
  Handle file = detail::create_file(path, /*overwrite=*/true);
  detail::write_format(file.get(), path, format_name, format_version);
  return Checkpoint(path, file.release(), true);
}

Checkpoint Checkpoint::open(const fs::path& path) {
  Handle file = detail::open_file(path, /*writable=*/false);
  detail::require_format(file.get(), path, format_name, format_version, "a gouge checkpoint");
  return Checkpoint(path, file.release(), false);
}

void Checkpoint::write_atomically(const fs::path& path,
                                  const std::function<void(Checkpoint&)>& fill) {
  atomic_replace(path, [&fill](const fs::path& temporary) {
    Checkpoint checkpoint = create(temporary);
    fill(checkpoint);
    checkpoint.close();
  });
}

std::int64_t Checkpoint::require_open() const {
  if (file_ < 0) throw OutputError(path_, "checkpoint is closed");
  return file_;
}

void Checkpoint::require_writable(std::string_view name) const {
  const hid_t file = require_open();
  if (!writable_) {
    throw OutputError(
        path_, "cannot put '" + std::string(name) + "': the checkpoint was opened for reading");
  }
  validate_name(path_, name);
  if (detail::link_exists(file, std::string(name)) || value_type(file, name, path_)) {
    throw OutputError(path_, "'" + std::string(name) + "' is already in the checkpoint");
  }
}

template <class T>
void Checkpoint::put_array(std::string_view name, std::span<const T> values) {
  require_writable(name);
  detail::write_dataset<T>(file_, std::string(name), values, values.size(), 0, detail::Layout{},
                           path_);
}

void Checkpoint::put(std::string_view name, std::span<const double> values) {
  put_array(name, values);
}
void Checkpoint::put(std::string_view name, std::span<const std::int64_t> values) {
  put_array(name, values);
}
void Checkpoint::put(std::string_view name, std::span<const std::int32_t> values) {
  put_array(name, values);
}
void Checkpoint::put(std::string_view name, std::span<const std::uint32_t> values) {
  put_array(name, values);
}
void Checkpoint::put(std::string_view name, std::span<const std::uint64_t> values) {
  put_array(name, values);
}

namespace {

// The group a single value named `name` lives in, created when missing.
Handle value_group(hid_t file_id, std::string_view name, const fs::path& file) {
  const std::string group = split_name(name).first;
  if (group.empty()) return detail::open_group(file_id, "/", file);
  if (detail::link_exists(file_id, group)) {
    if (is_dataset(file_id, group)) {
      throw OutputError(
          file, "cannot put '" + std::string(name) + "': '" + group + "' is an array, not a group");
    }
    return detail::open_group(file_id, group, file);
  }
  return detail::create_group(file_id, group, file);
}

}  // namespace

void Checkpoint::put_scalar(std::string_view name, double value) {
  require_writable(name);
  Handle group = value_group(file_, name, path_);
  detail::write_scalar_attribute<double>(group.get(), split_name(name).second, value, path_);
}

void Checkpoint::put_scalar(std::string_view name, std::int64_t value) {
  require_writable(name);
  Handle group = value_group(file_, name, path_);
  detail::write_scalar_attribute<std::int64_t>(group.get(), split_name(name).second, value, path_);
}

void Checkpoint::put_string(std::string_view name, std::string_view value) {
  require_writable(name);
  Handle group = value_group(file_, name, path_);
  detail::write_string_attribute(group.get(), split_name(name).second, value, path_);
}

template <class T>
std::vector<T> Checkpoint::get(std::string_view name) const {
  const hid_t file = require_open();
  const std::string full(name);
  if (!is_dataset(file, full)) {
    if (const std::optional<std::string> type = value_type(file, name, path_)) {
      throw OutputError(path_, "'" + full + "' in the checkpoint is a single " + *type +
                                   ", not an array of " + std::string(detail::Hdf5Type<T>::name));
    }
    throw OutputError(path_, "the checkpoint has no array '" + full + "'");
  }
  Handle dataset = detail::checked(H5Dopen2(file, full.c_str(), H5P_DEFAULT), H5Dclose, path_,
                                   "cannot open array '" + full + "'");
  return detail::read_dataset<T>(dataset.get(), "array '" + full + "'", path_);
}

template <class T>
T Checkpoint::get_scalar(std::string_view name) const {
  const hid_t file = require_open();
  const std::string full(name);
  const std::optional<std::string> type = value_type(file, name, path_);
  if (!type) {
    throw OutputError(path_, is_dataset(file, full)
                                 ? "'" + full + "' in the checkpoint is an array, not a value"
                                 : "the checkpoint has no value '" + full + "'");
  }
  if (*type != detail::Hdf5Type<T>::name) {
    throw OutputError(path_, "'" + full + "' in the checkpoint holds " + *type + ", not " +
                                 std::string(detail::Hdf5Type<T>::name));
  }
  Handle group = detail::open_group(
      file, split_name(name).first.empty() ? "/" : split_name(name).first, path_);
  return *detail::read_scalar_attribute<T>(group.get(), split_name(name).second, path_);
}

std::string Checkpoint::get_string(std::string_view name) const {
  const hid_t file = require_open();
  const std::string full(name);
  const std::optional<std::string> type = value_type(file, name, path_);
  if (!type) throw OutputError(path_, "the checkpoint has no string '" + full + "'");
  if (*type != "string") {
    throw OutputError(path_, "'" + full + "' in the checkpoint holds " + *type + ", not a string");
  }
  const auto [group_name, leaf] = split_name(name);
  Handle group = detail::open_group(file, group_name.empty() ? "/" : group_name, path_);
  return *detail::read_string_attribute(group.get(), leaf, path_);
}

bool Checkpoint::contains(std::string_view name) const {
  const hid_t file = require_open();
  return is_dataset(file, std::string(name)) || value_type(file, name, path_).has_value();
}

std::vector<std::string> Checkpoint::array_names() const {
  const hid_t file = require_open();
  std::vector<std::string> names;
  detail::checked(H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &names), path_,
                  "cannot list the checkpoint");
  return names;
}

void Checkpoint::close() {
  if (file_ < 0) return;
  const herr_t status = H5Fclose(std::exchange(file_, -1));
  detail::checked(status, path_, "cannot close the checkpoint (disk full?)");
}

template std::vector<double> Checkpoint::get<double>(std::string_view) const;
template std::vector<std::int64_t> Checkpoint::get<std::int64_t>(std::string_view) const;
template std::vector<std::int32_t> Checkpoint::get<std::int32_t>(std::string_view) const;
template std::vector<std::uint32_t> Checkpoint::get<std::uint32_t>(std::string_view) const;
template std::vector<std::uint64_t> Checkpoint::get<std::uint64_t>(std::string_view) const;
template double Checkpoint::get_scalar<double>(std::string_view) const;
template std::int64_t Checkpoint::get_scalar<std::int64_t>(std::string_view) const;

}  // namespace gouge::output
