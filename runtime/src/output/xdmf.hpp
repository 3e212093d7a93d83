#pragma once
// The XDMF sidecar that makes ParaView (or VisIt) open a run's snapshots
// directly: a temporal collection with one Polyvertex grid per snapshot, its
// geometry the snapshot's positions and its point attributes the other
// per-particle arrays, every DataItem a reference "run.h5:/snapshots/NNNNNN/x"
// into the HDF5 file. No data is copied.
//
// The Polyvertex topology carries explicit connectivity: ParaView's XDMF 3
// readers (Xdmf3ReaderS/T, the ones it offers first for Version 3 files)
// make no cells from a Polyvertex without it, so the points would load but
// not draw. Instead of storing 0…n−1 with every snapshot, the run file keeps
// one growing dataset /xdmf/vertex_index = 0, 1, 2, … and each grid takes
// its first n entries through a HyperSlab DataItem. Checked in ParaView 5.11
// with Xdmf3ReaderS, Xdmf3ReaderT and the XDMF 2 reader: n points, n cells.

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "output/run_file.hpp"

namespace gouge::output {

// The XDMF 3 document for `snapshots`, referring to `hdf5_reference` (the HDF5
// file's path as the reader should resolve it: relative to the XDMF file's
// directory, so a run directory can be moved). Snapshots without particles
// are left out: an empty Polyvertex grid is something readers choke on.
// `vertex_count` is the length of /xdmf/vertex_index, at least the largest
// snapshot's particle count.
std::string xdmf_document(std::string_view hdf5_reference,
                          std::span<const SnapshotSummary> snapshots, std::size_t vertex_count);

// Writes xdmf_document atomically (readers never see half a file) to
// `xdmf_path`, referring to `hdf5_path` by its file name.
void write_xdmf(const std::filesystem::path& xdmf_path, const std::filesystem::path& hdf5_path,
                std::span<const SnapshotSummary> snapshots, std::size_t vertex_count);

// Where the vertex indices live in the run file.
inline constexpr const char* vertex_index_dataset = "/xdmf/vertex_index";

}  // namespace gouge::output
