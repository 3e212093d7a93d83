#pragma once
// CSV particle files: a packing to start a run from, or one a tool wrote. SI units.
//
//   # comment lines and blank lines are skipped anywhere
//   id,kind,x,y,z,diameter
//   1,grain,0.0057366808069763573,0.00022745524052915719,0.00014246523697757058,0.00014999921686902764
//
// The first line that is neither blank nor a comment is the header: it names the columns, in any
// order, separated by commas (spaces around names and fields are ignored).
//   required  x, y, z (m, centre), diameter (m, > 0)
//   optional  id (integer >= 0, unique; without it ids are -1, unassigned)
//             kind (free text, e.g. grain, bottom_plate, top_plate, fragment; default "grain")
//             vx, vy, vz (m/s; also spelt velocity_x, velocity_y, velocity_z; all three or none;
//             default 0)
// Every following line is one particle with one field per column. There is no quoting: a field
// holds no comma. Numbers are read with std::from_chars, so a number written with 17 significant
// digits (%.17g) reads back to the same bits; a leading '+' is allowed, inf and nan are not.
// A line that starts with '#' (after spaces) is a comment; a '#' elsewhere is not.

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "sample/grain.hpp"

namespace gouge::sample {

// A particle file that cannot be read or written. The message names the file, the line (1 for
// the first) and the column when there is one, the offending text and what is allowed.
class ParticleFileError : public std::runtime_error {
 public:
  ParticleFileError(const std::filesystem::path& path, std::int64_t line, const std::string& column,
                    const std::string& problem);

  const std::filesystem::path& path() const noexcept { return path_; }
  std::int64_t line() const noexcept { return line_; }            // 0: the file as a whole
  const std::string& column() const noexcept { return column_; }  // empty: no one column
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::filesystem::path path_;
  std::int64_t line_;
  std::string column_;
  std::string problem_;
};

// The particles of the file, in file order. A file with a header and no particle is an error too:
// a run cannot start from it.
std::vector<Grain> read_particle_file(const std::filesystem::path& path);

// Writes `grains` in the format above, numbers as %.17g so read_particle_file gives back the same
// bits: header id,kind,x,y,z,diameter, then vx,vy,vz unless every velocity is +0. The id column
// is left out when every id is -1. Throws std::invalid_argument, naming the grain, for what the
// reader would reject (ids mixed -1 and assigned, negative or repeated ids, a kind that is empty
// or holds a comma, '#' or line break, a non-finite number, a diameter <= 0), and
// ParticleFileError when the file cannot be written.
void write_particle_file(const std::filesystem::path& path, std::span<const Grain> grains);

}  // namespace gouge::sample
