#pragma once
// The analysis file of a run, RUN_DIR/analysis.h5 (tools/analysis/README.md
// has its layout), and the external link that makes it /analysis of run.h5.
//
// The file is built under a temporary name and renamed into place by commit()
// (atomic_replace.hpp), so a killed analysis leaves the previous analysis
// whole. run.h5 itself is only touched by link_analysis, which adds one link
// the first time and nothing afterwards: the run's data is never rewritten.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace gouge::output {

class AnalysisFile {
 public:
  static constexpr std::string_view format_name = "gouge-analysis";
  static constexpr std::int64_t format_version = 1;
  static constexpr std::string_view file_name = "analysis.h5";

  // Starts RUN_DIR/analysis.h5.partial with the group /analysis and its format
  // attributes.
  explicit AnalysisFile(const std::filesystem::path& run_directory);
  AnalysisFile(AnalysisFile&&) noexcept;
  AnalysisFile& operator=(AnalysisFile&&) noexcept;
  // Without commit(): removes the temporary, leaving the old analysis.
  ~AnalysisFile();

  // Paths are relative to /analysis ("slips/start_time"); groups on the way
  // are created. columns == 0: a 1-D dataset of values.size() rows; else a
  // rows × columns array, row major.
  void write(const std::string& path, std::span<const double> values, std::size_t columns = 0);
  void write(const std::string& path, std::span<const std::int64_t> values,
             std::size_t columns = 0);
  // Attributes of the group at `group` ("" for /analysis itself).
  void attribute(const std::string& group, const std::string& name, double value);
  void attribute(const std::string& group, const std::string& name, std::int64_t value);
  void attribute(const std::string& group, const std::string& name, std::string_view value);

  // Closes, makes durable and renames onto RUN_DIR/analysis.h5.
  void commit();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Adds /analysis to RUN_DIR/run.h5 as an external link to analysis.h5 (if it
// is not there yet). Throws OutputError when run.h5 does not open for writing
// (a run still writing it holds its lock).
void link_analysis(const std::filesystem::path& run_directory);

}  // namespace gouge::output
