#pragma once
// The output of one run: RUN_DIR/run.h5 and its XDMF sidecar RUN_DIR/run.xmf.
//
//   /                    attributes format = "gouge-run", format_version,
//                        config (the run's resolved TOML, verbatim)
//   /series/<column>     1-D float64, one row per sample; /series carries the
//                        attribute columns (their names, in order)
//   /snapshots/000001/   per particle: id, position [n,3], radius,
//                        velocity [n,3], generation, strength,
//                        octahedral_stress, potential_energy, material;
//                        per contact: pair [m,2] (particle ids),
//                        normal_force [m], tangential_force [m,3] or [m];
//                        attributes time, step, particles, contacts
//   /events/breakage/    parallel datasets, one row per broken grain: time,
//                        step, parent_id, parent_diameter, q, strength,
//                        fragment_ids [k,4], position [k,3]
//   /xdmf/vertex_index   0, 1, 2, …: the XDMF topology's connectivity
//                        (xdmf.hpp says why)
//
// Names are the same in memory, in HDF5 and in ParaView. Everything takes
// plain arrays (spans), not the kernel's types, so the analysis tools use this
// too.
//
// Crash safety: rows and events are buffered in memory and reach the file
// only in flush(), which ends with H5Fflush. Between flushes the file on disk
// is the one of the last flush, so a process killed between flushes leaves
// exactly what it had flushed. HDF5 1.10 without SWMR has no journal: a kill
// in the middle of a flush can damage the file. Measured with a writer that
// does nothing but flush, killed at random: 9 of 400 files damaged, 5 with a
// column that no longer reads (an OutputError) and 4 with zeros in the rows
// of the interrupted flush (rows a resume cuts away, as they follow the last
// checkpoint if the runtime flushes before checkpointing). A flush takes about
// 0.2 ms; a run that flushes every few seconds is inside one for under 0.01%
// of its time, which is then the order of the risk per kill.
// A snapshot is written and flushed at once.
//
// Resume: reopen with Access::append, then rewind() to the checkpoint's row
// count, event count and step, so that what the resumed run writes continues
// what was there without duplicates.
//
// Not thread-safe (neither is Debian's HDF5): use one RunFile from one thread.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gouge::output {

// The series columns of a gouge run, in order (DESIGN §4 plus the energy
// budget).
std::vector<std::string> default_series_columns();

struct RunFileSettings {
  std::vector<std::string> series_columns = default_series_columns();
  std::string config;  // stored verbatim in the root attribute "config"
  // Rows per chunk of each series column and of the event datasets; also how
  // many rows append_row buffers before it flushes by itself.
  std::size_t chunk_rows = 4096;
  // Deflate level of snapshot arrays (shuffle filter in front); 0 stores them
  // uncompressed. The series and events are never compressed: they are
  // appended in pieces, and HDF5 rewrites a compressed chunk that grows at a
  // new place and reuses the old place before the metadata pointing to it is
  // on disk, so a kill during a flush then destroys data flushed long before
  // (measured: 118 of 200 kills during busy flushing left an unreadable
  // column, against 3 of 200 uncompressed; never reusing space instead made a
  // 10 MB series 600 MB). Compression would save about 20% of a series that
  // is about 10 MB for a paper-length run.
  int snapshot_compression_level = 4;
  // Refuse (false) or replace (true) an existing run.h5.
  bool overwrite = false;
};

enum class Access { read_only, append };

// A per-particle 3-vector, given either interleaved (x0 y0 z0 x1 …, 3n values)
// or as three component arrays (the kernel's structure of arrays); leave the
// other form empty.
struct VectorField {
  std::span<const double> interleaved;
  std::span<const double> x, y, z;
};

// One snapshot to write. The particle count is id.size(); id, position and
// radius are required. Every other array has one value (or vector) per
// particle or contact, or is left empty to leave it out of the snapshot.
struct SnapshotView {
  double time = 0.0;
  std::int64_t step = 0;
  // Per particle.
  std::span<const std::int64_t> id;
  VectorField position;                       // m
  std::span<const double> radius;             // m
  VectorField velocity;                       // m/s
  std::span<const std::int32_t> generation;   // 0 for original grains, parent's + 1 for fragments
  std::span<const double> strength;           // Pa, q0
  std::span<const double> octahedral_stress;  // Pa, q
  std::span<const double> potential_energy;   // J, half of its contacts' elastic energy
  std::span<const std::int32_t> material;
  // Per contact; the contact count is pair.size() / 2.
  std::span<const std::int64_t> pair;        // id_i id_j, interleaved
  std::span<const double> normal_force;      // N
  std::span<const double> tangential_force;  // N; tangential_components per contact
  int tangential_components = 3;             // 3 (a vector) or 1 (its magnitude)
};

// A snapshot read back; vectors are interleaved. Arrays the snapshot left out
// are empty.
struct Snapshot {
  int index = 0;
  double time = 0.0;
  std::int64_t step = 0;
  std::vector<std::int64_t> id;
  std::vector<double> position, radius, velocity;
  std::vector<std::int32_t> generation;
  std::vector<double> strength, octahedral_stress, potential_energy;
  std::vector<std::int32_t> material;
  std::vector<std::int64_t> pair;
  std::vector<double> normal_force, tangential_force;
  int tangential_components = 3;
};

// What the file holds of one snapshot, without its data (the XDMF is written
// from these).
struct SnapshotSummary {
  int index = 0;  // the NNNNNN of /snapshots/NNNNNN, from 1
  double time = 0.0;
  std::int64_t step = 0;
  std::size_t particles = 0;
  std::size_t contacts = 0;
  std::vector<std::string> particle_arrays;  // the per-particle datasets present
  std::vector<std::string> contact_arrays;
  int tangential_components = 3;
};

struct BreakageEvent {
  double time = 0.0;
  std::int64_t step = 0;
  std::int64_t parent_id = -1;
  double parent_diameter = 0.0;  // m
  double q = 0.0;                // Pa, octahedral shear stress at breakage
  double strength = 0.0;         // Pa, the parent's q0
  std::array<std::int64_t, 4> fragment_ids{};
  std::array<double, 3> position{};  // the parent's centre
};

class RunFile {
 public:
  static constexpr std::string_view format_name = "gouge-run";
  static constexpr std::int64_t format_version = 1;

  // Creates run_directory (if needed) and run.h5 in it, with empty series,
  // snapshots and events, and an XDMF file with no snapshots yet.
  static RunFile create(const std::filesystem::path& run_directory,
                        const RunFileSettings& settings);
  // Opens run_directory/run.h5: read_only for analysis, append to resume.
  // Throws OutputError (naming the file and what is wrong) for a missing,
  // empty, truncated, locked or foreign file.
  static RunFile open(const std::filesystem::path& run_directory, Access access);

  RunFile(RunFile&& other) noexcept;
  RunFile& operator=(RunFile&& other) noexcept;
  // Flushes what is buffered (errors are swallowed here; call close() to see
  // them).
  ~RunFile();

  const std::filesystem::path& hdf5_path() const;
  const std::filesystem::path& xdmf_path() const;
  const std::vector<std::string>& series_columns() const;
  std::string config() const;
  bool writable() const;

  // Series. append_row takes one value per column, in series_columns() order;
  // it buffers, and flushes by itself when a chunk's worth of rows is waiting.
  void append_row(std::span<const double> row);
  std::size_t series_rows() const;  // written and buffered
  // One column, written and buffered rows.
  std::vector<double> read_series(std::string_view column) const;
  void truncate_series(std::size_t rows);

  // Breakage events, buffered like the series.
  void append_breakage(const BreakageEvent& event);
  std::size_t breakage_events() const;
  std::vector<BreakageEvent> read_breakage_events() const;
  void truncate_breakage_events(std::size_t count);

  // Snapshots. write_snapshot stores /snapshots/NNNNNN (the next index),
  // rewrites run.xmf and flushes; it returns the index.
  int write_snapshot(const SnapshotView& snapshot);
  const std::vector<SnapshotSummary>& snapshots() const;
  Snapshot read_snapshot(int index) const;
  // Removes the snapshots taken after `step` (their space in the file is not
  // reclaimed: HDF5 1.10 does not shrink files).
  void remove_snapshots_after(std::int64_t step);

  // Resume in one call: truncate_series(series_rows),
  // truncate_breakage_events(breakage_events), remove_snapshots_after(step).
  void rewind(std::size_t series_rows, std::size_t breakage_events, std::int64_t step);

  // Writes the buffered rows and events and calls H5Fflush: after it a
  // killed process leaves a file with everything appended so far.
  void flush();
  // flush() and fsync: the same after a power cut.
  void sync();
  // Flushes and closes, reporting failure.
  void close();

 private:
  struct State;
  explicit RunFile(std::unique_ptr<State> state);
  State& state() const;
  State& writable_state() const;
  std::unique_ptr<State> state_;
};

}  // namespace gouge::output
