#include "output/output_error.hpp"

namespace gouge::output {

OutputError::OutputError(const std::filesystem::path& path, const std::string& problem)
    : std::runtime_error(path.string() + ": " + problem), path_(path), problem_(problem) {}

}  // namespace gouge::output
