#include "output/hdf5_support.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "output/output_error.hpp"

namespace gouge::output::detail {

namespace fs = std::filesystem;

void silence_hdf5_errors() {
  // Per thread, because a thread-safe HDF5 build keeps one setting per thread.
  thread_local bool silenced = false;
  if (!silenced) silenced = H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0;
}

namespace {

herr_t keep_innermost(unsigned position, const H5E_error2_t* error, void* data) {
  // The walk starts at the innermost frame, the one that detected the problem;
  // the outer frames only say which API call it surfaced through.
  if (position == 0 && error->desc != nullptr) *static_cast<std::string*>(data) = error->desc;
  return 0;
}

}  // namespace

std::string take_error_detail() {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail;
}

void fail(const fs::path& file, const std::string& what) {
  const std::string detail = take_error_detail();
  throw OutputError(file, detail.empty() ? what : what + " (HDF5: " + detail + ")");
}

Handle checked(hid_t id, Handle::Closer close, const fs::path& file, const std::string& what) {
  if (id < 0) fail(file, what);
  return Handle(id, close);
}

void checked(herr_t status, const fs::path& file, const std::string& what) {
  if (status < 0) fail(file, what);
}

std::string type_name(hid_t type) {
  const size_t size = H5Tget_size(type);
  switch (H5Tget_class(type)) {
    case H5T_FLOAT:
      return "float" + std::to_string(8 * size);
    case H5T_INTEGER:
      return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(8 * size);
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    default:
      return "another HDF5 type";
  }
}

Handle create_file(const fs::path& file, bool overwrite) {
  silence_hdf5_errors();
  std::error_code error;
  if (!overwrite && fs::exists(file, error)) {
    throw OutputError(file, "already exists; refusing to overwrite it");
  }
  // The default (earliest) file format on purpose: it has no "file is open
  // for writing" flag in the superblock, so a file whose writer was killed
  // reopens without h5clear, keeping everything up to its last flush.
  return checked(
      H5Fcreate(file.c_str(), overwrite ? H5F_ACC_TRUNC : H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT),
      H5Fclose, file, "cannot create the HDF5 file");
}

Handle open_file(const fs::path& file, bool writable) {
  silence_hdf5_errors();
  std::error_code error;
  const fs::file_status status = fs::status(file, error);
  if (!fs::exists(status)) throw OutputError(file, "does not exist");
  if (fs::is_directory(status)) throw OutputError(file, "is a directory, not an HDF5 file");
  if (fs::file_size(file, error) == 0) throw OutputError(file, "is empty (0 bytes)");
  const htri_t is_hdf5 = H5Fis_hdf5(file.c_str());
  if (is_hdf5 == 0) {
    throw OutputError(file, "is not an HDF5 file (no HDF5 signature at its start)");
  }
  if (is_hdf5 < 0) fail(file, "cannot be read");
  const hid_t id = H5Fopen(file.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id >= 0) return Handle(id, H5Fclose);
  const std::string detail = take_error_detail();
  if (detail.find("truncated") != std::string::npos) {
    throw OutputError(file,
                      "is truncated: it is shorter than its HDF5 header says (an interrupted "
                      "copy or a full disk?) (HDF5: " +
                          detail + ")");
  }
  if (detail.find("lock") != std::string::npos) {
    throw OutputError(file,
                      "is locked by another process that has it open for writing; to read it "
                      "meanwhile set HDF5_USE_FILE_LOCKING=FALSE (HDF5: " +
                          detail + ")");
  }
  throw OutputError(
      file, "is an HDF5 file that cannot be opened, it may be damaged (HDF5: " + detail + ")");
}

void flush_file(hid_t file_id, const fs::path& file) {
  checked(H5Fflush(file_id, H5F_SCOPE_GLOBAL), file, "cannot flush");
}

void sync_file(hid_t file_id, const fs::path& file) {
  flush_file(file_id, file);
  void* handle = nullptr;
  checked(H5Fget_vfd_handle(file_id, H5P_DEFAULT, &handle), file, "cannot get the file descriptor");
  // The default (sec2) driver's handle is a pointer to its file descriptor.
  const int descriptor = *static_cast<int*>(handle);
  if (::fsync(descriptor) != 0) {
    throw OutputError(file, std::string("fsync failed: ") + std::strerror(errno));
  }
}

bool link_exists(hid_t location, const std::string& name) {
  size_t end = 0;
  while (end != std::string::npos) {
    end = name.find('/', end + 1);
    if (H5Lexists(location, name.substr(0, end).c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

void require_format(hid_t file_id, const fs::path& file, std::string_view expected,
                    std::int64_t newest_version, std::string_view description) {
  const std::optional<std::string> format = read_string_attribute(file_id, "format", file);
  if (!format) {
    throw OutputError(file, "is not " + std::string(description) +
                                ": its root group has no 'format' attribute (an HDF5 file "
                                "written by another program?)");
  }
  if (*format != expected) {
    throw OutputError(file, "is a '" + *format + "' file, not " + std::string(description) + " ('" +
                                std::string(expected) + "')");
  }
  const std::optional<std::int64_t> version =
      read_scalar_attribute<std::int64_t>(file_id, "format_version", file);
  if (!version) throw OutputError(file, "has no 'format_version' attribute; it may be damaged");
  if (*version < 1 || *version > newest_version) {
    throw OutputError(file, "has " + std::string(expected) + " format version " +
                                std::to_string(*version) + "; this build reads versions 1 to " +
                                std::to_string(newest_version) +
                                (*version > newest_version ? " (written by a newer gouge)" : ""));
  }
}

void write_format(hid_t file_id, const fs::path& file, std::string_view name,
                  std::int64_t version) {
  write_string_attribute(file_id, "format", name, file);
  write_scalar_attribute<std::int64_t>(file_id, "format_version", version, file);
}

Handle open_group(hid_t location, const std::string& name, const fs::path& file) {
  return checked(H5Gopen2(location, name.c_str(), H5P_DEFAULT), H5Gclose, file,
                 "cannot open group '" + name + "'");
}

Handle create_group(hid_t location, const std::string& name, const fs::path& file) {
  Handle link_properties = checked(H5Pcreate(H5P_LINK_CREATE), H5Pclose, file, "H5Pcreate");
  checked(H5Pset_create_intermediate_group(link_properties.get(), 1), file,
          "H5Pset_create_intermediate_group");
  return checked(
      H5Gcreate2(location, name.c_str(), link_properties.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
      file, "cannot create group '" + name + "'");
}

Handle create_unnamed_group(hid_t location, const fs::path& file) {
  return checked(H5Gcreate_anon(location, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, file,
                 "cannot create a group");
}

void link_group(hid_t group, hid_t location, const std::string& name, const fs::path& file) {
  checked(H5Olink(group, location, name.c_str(), H5P_DEFAULT, H5P_DEFAULT), file,
          "cannot name group '" + name + "'");
}

namespace {

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

Handle string_type(const fs::path& file) {
  Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, file, "H5Tcopy");
  checked(H5Tset_size(type.get(), H5T_VARIABLE), file, "H5Tset_size");
  checked(H5Tset_cset(type.get(), H5T_CSET_UTF8), file, "H5Tset_cset");
  return type;
}

void delete_attribute_if_present(hid_t object, const std::string& name, const fs::path& file) {
  const htri_t exists = H5Aexists(object, name.c_str());
  checked(exists, file, "cannot look up attribute '" + name + "'");
  if (exists > 0) checked(H5Adelete(object, name.c_str()), file, "cannot replace '" + name + "'");
}

// Opens an attribute, or gives nothing when it is absent.
std::optional<Handle> open_attribute(hid_t object, const std::string& name, const fs::path& file) {
  const htri_t exists = H5Aexists(object, name.c_str());
  checked(exists, file, "cannot look up attribute '" + name + "'");
  if (exists == 0) return std::nullopt;
  return checked(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, file,
                 "cannot open attribute '" + name + "'");
}

// Reads every string of a string attribute, fixed-length or variable-length
// (other writers, h5py among them, use either).
std::vector<std::string> read_strings(hid_t attribute, const std::string& name,
                                      const fs::path& file) {
  Handle type = checked(H5Aget_type(attribute), H5Tclose, file, "H5Aget_type");
  if (H5Tget_class(type.get()) != H5T_STRING) {
    throw OutputError(file,
                      "attribute '" + name + "' holds " + type_name(type.get()) + ", not a string");
  }
  Handle space = checked(H5Aget_space(attribute), H5Sclose, file, "H5Aget_space");
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0) fail(file, "cannot size attribute '" + name + "'");
  std::vector<std::string> strings;
  if (count == 0) return strings;
  const htri_t variable = H5Tis_variable_str(type.get());
  checked(variable, file, "H5Tis_variable_str");
  if (variable > 0) {
    Handle memory_type = checked(H5Tcopy(H5T_C_S1), H5Tclose, file, "H5Tcopy");
    checked(H5Tset_size(memory_type.get(), H5T_VARIABLE), file, "H5Tset_size");
    checked(H5Tset_cset(memory_type.get(), H5Tget_cset(type.get())), file, "H5Tset_cset");
    std::vector<char*> pointers(static_cast<size_t>(count), nullptr);
    checked(H5Aread(attribute, memory_type.get(), pointers.data()), file,
            "cannot read attribute '" + name + "'");
    for (char* pointer : pointers) {
      strings.emplace_back(pointer != nullptr ? pointer : "");
      H5free_memory(pointer);
    }
  } else {
    const size_t size = H5Tget_size(type.get());
    Handle memory_type = checked(H5Tcopy(type.get()), H5Tclose, file, "H5Tcopy");
    std::vector<char> buffer(size * static_cast<size_t>(count));
    checked(H5Aread(attribute, memory_type.get(), buffer.data()), file,
            "cannot read attribute '" + name + "'");
    for (hssize_t k = 0; k < count; ++k) {
      const char* begin = buffer.data() + static_cast<size_t>(k) * size;
      strings.emplace_back(begin, std::find(begin, begin + size, '\0'));
    }
  }
  return strings;
}

}  // namespace

std::vector<std::string> link_names(hid_t group, const fs::path& file) {
  std::vector<std::string> names;
  hsize_t position = 0;
  checked(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &position, collect_name, &names), file,
          "cannot list a group");
  return names;
}

void write_string_attribute(hid_t object, const std::string& name, std::string_view value,
                            const fs::path& file) {
  delete_attribute_if_present(object, name, file);
  Handle type = string_type(file);
  Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, file, "H5Screate");
  Handle attribute =
      checked(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, file, "cannot create attribute '" + name + "'");
  const std::string copy(value);  // needs a terminating NUL
  const char* pointer = copy.c_str();
  checked(H5Awrite(attribute.get(), type.get(), &pointer), file,
          "cannot write attribute '" + name + "'");
}

void write_string_list_attribute(hid_t object, const std::string& name,
                                 const std::vector<std::string>& values, const fs::path& file) {
  delete_attribute_if_present(object, name, file);
  Handle type = string_type(file);
  const hsize_t count = values.size();
  Handle space = checked(H5Screate_simple(1, &count, nullptr), H5Sclose, file, "H5Screate");
  Handle attribute =
      checked(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, file, "cannot create attribute '" + name + "'");
  std::vector<const char*> pointers;
  for (const std::string& value : values)
    pointers.push_back(value.c_str());
  checked(H5Awrite(attribute.get(), type.get(), pointers.data()), file,
          "cannot write attribute '" + name + "'");
}

template <class T>
void write_scalar_attribute(hid_t object, const std::string& name, T value, const fs::path& file) {
  delete_attribute_if_present(object, name, file);
  Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, file, "H5Screate");
  Handle attribute = checked(
      H5Acreate2(object, name.c_str(), Hdf5Type<T>::file(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose, file, "cannot create attribute '" + name + "'");
  checked(H5Awrite(attribute.get(), Hdf5Type<T>::memory(), &value), file,
          "cannot write attribute '" + name + "'");
}

std::optional<std::string> read_string_attribute(hid_t object, const std::string& name,
                                                 const fs::path& file) {
  std::optional<Handle> attribute = open_attribute(object, name, file);
  if (!attribute) return std::nullopt;
  std::vector<std::string> strings = read_strings(attribute->get(), name, file);
  if (strings.size() != 1) {
    throw OutputError(file, "attribute '" + name + "' holds " + std::to_string(strings.size()) +
                                " strings, expected one");
  }
  return strings.front();
}

std::optional<std::vector<std::string>> read_string_list_attribute(hid_t object,
                                                                   const std::string& name,
                                                                   const fs::path& file) {
  std::optional<Handle> attribute = open_attribute(object, name, file);
  if (!attribute) return std::nullopt;
  return read_strings(attribute->get(), name, file);
}

std::optional<std::string> attribute_type_name(hid_t object, const std::string& name,
                                               const fs::path& file) {
  std::optional<Handle> attribute = open_attribute(object, name, file);
  if (!attribute) return std::nullopt;
  Handle type = checked(H5Aget_type(attribute->get()), H5Tclose, file, "H5Aget_type");
  return type_name(type.get());
}

template <class T>
std::optional<T> read_scalar_attribute(hid_t object, const std::string& name,
                                       const fs::path& file) {
  std::optional<Handle> attribute = open_attribute(object, name, file);
  if (!attribute) return std::nullopt;
  Handle type = checked(H5Aget_type(attribute->get()), H5Tclose, file, "H5Aget_type");
  const std::string stored = type_name(type.get());
  if (stored != Hdf5Type<T>::name) {
    throw OutputError(file, "attribute '" + name + "' holds " + stored + ", expected " +
                                std::string(Hdf5Type<T>::name));
  }
  Handle space = checked(H5Aget_space(attribute->get()), H5Sclose, file, "H5Aget_space");
  if (H5Sget_simple_extent_npoints(space.get()) != 1) {
    throw OutputError(file, "attribute '" + name + "' is not a single value");
  }
  T value{};
  checked(H5Aread(attribute->get(), Hdf5Type<T>::memory(), &value), file,
          "cannot read attribute '" + name + "'");
  return value;
}

Handle create_dataset(hid_t location, const std::string& name, hid_t file_type, hsize_t rows,
                      hsize_t columns, const Layout& layout, const fs::path& file) {
  const int rank = columns == 0 ? 1 : 2;
  const hsize_t dimensions[2] = {rows, columns};
  const hsize_t maximum[2] = {layout.extendible ? H5S_UNLIMITED : rows, columns};
  Handle space = checked(H5Screate_simple(rank, dimensions, maximum), H5Sclose, file,
                         "cannot describe dataset '" + name + "'");
  Handle properties = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, file, "H5Pcreate");
  // A fixed-size dataset cannot have chunks larger than itself, and an empty
  // one needs no chunks at all.
  const hsize_t chunk_rows =
      layout.extendible ? layout.chunk_rows : std::min<hsize_t>(layout.chunk_rows, rows);
  if (chunk_rows > 0) {
    const hsize_t chunk[2] = {chunk_rows, columns};
    checked(H5Pset_chunk(properties.get(), rank, chunk), file, "H5Pset_chunk");
    if (layout.deflate_level > 0) {
      checked(H5Pset_shuffle(properties.get()), file, "H5Pset_shuffle");
      checked(H5Pset_deflate(properties.get(), static_cast<unsigned>(layout.deflate_level)), file,
              "H5Pset_deflate");
    }
  }
  Handle link_properties = checked(H5Pcreate(H5P_LINK_CREATE), H5Pclose, file, "H5Pcreate");
  checked(H5Pset_create_intermediate_group(link_properties.get(), 1), file,
          "H5Pset_create_intermediate_group");
  return checked(H5Dcreate2(location, name.c_str(), file_type, space.get(), link_properties.get(),
                            properties.get(), H5P_DEFAULT),
                 H5Dclose, file, "cannot create dataset '" + name + "'");
}

template <class T>
void write_dataset(hid_t location, const std::string& name, std::span<const T> values, hsize_t rows,
                   hsize_t columns, const Layout& layout, const fs::path& file) {
  if (values.size() != rows * std::max<hsize_t>(columns, 1)) {
    throw OutputError(file, "dataset '" + name + "': " + std::to_string(values.size()) +
                                " values do not fill " + std::to_string(rows) + " rows");
  }
  Handle dataset = create_dataset(location, name, Hdf5Type<T>::file(), rows, columns, layout, file);
  if (values.empty()) return;
  checked(
      H5Dwrite(dataset.get(), Hdf5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
      file, "cannot write dataset '" + name + "'");
}

std::vector<hsize_t> dataset_shape(hid_t dataset, const fs::path& file) {
  Handle space = checked(H5Dget_space(dataset), H5Sclose, file, "H5Dget_space");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  checked(rank, file, "H5Sget_simple_extent_ndims");
  std::vector<hsize_t> shape(static_cast<size_t>(rank));
  checked(H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr), file,
          "H5Sget_simple_extent_dims");
  return shape;
}

template <class T>
std::vector<T> read_dataset(hid_t dataset, const std::string& what, const fs::path& file) {
  Handle type = checked(H5Dget_type(dataset), H5Tclose, file, "H5Dget_type");
  const std::string stored = type_name(type.get());
  if (stored != Hdf5Type<T>::name) {
    throw OutputError(file,
                      what + " holds " + stored + " values, not " + std::string(Hdf5Type<T>::name));
  }
  Handle space = checked(H5Dget_space(dataset), H5Sclose, file, "H5Dget_space");
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0) fail(file, "cannot size " + what);
  std::vector<T> values(static_cast<size_t>(count));
  if (count > 0) {
    checked(H5Dread(dataset, Hdf5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
            file, "cannot read " + what + " (damaged or truncated file?)");
  }
  return values;
}

template <class T>
void write_rows(hid_t dataset, hsize_t first, hsize_t rows, const T* values, const fs::path& file) {
  if (rows == 0) return;
  std::vector<hsize_t> shape = dataset_shape(dataset, file);
  if (first + rows > shape[0]) {
    shape[0] = first + rows;
    checked(H5Dset_extent(dataset, shape.data()), file, "cannot extend a dataset");
  }
  Handle file_space = checked(H5Dget_space(dataset), H5Sclose, file, "H5Dget_space");
  hsize_t start[2] = {first, 0};
  hsize_t count[2] = {rows, shape.size() > 1 ? shape[1] : 1};
  checked(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
          file, "H5Sselect_hyperslab");
  Handle memory_space = checked(H5Screate_simple(static_cast<int>(shape.size()), count, nullptr),
                                H5Sclose, file, "H5Screate_simple");
  checked(H5Dwrite(dataset, Hdf5Type<T>::memory(), memory_space.get(), file_space.get(),
                   H5P_DEFAULT, values),
          file, "cannot append rows");
}

void set_rows(hid_t dataset, hsize_t rows, const fs::path& file) {
  std::vector<hsize_t> shape = dataset_shape(dataset, file);
  shape[0] = rows;
  checked(H5Dset_extent(dataset, shape.data()), file, "cannot resize a dataset");
}

void write_column(hid_t dataset, hsize_t column, std::span<const double> values,
                  const fs::path& file) {
  if (values.empty()) return;
  Handle file_space = checked(H5Dget_space(dataset), H5Sclose, file, "H5Dget_space");
  const hsize_t start[2] = {0, column};
  const hsize_t count[2] = {values.size(), 1};
  checked(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
          file, "H5Sselect_hyperslab");
  const hsize_t length = values.size();
  Handle memory_space =
      checked(H5Screate_simple(1, &length, nullptr), H5Sclose, file, "H5Screate_simple");
  checked(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT,
                   values.data()),
          file, "cannot write a vector component");
}

#define GOUGE_OUTPUT_INSTANTIATE(T)                                                               \
  template void write_scalar_attribute<T>(hid_t, const std::string&, T, const fs::path&);         \
  template std::optional<T> read_scalar_attribute<T>(hid_t, const std::string&, const fs::path&); \
  template void write_dataset<T>(hid_t, const std::string&, std::span<const T>, hsize_t, hsize_t, \
                                 const Layout&, const fs::path&);                                 \
  template std::vector<T> read_dataset<T>(hid_t, const std::string&, const fs::path&);            \
  template void write_rows<T>(hid_t, hsize_t, hsize_t, const T*, const fs::path&);

GOUGE_OUTPUT_INSTANTIATE(double)
GOUGE_OUTPUT_INSTANTIATE(std::int64_t)
GOUGE_OUTPUT_INSTANTIATE(std::int32_t)
GOUGE_OUTPUT_INSTANTIATE(std::uint32_t)
GOUGE_OUTPUT_INSTANTIATE(std::uint64_t)
#undef GOUGE_OUTPUT_INSTANTIATE

}  // namespace gouge::output::detail
