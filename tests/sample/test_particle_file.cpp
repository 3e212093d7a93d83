// CSV particle files: the shear8k packing, exact round trips, the accepted variations of the
// format, and an error naming line and column for every way a file can be wrong.

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sample/particle_file.hpp"
#include "sample_test_support.hpp"

namespace gouge::sample {
namespace {

using testing::bits;
using testing::contains;
using testing::same_bits;
using testing::TemporaryDirectory;

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ParticleFile, Shear8kReads) {
  const std::vector<Grain> grains = read_particle_file(GOUGE_SHEAR8K_CSV);
  ASSERT_EQ(grains.size(), 8726u);
  std::map<std::string, int> kinds;
  std::set<std::int64_t> ids;
  for (const Grain& grain : grains) {
    ++kinds[grain.kind];
    ids.insert(grain.id);
    EXPECT_GT(grain.diameter, 0.0);
    EXPECT_EQ(grain.velocity, Eigen::Vector3d::Zero());
  }
  EXPECT_EQ(kinds, (std::map<std::string, int>{
                       {"grain", 7996}, {"bottom_plate", 365}, {"top_plate", 365}}));
  EXPECT_EQ(ids.size(), 8726u);
  // The first row, as the compiler reads its literals (correctly rounded, like from_chars must).
  EXPECT_EQ(grains[0].id, 1);
  EXPECT_EQ(grains[0].kind, "grain");
  EXPECT_EQ(bits(grains[0].position.x()), bits(0.0057366808069763573));
  EXPECT_EQ(bits(grains[0].position.y()), bits(0.00022745524052915719));
  EXPECT_EQ(bits(grains[0].position.z()), bits(0.00014246523697757058));
  EXPECT_EQ(bits(grains[0].diameter), bits(0.00014999921686902764));
}

// Written back, shear8k is the same bytes (it was written with %.17g), and reads back the same
// bits.
TEST(ParticleFile, Shear8kRoundTripIsExact) {
  const TemporaryDirectory directory;
  const std::vector<Grain> grains = read_particle_file(GOUGE_SHEAR8K_CSV);
  const auto path = directory.path() / "copy.csv";
  write_particle_file(path, grains);
  EXPECT_EQ(file_text(path), file_text(GOUGE_SHEAR8K_CSV));
  const std::vector<Grain> again = read_particle_file(path);
  ASSERT_EQ(again.size(), grains.size());
  for (std::size_t i = 0; i < grains.size(); ++i)
    ASSERT_TRUE(same_bits(grains[i], again[i])) << i;
}

// Doubles of every magnitude, random bits, -0, velocities: all come back bit for bit.
TEST(ParticleFile, RoundTripOfAwkwardNumbersIsExact) {
  const TemporaryDirectory directory;
  std::vector<Grain> grains;
  std::mt19937_64 random(3);
  auto random_double = [&] {
    for (;;) {
      const std::uint64_t word = random();
      double value = 0.0;
      std::memcpy(&value, &word, sizeof value);
      if (std::isnormal(value)) return value;
    }
  };
  const std::vector<double> special = {0.1,
                                       1.0 / 3.0,
                                       -0.0,
                                       1e-300,
                                       1.7976931348623157e308,
                                       2.2250738585072014e-308,
                                       123456789012345678.0};
  for (std::size_t i = 0; i < 500; ++i) {
    Grain grain;
    grain.id = static_cast<std::int64_t>(1000 - i);
    grain.kind = i % 3 == 0 ? "fragment" : "grain";
    for (int axis = 0; axis < 3; ++axis) {
      grain.position[axis] = i < special.size() ? special[i] : random_double();
      grain.velocity[axis] = random_double();
    }
    grain.diameter = std::abs(random_double());
    grains.push_back(grain);
  }
  const auto path = directory.path() / "awkward.csv";
  write_particle_file(path, grains);
  EXPECT_TRUE(file_text(path).starts_with("id,kind,x,y,z,diameter,vx,vy,vz\n"));
  const std::vector<Grain> again = read_particle_file(path);
  ASSERT_EQ(again.size(), grains.size());
  for (std::size_t i = 0; i < grains.size(); ++i)
    ASSERT_TRUE(same_bits(grains[i], again[i])) << i;
}

// Unassigned ids and zero velocities leave their columns out, and read back as -1 and 0.
TEST(ParticleFile, OptionalColumnsLeftOutWhenUnused) {
  const TemporaryDirectory directory;
  Grain grain;
  grain.position = {1e-3, 2e-3, 3e-3};
  grain.diameter = 1e-4;
  const auto path = directory.path() / "plain.csv";
  write_particle_file(path, std::vector<Grain>{grain});
  EXPECT_EQ(file_text(path),
            "kind,x,y,z,diameter\ngrain,0.001,0.002,0.0030000000000000001,0.0001\n");
  EXPECT_TRUE(same_bits(read_particle_file(path).at(0), grain));
}

// Any column order, aliases, spaces, CRLF, comments, blank lines, a byte order mark, a '+'.
TEST(ParticleFile, AcceptedVariations) {
  const TemporaryDirectory directory;
  const auto path = directory.write("variations.csv",
                                    "\xEF\xBB\xBF# made by hand\r\n"
                                    "\r\n"
                                    " diameter , velocity_z,z, y,x ,velocity_x,velocity_y, kind\r\n"
                                    "1e-4, -2, 3e-3, +2e-3, 1e-3, 5, 6, top_plate\r\n"
                                    "   # a comment between rows\n"
                                    "\n"
                                    "2E-4,0,0,0,0,0,0,grain");
  const std::vector<Grain> grains = read_particle_file(path);
  ASSERT_EQ(grains.size(), 2u);
  EXPECT_EQ(grains[0].diameter, 1e-4);
  EXPECT_EQ(grains[0].position, Eigen::Vector3d(1e-3, 2e-3, 3e-3));
  EXPECT_EQ(grains[0].velocity, Eigen::Vector3d(5, 6, -2));
  EXPECT_EQ(grains[0].kind, "top_plate");
  EXPECT_EQ(grains[0].id, -1);
  EXPECT_EQ(grains[1].diameter, 2e-4);
  EXPECT_EQ(grains[1].kind, "grain");

  // Without a kind column every particle is a grain.
  const auto minimal = directory.write("minimal.csv", "x,y,z,diameter\n0,0,0,1e-4\n");
  EXPECT_EQ(read_particle_file(minimal).at(0).kind, "grain");
}

struct BadFile {
  const char* name;
  const char* content;
  int line;            // 0: no line in the message
  const char* column;  // "": no column in the message
  const char* text;    // what else the message must contain (the bad text, the rule)
};

void PrintTo(const BadFile& bad, std::ostream* out) {
  *out << bad.name;
}

class ParticleFileErrors : public ::testing::TestWithParam<BadFile> {};

TEST_P(ParticleFileErrors, MessageNamesFileLineColumnAndText) {
  const BadFile& bad = GetParam();
  const TemporaryDirectory directory;
  const auto path = directory.write(std::string(bad.name) + ".csv", bad.content);
  try {
    read_particle_file(path);
    FAIL() << "no ParticleFileError";
  } catch (const ParticleFileError& error) {
    const std::string message = error.what();
    EXPECT_TRUE(contains(message, path.string())) << message;
    EXPECT_EQ(error.path(), path);
    EXPECT_EQ(error.line(), bad.line) << message;
    if (bad.line > 0) {
      EXPECT_TRUE(contains(message, "line " + std::to_string(bad.line) + ",") ||
                  contains(message, "line " + std::to_string(bad.line) + ":"))
          << message;
    }
    EXPECT_EQ(error.column(), bad.column) << message;
    if (*bad.column != '\0') {
      EXPECT_TRUE(contains(message, std::string("column '") + bad.column + "'")) << message;
    }
    EXPECT_TRUE(contains(message, bad.text)) << message;
  }
}

const char* const header = "id,kind,x,y,z,diameter\n";
const char* const row = "1,grain,0,0,0,1e-4";

std::string rows(std::initializer_list<std::string> lines) {
  std::string text = header;
  for (const std::string& line : lines)
    text += line + "\n";
  return text;
}

// Stored so the const char* of the table stay valid.
const std::vector<std::string> contents = {
    rows({row, "2,grain,0,abc,0,1e-4"}),                       // 0 non-numeric
    rows({row, "2,grain,0,0,inf,1e-4"}),                       // 1 infinite
    rows({row, "2,grain,nan,0,0,1e-4"}),                       // 2 nan
    rows({row, "2,grain,1e999,0,0,1e-4"}),                     // 3 out of range
    rows({"2,grain,0,0,0,0"}),                                 // 4 zero diameter
    rows({row, "2,grain,0,0,0,1e-4", "3,grain,0,0,0,-1e-4"}),  // 5 negative diameter
    rows({row, "# comment", row}),        // 6 duplicate id (line 4 repeats line 2)
    rows({"1.5,grain,0,0,0,1e-4"}),       // 7 non-integer id
    rows({"-2,grain,0,0,0,1e-4"}),        // 8 negative id
    rows({"1,,0,0,0,1e-4"}),              // 9 empty kind
    rows({row, "2,grain,0,0,0"}),         // 10 too few fields
    rows({row, "2,grain,0,0,0,1e-4,7"}),  // 11 too many fields
    rows({"1,grain,0,0,0,1e-4 m"}),       // 12 a unit after the number
    rows({"1,grain,0,0,0,1.0e-4.5"}),     // 13 trailing garbage
};

INSTANTIATE_TEST_SUITE_P(
    EveryCase, ParticleFileErrors,
    ::testing::Values(
        BadFile{"empty", "", 0, "", "empty file"},
        BadFile{"only_comments", "# nothing\n\n   \n", 0, "", "empty file"},
        BadFile{"header_only", "# x\nid,kind,x,y,z,diameter\n", 2, "", "no particle"},
        BadFile{"missing_column", "id,kind,x,y,z\n1,grain,0,0,0\n", 1, "diameter",
                "no column 'diameter'"},
        BadFile{"unknown_column", "id,kind,x,y,z,diameter,mass\n", 1, "mass",
                "unknown column 'mass'"},
        BadFile{"duplicate_column", "\nx,y,z,diameter,x\n", 2, "x", "appears twice"},
        BadFile{"alias_column", "x,y,z,diameter,vx,vy,vz,velocity_x\n", 1, "velocity_x",
                "same as 'vx'"},
        BadFile{"empty_column_name", "x,y,z,diameter,\n", 1, "", "no name"},
        BadFile{"partial_velocity", "x,y,z,diameter,vx\n", 1, "vy", "all three"},
        BadFile{"not_a_number", contents[0].c_str(), 3, "y", "'abc' is not a number"},
        BadFile{"infinite", contents[1].c_str(), 3, "z", "'inf' is not a finite number"},
        BadFile{"nan", contents[2].c_str(), 3, "x", "'nan' is not a finite number"},
        BadFile{"out_of_range", contents[3].c_str(), 3, "x", "'1e999' is out of the range"},
        BadFile{"zero_diameter", contents[4].c_str(), 2, "diameter", "'0' is not > 0"},
        BadFile{"negative_diameter", contents[5].c_str(), 4, "diameter", "'-1e-4' is not > 0"},
        BadFile{"duplicate_id", contents[6].c_str(), 4, "id", "id 1 is already used on line 2"},
        BadFile{"fractional_id", contents[7].c_str(), 2, "id", "'1.5' is not an id"},
        BadFile{"negative_id", contents[8].c_str(), 2, "id", "'-2' is negative"},
        BadFile{"empty_kind", contents[9].c_str(), 2, "kind", "empty kind"},
        BadFile{"too_few_fields", contents[10].c_str(), 3, "diameter",
                "5 fields, but the header (line 1) names 6 columns"},
        BadFile{"too_many_fields", contents[11].c_str(), 3, "",
                "7 fields, but the header (line 1) names 6 columns (id,kind,x,y,z,diameter)"},
        BadFile{"unit_after_number", contents[12].c_str(), 2, "diameter",
                "'1e-4 m' is not a number"},
        BadFile{"alias_bad_value",
                "x,y,z,diameter,velocity_x,velocity_y,velocity_z\n0,0,0,1e-4,fast,0,0\n", 2,
                "velocity_x", "'fast' is not a number; write a decimal number in m/s"},
        BadFile{"trailing_garbage", contents[13].c_str(), 2, "diameter", "'1.0e-4.5'"}),
    [](const ::testing::TestParamInfo<BadFile>& param) { return std::string(param.param.name); });

TEST(ParticleFile, MissingFileAndDirectory) {
  const TemporaryDirectory directory;
  const auto missing = directory.path() / "nowhere.csv";
  try {
    read_particle_file(missing);
    FAIL() << "no ParticleFileError";
  } catch (const ParticleFileError& error) {
    EXPECT_TRUE(contains(error.what(), missing.string())) << error.what();
    EXPECT_TRUE(contains(error.what(), "no such file")) << error.what();
  }
  try {
    read_particle_file(directory.path());
    FAIL() << "no ParticleFileError";
  } catch (const ParticleFileError& error) {
    EXPECT_TRUE(contains(error.what(), "is a directory")) << error.what();
  }
}

// The writer refuses what the reader would reject, so every written file reads back.
TEST(ParticleFile, WriterRefusesUnreadableGrains) {
  const TemporaryDirectory directory;
  const auto path = directory.path() / "refused.csv";
  Grain good;
  good.diameter = 1e-4;
  good.id = 1;
  auto refused = [&](auto change) {
    std::vector<Grain> grains = {good, good};
    grains[1].id = 2;
    change(grains[1]);
    try {
      write_particle_file(path, grains);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_TRUE(contains(refused([](Grain& g) { g.kind = "a,b"; }), "grain 1"));
  EXPECT_TRUE(contains(refused([](Grain& g) { g.kind = ""; }), "kind ''"));
  EXPECT_TRUE(contains(refused([](Grain& g) { g.kind = " grain"; }), "kind ' grain'"));
  EXPECT_TRUE(contains(refused([](Grain& g) { g.id = 1; }), "id 1 is used twice"));
  EXPECT_TRUE(contains(refused([](Grain& g) { g.id = -1; }), "id -1"));
  EXPECT_TRUE(contains(refused([](Grain& g) { g.diameter = 0.0; }), "diameter 0 m"));
  EXPECT_TRUE(contains(refused([](Grain& g) { g.velocity.y() = NAN; }), "finite"));

  try {
    write_particle_file(directory.path() / "no" / "such" / "dir.csv", std::vector<Grain>{good});
    FAIL() << "no ParticleFileError";
  } catch (const ParticleFileError& error) {
    EXPECT_TRUE(contains(error.what(), "cannot be opened for writing")) << error.what();
  }
}

}  // namespace
}  // namespace gouge::sample
