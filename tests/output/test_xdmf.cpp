// The XDMF sidecar: well-formed XML, one Polyvertex grid per snapshot, and
// every DataItem pointing at a dataset whose shape and type agree with what
// the DataItem says, checked against the HDF5 file directly.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>
#include <set>
#include <sstream>

#include "output/run_file.hpp"
#include "output/xdmf.hpp"
#include "output_test_support.hpp"
#include "xml_reader.hpp"

namespace gouge::output {
namespace {

namespace fs = std::filesystem;
using testing::make_snapshot;
using testing::ScratchDirectory;
using testing::XmlElement;
using testing::XmlReader;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string trimmed(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t\n");
  const size_t end = text.find_last_not_of(" \t\n");
  return begin == std::string::npos ? "" : text.substr(begin, end - begin + 1);
}

std::vector<hsize_t> parse_dimensions(const std::string& text) {
  std::vector<hsize_t> dimensions;
  std::istringstream in(text);
  hsize_t value = 0;
  while (in >> value)
    dimensions.push_back(value);
  return dimensions;
}

// Opens the dataset a DataItem refers to and checks that it is what the
// DataItem claims; returns its first dimension.
hsize_t check_data_item(const XmlElement& item, const fs::path& directory) {
  EXPECT_EQ(item.attribute("Format"), "HDF");
  const std::string reference = trimmed(item.text);
  const size_t colon = reference.find(':');
  EXPECT_NE(colon, std::string::npos) << reference;
  const fs::path file = directory / reference.substr(0, colon);
  const std::string dataset_path = reference.substr(colon + 1);

  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(h5, 0) << "cannot open " << file;
  const hid_t dataset = H5Dopen2(h5, dataset_path.c_str(), H5P_DEFAULT);
  EXPECT_GE(dataset, 0) << "no dataset " << dataset_path << " in " << file;
  const hid_t space = H5Dget_space(dataset);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> shape(static_cast<size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space, shape.data(), nullptr);
  EXPECT_EQ(parse_dimensions(item.attribute("Dimensions")), shape) << reference;

  const hid_t type = H5Dget_type(dataset);
  const std::string number_type = item.attribute("DataType");
  if (H5Tget_class(type) == H5T_FLOAT) {
    EXPECT_EQ(number_type, "Float") << reference;
  } else {
    EXPECT_EQ(H5Tget_class(type), H5T_INTEGER) << reference;
    EXPECT_EQ(number_type, "Int") << reference;
    EXPECT_NE(H5Tget_sign(type), H5T_SGN_NONE) << reference;
  }
  EXPECT_EQ(item.attribute("Precision"), std::to_string(H5Tget_size(type))) << reference;
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(dataset);
  H5Fclose(h5);
  return shape.empty() ? 0 : shape[0];
}

TEST(Xdmf, EverySnapshotIsAPolyvertexGridReferringToItsDatasets) {
  ScratchDirectory scratch;
  RunFile run = RunFile::create(scratch.path(), RunFileSettings{});
  run.write_snapshot(make_snapshot(300, 500, 1, 0.1, 10).view());
  run.write_snapshot(SnapshotView{});  // no particles: left out of the XDMF
  testing::SnapshotData sparse = make_snapshot(50, 0, 2, 0.3, 30);
  SnapshotView view;
  view.time = sparse.time;
  view.step = sparse.step;
  view.id = sparse.id;
  view.position.interleaved = sparse.position;
  view.radius = sparse.radius;
  view.octahedral_stress = sparse.octahedral_stress;
  run.write_snapshot(view);

  const std::unique_ptr<XmlElement> root = XmlReader::parse(read_text(run.xdmf_path()));
  EXPECT_EQ(root->name, "Xdmf");
  EXPECT_EQ(root->attribute("Version"), "3.0");
  const XmlElement& collection = root->one("Domain").one("Grid");
  EXPECT_EQ(collection.attribute("GridType"), "Collection");
  EXPECT_EQ(collection.attribute("CollectionType"), "Temporal");
  const std::vector<const XmlElement*> grids = collection.all("Grid");
  ASSERT_EQ(grids.size(), 2u);

  const std::vector<std::pair<size_t, double>> expected = {{300, 0.1}, {50, 0.3}};
  const std::vector<std::set<std::string>> expected_attributes = {
      {"id", "radius", "velocity", "generation", "strength", "octahedral_stress",
       "potential_energy", "material"},
      {"id", "radius", "octahedral_stress"}};
  for (size_t g = 0; g < grids.size(); ++g) {
    const XmlElement& grid = *grids[g];
    EXPECT_EQ(grid.attribute("GridType"), "Uniform");
    EXPECT_EQ(std::stod(grid.one("Time").attribute("Value")), expected[g].second);
    const XmlElement& topology = grid.one("Topology");
    EXPECT_EQ(topology.attribute("TopologyType"), "Polyvertex");
    EXPECT_EQ(topology.attribute("NumberOfElements"), std::to_string(expected[g].first));
    EXPECT_EQ(topology.attribute("NodesPerElement"), "1");
    // Connectivity: the first n of /xdmf/vertex_index, which must be 0…n−1.
    const XmlElement& slab = topology.one("DataItem");
    EXPECT_EQ(slab.attribute("ItemType"), "HyperSlab");
    EXPECT_EQ(slab.attribute("Dimensions"), std::to_string(expected[g].first));
    const std::vector<const XmlElement*> slab_items = slab.all("DataItem");
    ASSERT_EQ(slab_items.size(), 2u);
    EXPECT_EQ(slab_items[0]->attribute("Format"), "XML");
    EXPECT_EQ(slab_items[0]->attribute("Dimensions"), "3 1");
    EXPECT_EQ(trimmed(slab_items[0]->text), "0 1 " + std::to_string(expected[g].first));
    EXPECT_EQ(trimmed(slab_items[1]->text), "run.h5:/xdmf/vertex_index");
    EXPECT_GE(check_data_item(*slab_items[1], scratch.path()), expected[g].first);
    const XmlElement& geometry = grid.one("Geometry");
    EXPECT_EQ(geometry.attribute("GeometryType"), "XYZ");
    const XmlElement& points = geometry.one("DataItem");
    EXPECT_EQ(points.attribute("Dimensions"), std::to_string(expected[g].first) + " 3");
    EXPECT_EQ(check_data_item(points, scratch.path()), expected[g].first);
    EXPECT_NE(trimmed(points.text).find("/position"), std::string::npos);

    std::set<std::string> names;
    for (const XmlElement* attribute : grid.all("Attribute")) {
      const std::string& name = attribute->attribute("Name");
      names.insert(name);
      EXPECT_EQ(attribute->attribute("Center"), "Node");
      const XmlElement& item = attribute->one("DataItem");
      EXPECT_EQ(check_data_item(item, scratch.path()), expected[g].first) << name;
      const bool vector = parse_dimensions(item.attribute("Dimensions")).size() == 2;
      EXPECT_EQ(attribute->attribute("AttributeType"), vector ? "Vector" : "Scalar") << name;
      // The attribute's name is the dataset's name (one name everywhere).
      EXPECT_TRUE(trimmed(item.text).ends_with("/" + name)) << item.text;
    }
    EXPECT_EQ(names, expected_attributes[g]);
  }
  // The vertex index holds 0, 1, 2, … as long as the largest snapshot.
  const hid_t h5 = H5Fopen(run.hdf5_path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t dataset = H5Dopen2(h5, "/xdmf/vertex_index", H5P_DEFAULT);
  std::vector<std::int32_t> indices(300, -1);
  const hid_t file_space = H5Dget_space(dataset);
  EXPECT_EQ(H5Sget_simple_extent_npoints(file_space), 300);
  H5Dread(dataset, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, indices.data());
  for (size_t k = 0; k < indices.size(); ++k)
    EXPECT_EQ(indices[k], static_cast<std::int32_t>(k));
  H5Sclose(file_space);
  H5Dclose(dataset);
  H5Fclose(h5);
}

TEST(Xdmf, RewrittenWhenSnapshotsAreRemoved) {
  ScratchDirectory scratch;
  RunFile run = RunFile::create(scratch.path(), RunFileSettings{});
  run.write_snapshot(make_snapshot(5, 0, 1, 0.1, 10).view());
  run.write_snapshot(make_snapshot(5, 0, 2, 0.2, 20).view());
  run.remove_snapshots_after(10);
  const std::unique_ptr<XmlElement> root = XmlReader::parse(read_text(run.xdmf_path()));
  EXPECT_EQ(root->one("Domain").one("Grid").all("Grid").size(), 1u);
  EXPECT_FALSE(fs::exists(scratch.path() / "run.xmf.tmp"));
}

TEST(Xdmf, TimesAreWrittenToRoundTrip) {
  SnapshotSummary summary;
  summary.index = 1;
  summary.particles = 1;
  summary.time = 0.1 + 0.2;  // 0.30000000000000004
  summary.particle_arrays = {"id", "position", "radius"};
  const std::unique_ptr<XmlElement> root =
      XmlReader::parse(xdmf_document("run.h5", std::span(&summary, 1), 1));
  const std::string value =
      root->one("Domain").one("Grid").one("Grid").one("Time").attribute("Value");
  EXPECT_EQ(std::stod(value), summary.time);
}

TEST(Xdmf, TheTestsXmlReaderRejectsMalformedDocuments) {
  EXPECT_THROW(XmlReader::parse("<a><b></a>"), std::runtime_error);
  EXPECT_THROW(XmlReader::parse("<a x=\"1\" x=\"2\"/>"), std::runtime_error);
  EXPECT_THROW(XmlReader::parse("<a>"), std::runtime_error);
  EXPECT_THROW(XmlReader::parse("<a/><b/>"), std::runtime_error);
  EXPECT_NO_THROW(XmlReader::parse("<?xml version=\"1.0\"?><!DOCTYPE a [] ><a>x &amp; y</a>"));
}

TEST(Xdmf, PythonsXmlParserAcceptsIt) {
  const std::optional<std::string> python = testing::find_python("xml.dom.minidom");
  if (!python) GTEST_SKIP() << "no python3 found; the C++ XML reader checked it above";
  ScratchDirectory scratch;
  RunFile run = RunFile::create(scratch.path(), RunFileSettings{});
  run.write_snapshot(make_snapshot(20, 10, 1).view());
  const testing::CommandResult result = testing::run_command(
      *python +
          " -c 'import sys, xml.dom.minidom; d = xml.dom.minidom.parse(sys.argv[1]); "
          "print(len(d.getElementsByTagName(\"DataItem\")))' " +
          run.xdmf_path().string(),
      scratch.path() / "python.out");
  EXPECT_EQ(result.status, 0) << result.output;
  // Topology (a slab of two) + geometry + 8 attributes.
  EXPECT_EQ(trimmed(result.output), "12") << result.output;
}

}  // namespace
}  // namespace gouge::output
