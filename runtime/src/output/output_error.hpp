#pragma once
// The one exception type of the output layer. It names the file and says what
// is wrong with it in words a user can act on; the command line maps it to
// exit code 2 (bad input), as opposed to a bug.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace gouge::output {

class OutputError : public std::runtime_error {
 public:
  OutputError(const std::filesystem::path& path, const std::string& problem);

  const std::filesystem::path& path() const noexcept { return path_; }
  // The message without the path in front.
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::filesystem::path path_;
  std::string problem_;
};

}  // namespace gouge::output
