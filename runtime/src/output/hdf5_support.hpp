#pragma once
// Internal to gouge_output: owning handles for HDF5 identifiers, typed
// read/write helpers and the conversion of HDF5 failures into OutputError.
// Only the library's .cpp files include this, so hdf5.h stays out of the
// public headers (the analysis tools and the runtime need not see it).
//
// HDF5's automatic error printing is switched off; every failing call is
// turned into an OutputError carrying the file, what we were doing and the
// innermost message of HDF5's error stack (the cause, e.g. "truncated file").
// The Debian HDF5 build is not thread-safe: call the output layer from one
// thread at a time.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <hdf5.h>

namespace gouge::output::detail {

// Turns off HDF5's printing of its error stack to stderr. Idempotent; every
// entry point of the library calls it before touching HDF5.
void silence_hdf5_errors();

// The innermost description on HDF5's error stack of this thread (where the
// failure was detected), then clears the stack. Empty when there is none.
std::string take_error_detail();

// An HDF5 identifier and the function that releases it.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);

  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), close_(closer) {}
  Handle(Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      close_ = other.close_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  // Gives up ownership (the caller closes it).
  hid_t release() { return std::exchange(id_, H5I_INVALID_HID); }
  bool valid() const { return id_ >= 0; }
  // Closes now, ignoring failure (destructors and error paths).
  void reset() {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  // Closes now and reports whether it worked: closing a file is where HDF5
  // writes its last metadata, so that failure must not be lost.
  herr_t close() {
    herr_t status = 0;
    if (id_ >= 0 && close_ != nullptr) status = close_(id_);
    id_ = H5I_INVALID_HID;
    return status;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

// Throws OutputError(file, what + the HDF5 detail, if any).
[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what);
// Wraps a new identifier, throwing when it is negative.
Handle checked(hid_t id, Handle::Closer close, const std::filesystem::path& file,
               const std::string& what);
// Throws when a status is negative.
void checked(herr_t status, const std::filesystem::path& file, const std::string& what);

// Element types the layer stores: memory type, file type (little endian, so
// files are the same on every machine), and the name used in error messages.
template <class T>
struct Hdf5Type;
template <>
struct Hdf5Type<double> {
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
  static constexpr std::string_view name = "float64";
};
template <>
struct Hdf5Type<std::int64_t> {
  static hid_t memory() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
  static constexpr std::string_view name = "int64";
};
template <>
struct Hdf5Type<std::int32_t> {
  static hid_t memory() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
  static constexpr std::string_view name = "int32";
};
template <>
struct Hdf5Type<std::uint32_t> {
  static hid_t memory() { return H5T_NATIVE_UINT32; }
  static hid_t file() { return H5T_STD_U32LE; }
  static constexpr std::string_view name = "uint32";
};
template <>
struct Hdf5Type<std::uint64_t> {
  static hid_t memory() { return H5T_NATIVE_UINT64; }
  static hid_t file() { return H5T_STD_U64LE; }
  static constexpr std::string_view name = "uint64";
};

// The name ("float64", "int32", "string", …) of a stored type, for messages
// and for checking that a reader asks for what is there.
std::string type_name(hid_t type);

// Files. open_file classifies what is wrong with a file that does not open:
// missing, empty, not HDF5, truncated, locked by a writer, damaged.
Handle create_file(const std::filesystem::path& file, bool overwrite);
Handle open_file(const std::filesystem::path& file, bool writable);
void flush_file(hid_t file_id, const std::filesystem::path& file);
// fsync of the file's descriptor, after a flush: survives a power cut too.
void sync_file(hid_t file_id, const std::filesystem::path& file);

// Checks the root's "format" and "format_version" attributes: the file must be
// `expected` ("gouge-run", "gouge-checkpoint") at a version this build reads.
// `description` ("a gouge run file") words the error for a foreign file.
void require_format(hid_t file_id, const std::filesystem::path& file, std::string_view expected,
                    std::int64_t newest_version, std::string_view description);
void write_format(hid_t file_id, const std::filesystem::path& file, std::string_view name,
                  std::int64_t version);

// Groups and links.
// Whether `name` ("a/b/c") leads to an object, checking each step, so a missing
// parent group gives false rather than an error.
bool link_exists(hid_t location, const std::string& name);
Handle open_group(hid_t location, const std::string& name, const std::filesystem::path& file);
// Creates the group and any missing parents ("a/b/c").
Handle create_group(hid_t location, const std::string& name, const std::filesystem::path& file);
// A group with no name yet, in location's file; link_group names it.
Handle create_unnamed_group(hid_t location, const std::filesystem::path& file);
void link_group(hid_t group, hid_t location, const std::string& name,
                const std::filesystem::path& file);
// Names of the links in a group, in increasing name order.
std::vector<std::string> link_names(hid_t group, const std::filesystem::path& file);

// Attributes (replaced when they exist).
void write_string_attribute(hid_t object, const std::string& name, std::string_view value,
                            const std::filesystem::path& file);
void write_string_list_attribute(hid_t object, const std::string& name,
                                 const std::vector<std::string>& values,
                                 const std::filesystem::path& file);
template <class T>
void write_scalar_attribute(hid_t object, const std::string& name, T value,
                            const std::filesystem::path& file);
// Attribute readers return nothing when the attribute is absent and throw
// when it is there with another type.
std::optional<std::string> read_string_attribute(hid_t object, const std::string& name,
                                                 const std::filesystem::path& file);
std::optional<std::vector<std::string>> read_string_list_attribute(
    hid_t object, const std::string& name, const std::filesystem::path& file);
template <class T>
std::optional<T> read_scalar_attribute(hid_t object, const std::string& name,
                                       const std::filesystem::path& file);
// The stored type of an attribute, or nothing when absent.
std::optional<std::string> attribute_type_name(hid_t object, const std::string& name,
                                               const std::filesystem::path& file);

// Datasets.
struct Layout {
  // Rows per chunk; 0 stores the dataset contiguously (no compression).
  hsize_t chunk_rows = 0;
  // Deflate level 1–9 with the shuffle filter in front (it groups the bytes of
  // each significance, which is what makes doubles compress); 0 = none.
  int deflate_level = 0;
  // Whether the first dimension may grow (series and events).
  bool extendible = false;
};

// Creates a dataset of rows × columns (columns == 0 makes it 1-D) and writes
// `values` (rows × columns of them, row major) into it.
template <class T>
void write_dataset(hid_t location, const std::string& name, std::span<const T> values, hsize_t rows,
                   hsize_t columns, const Layout& layout, const std::filesystem::path& file);
// Creates the dataset without writing; for datasets filled in pieces.
Handle create_dataset(hid_t location, const std::string& name, hid_t file_type, hsize_t rows,
                      hsize_t columns, const Layout& layout, const std::filesystem::path& file);
// The dataset's dimensions.
std::vector<hsize_t> dataset_shape(hid_t dataset, const std::filesystem::path& file);
// Reads a whole dataset, which must hold exactly type T (no conversion, so a
// float64 read back is the stored bits and a reader asking for the wrong type
// gets an error rather than a silent cast). `what` names it in errors.
template <class T>
std::vector<T> read_dataset(hid_t dataset, const std::string& what,
                            const std::filesystem::path& file);
// Writes `rows` rows into an extendible dataset from row `first` on, growing
// it as needed.
template <class T>
void write_rows(hid_t dataset, hsize_t first, hsize_t rows, const T* values,
                const std::filesystem::path& file);
// Resizes the first dimension of an extendible dataset.
void set_rows(hid_t dataset, hsize_t rows, const std::filesystem::path& file);

// Writes column `column` of a rows × columns dataset from a contiguous array
// (for 3-vectors handed over as three component arrays).
void write_column(hid_t dataset, hsize_t column, std::span<const double> values,
                  const std::filesystem::path& file);

}  // namespace gouge::output::detail
