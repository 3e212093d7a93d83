#pragma once
// A checkpoint file: named arrays and named single values, stored exactly
// (a float64 read back has the bits that were put, NaN payloads, denormals
// and −0.0 included), so that a resumed run continues bitwise identically.
// The caller decides what the names are; a name may have groups in it
// ("pairs/spring_x"). What a name holds is checked on reading: asking for the
// wrong type or a missing name throws OutputError naming file and entry.
//
//   Checkpoint::write_atomically(path, [&](Checkpoint& checkpoint) {
//     checkpoint.put("particles/position_x", std::span<const double>(x));
//     checkpoint.put_scalar("step", step);
//   });
//   Checkpoint checkpoint = Checkpoint::open(path);
//   std::vector<double> x = checkpoint.get<double>("particles/position_x");
//
// Layout: arrays are 1-D contiguous datasets (uncompressed: checkpoints are
// written often and read once); single values and strings are attributes of
// the group their name puts them in. The root carries format "gouge-checkpoint"
// and format_version.

#include <concepts>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gouge::output {

class Checkpoint {
 public:
  static constexpr std::string_view format_name = "gouge-checkpoint";
  static constexpr std::int64_t format_version = 1;

  // A new, empty checkpoint at `path`, replacing any file there (normally the
  // temporary that write_atomically renames into place).
  static Checkpoint create(const std::filesystem::path& path);
  // An existing checkpoint, read-only. Throws OutputError when the file is
  // missing, truncated, not HDF5, or not a checkpoint.
  static Checkpoint open(const std::filesystem::path& path);
  // Creates the checkpoint under path.tmp, lets `fill` put the state, closes,
  // fsyncs and renames it onto `path` (atomic_replace): a crash or an
  // exception in `fill` leaves the previous checkpoint as it was.
  static void write_atomically(const std::filesystem::path& path,
                               const std::function<void(Checkpoint&)>& fill);

  Checkpoint(Checkpoint&& other) noexcept;
  Checkpoint& operator=(Checkpoint&& other) noexcept;
  Checkpoint(const Checkpoint&) = delete;
  Checkpoint& operator=(const Checkpoint&) = delete;
  ~Checkpoint();

  const std::filesystem::path& path() const { return path_; }

  // Arrays. Putting a name twice is an error (it would hide a bug).
  void put(std::string_view name, std::span<const double> values);
  void put(std::string_view name, std::span<const std::int64_t> values);
  void put(std::string_view name, std::span<const std::int32_t> values);
  void put(std::string_view name, std::span<const std::uint32_t> values);
  void put(std::string_view name, std::span<const std::uint64_t> values);

  // Single values and text.
  void put_scalar(std::string_view name, double value);
  void put_scalar(std::string_view name, std::int64_t value);
  // Other signed integers (int, a std::int32_t counter) are stored as int64,
  // so put_scalar("step", 5) is not ambiguous.
  template <std::signed_integral T>
  requires(!std::same_as<T, std::int64_t>) void put_scalar(std::string_view name, T value) {
    put_scalar(name, static_cast<std::int64_t>(value));
  }
  void put_string(std::string_view name, std::string_view value);

  // Readers; T is double, std::int64_t, std::int32_t, std::uint32_t or
  // std::uint64_t and must be the type that was put.
  template <class T>
  std::vector<T> get(std::string_view name) const;
  // T is double or std::int64_t.
  template <class T>
  T get_scalar(std::string_view name) const;
  std::string get_string(std::string_view name) const;

  // Whether an array, value or string of that name is in the checkpoint.
  bool contains(std::string_view name) const;
  // Every array's name, in name order (for diagnostics and tests).
  std::vector<std::string> array_names() const;

  // Closes the file, reporting failure (the destructor closes silently).
  void close();

 private:
  Checkpoint(std::filesystem::path path, std::int64_t file, bool writable);
  template <class T>
  void put_array(std::string_view name, std::span<const T> values);
  std::int64_t require_open() const;
  void require_writable(std::string_view name) const;

  std::filesystem::path path_;
  std::int64_t file_ = -1;  // the HDF5 file identifier (hid_t)
  bool writable_ = false;
};

}  // namespace gouge::output
