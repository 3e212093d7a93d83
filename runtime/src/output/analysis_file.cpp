// The analysis file and its link from run.h5 (analysis_file.hpp).
#include "output/analysis_file.hpp"

#include <system_error>

#include "output/atomic_replace.hpp"
#include "output/hdf5_support.hpp"

namespace gouge::output {

using namespace detail;

struct AnalysisFile::State {
  std::filesystem::path final_path, temporary;
  Handle file, group;
  bool committed = false;
};

AnalysisFile::AnalysisFile(const std::filesystem::path& run_directory)
    : state_(std::make_unique<State>()) {
  silence_hdf5_errors();
  state_->final_path = run_directory / file_name;
  // Not temporary_path(): atomic_replace removes that name before it begins.
  state_->temporary = state_->final_path;
  state_->temporary += ".partial";
  state_->file = create_file(state_->temporary, /*overwrite=*/true);
  write_format(state_->file.get(), state_->temporary, format_name, format_version);
  state_->group = create_group(state_->file.get(), "analysis", state_->temporary);
  write_format(state_->group.get(), state_->temporary, format_name, format_version);
}

AnalysisFile::AnalysisFile(AnalysisFile&&) noexcept = default;
AnalysisFile& AnalysisFile::operator=(AnalysisFile&&) noexcept = default;

AnalysisFile::~AnalysisFile() {
  if (!state_ || state_->committed) return;
  state_->group.reset();
  state_->file.reset();
  std::error_code ignored;
  std::filesystem::remove(state_->temporary, ignored);
}

namespace {

// The parent group of "a/b/c" ("a/b"), created if missing, and the leaf name.
std::pair<Handle, std::string> parent_of(hid_t root, const std::string& path,
                                         const std::filesystem::path& file) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return {open_group(root, ".", file), path};
  const std::string parent = path.substr(0, slash);
  Handle group =
      link_exists(root, parent) ? open_group(root, parent, file) : create_group(root, parent, file);
  return {std::move(group), path.substr(slash + 1)};
}

template <class T>
void write_array(hid_t root, const std::string& path, std::span<const T> values,
                 std::size_t columns, const std::filesystem::path& file) {
  auto [parent, name] = parent_of(root, path, file);
  const hsize_t rows = columns == 0 ? values.size() : values.size() / columns;
  write_dataset<T>(parent.get(), name, values, rows, columns, Layout{}, file);
}

Handle group_at(hid_t root, const std::string& group, const std::filesystem::path& file) {
  if (group.empty()) return open_group(root, ".", file);
  return link_exists(root, group) ? open_group(root, group, file) : create_group(root, group, file);
}

}  // namespace

void AnalysisFile::write(const std::string& path, std::span<const double> values,
                         std::size_t columns) {
  write_array(state_->group.get(), path, values, columns, state_->temporary);
}

void AnalysisFile::write(const std::string& path, std::span<const std::int64_t> values,
                         std::size_t columns) {
  write_array(state_->group.get(), path, values, columns, state_->temporary);
}

void AnalysisFile::attribute(const std::string& group, const std::string& name, double value) {
  Handle object = group_at(state_->group.get(), group, state_->temporary);
  write_scalar_attribute(object.get(), name, value, state_->temporary);
}

void AnalysisFile::attribute(const std::string& group, const std::string& name,
                             std::int64_t value) {
  Handle object = group_at(state_->group.get(), group, state_->temporary);
  write_scalar_attribute(object.get(), name, value, state_->temporary);
}

void AnalysisFile::attribute(const std::string& group, const std::string& name,
                             std::string_view value) {
  Handle object = group_at(state_->group.get(), group, state_->temporary);
  write_string_attribute(object.get(), name, value, state_->temporary);
}

void AnalysisFile::commit() {
  State& state = *state_;
  state.group.reset();
  checked(state.file.close(), state.temporary, "closing the analysis file");
  // atomic_replace wants to create the temporary itself; the file is complete
  // already, so the callback only moves it to the name it expects.
  atomic_replace(state.final_path, [&](const std::filesystem::path& temporary) {
    if (temporary != state.temporary) std::filesystem::rename(state.temporary, temporary);
  });
  state.committed = true;
}

void link_analysis(const std::filesystem::path& run_directory) {
  silence_hdf5_errors();
  const std::filesystem::path run_path = run_directory / "run.h5";
  {
    // Looked for read-only first: opening for writing rewrites the superblock even when
    // nothing is added, and the run file should change only when it must.
    Handle reader = open_file(run_path, /*writable=*/false);
    if (link_exists(reader.get(), "analysis")) return;
  }
  Handle file = open_file(run_path, /*writable=*/true);
  checked(H5Lcreate_external(std::string(AnalysisFile::file_name).c_str(), "/analysis", file.get(),
                             "analysis", H5P_DEFAULT, H5P_DEFAULT),
          run_path, "linking /analysis to analysis.h5");
  checked(file.close(), run_path, "closing the run file after linking the analysis");
}

}  // namespace gouge::output
