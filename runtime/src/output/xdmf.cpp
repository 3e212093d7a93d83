#include "output/xdmf.hpp"

#include <charconv>
#include <cstdio>
#include <sstream>

#include "output/atomic_replace.hpp"

namespace gouge::output {

namespace {

// What XDMF needs to know of a per-particle array: its number type, bytes per
// number and values per particle. It must agree with what run_file.cpp stores
// (a test compares every DataItem with its dataset).
struct ArrayKind {
  const char* number_type;
  int precision;
  int components;
};

ArrayKind kind_of(std::string_view name) {
  if (name == "id") return {"Int", 8, 1};
  if (name == "generation" || name == "material") return {"Int", 4, 1};
  if (name == "position" || name == "velocity") return {"Float", 8, 3};
  return {"Float", 8, 1};
}

std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string group_name(int index) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%06d", index);
  return buffer;
}

void data_item(std::ostringstream& out, std::string_view hdf5_reference,
               const SnapshotSummary& snapshot, std::string_view name, const char* indent) {
  const ArrayKind kind = kind_of(name);
  out << indent << "<DataItem Dimensions=\"" << snapshot.particles;
  if (kind.components > 1) out << ' ' << kind.components;
  out << "\" DataType=\"" << kind.number_type << "\" Precision=\"" << kind.precision
      << "\" Format=\"HDF\">" << hdf5_reference << ":/snapshots/" << group_name(snapshot.index)
      << '/' << name << "</DataItem>\n";
}

}  // namespace

std::string xdmf_document(std::string_view hdf5_reference,
                          std::span<const SnapshotSummary> snapshots, std::size_t vertex_count) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const SnapshotSummary& snapshot : snapshots) {
    if (snapshot.particles == 0) continue;
    out << "      <Grid Name=\"snapshot " << group_name(snapshot.index)
        << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << shortest(snapshot.time)
        << "\"/>\n"
        // One vertex cell per particle: cell k is point k, the first n of
        // 0, 1, 2, … (start 0, stride 1, count n).
        << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << snapshot.particles
        << "\" NodesPerElement=\"1\">\n"
        << "          <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << snapshot.particles
        << "\" DataType=\"Int\" Precision=\"4\">\n"
        << "            <DataItem Dimensions=\"3 1\" Format=\"XML\">0 1 " << snapshot.particles
        << "</DataItem>\n"
        << "            <DataItem Dimensions=\"" << vertex_count
        << "\" DataType=\"Int\" Precision=\"4\" Format=\"HDF\">" << hdf5_reference << ':'
        << vertex_index_dataset << "</DataItem>\n"
        << "          </DataItem>\n"
        << "        </Topology>\n"
        << "        <Geometry GeometryType=\"XYZ\">\n";
    data_item(out, hdf5_reference, snapshot, "position", "          ");
    out << "        </Geometry>\n";
    for (const std::string& name : snapshot.particle_arrays) {
      if (name == "position") continue;
      out << "        <Attribute Name=\"" << name << "\" AttributeType=\""
          << (kind_of(name).components == 3 ? "Vector" : "Scalar") << "\" Center=\"Node\">\n";
      data_item(out, hdf5_reference, snapshot, name, "          ");
      out << "        </Attribute>\n";
    }
    out << "      </Grid>\n";
  }
  out << "    </Grid>\n"
      << "  </Domain>\n"
      << "</Xdmf>\n";
  return out.str();
}

void write_xdmf(const std::filesystem::path& xdmf_path, const std::filesystem::path& hdf5_path,
                std::span<const SnapshotSummary> snapshots, std::size_t vertex_count) {
  write_file_atomically(xdmf_path,
                        xdmf_document(hdf5_path.filename().string(), snapshots, vertex_count));
}

}  // namespace gouge::output
