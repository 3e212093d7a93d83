// The sweep manifest (manifest.hpp).
#include "gouge/jobs/manifest.hpp"

#include <chrono>
#include <deque>
#include <fstream>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "output/atomic_replace.hpp"

namespace gouge::jobs {

using json = nlohmann::ordered_json;

namespace {

constexpr std::string_view format_name = "gouge-sweep-manifest";

RunState state_from(const std::string& name) {
  for (RunState s : {RunState::pending, RunState::running, RunState::done, RunState::failed})
    if (state_name(s) == name) return s;
  throw SweepError(fmt::format("manifest: unknown run state '{}'", name));
}

}  // namespace

std::string_view state_name(RunState state) {
  switch (state) {
    case RunState::pending:
      return "pending";
    case RunState::running:
      return "running";
    case RunState::done:
      return "done";
    case RunState::failed:
      return "failed";
  }
  return "pending";
}

std::filesystem::path manifest_path(const std::filesystem::path& sweep_directory) {
  return sweep_directory / "manifest.json";
}
std::filesystem::path run_directory(const std::filesystem::path& sweep_directory,
                                    const std::string& run_name) {
  return sweep_directory / "runs" / run_name;
}
std::filesystem::path log_path(const std::filesystem::path& sweep_directory,
                               const std::string& run_name) {
  return run_directory(sweep_directory, run_name) / "log.txt";
}

Manifest new_manifest(const Sweep& sweep, std::string_view backend) {
  Manifest manifest;
  manifest.sweep_file = sweep.file.string();
  manifest.backend = backend;
  for (const SweepRun& run : sweep.runs) {
    RunRecord record;
    record.name = run.name;
    record.values = run.values;
    manifest.runs.push_back(std::move(record));
  }
  return manifest;
}

std::optional<Manifest> read_manifest(const std::filesystem::path& sweep_directory) {
  const std::filesystem::path path = manifest_path(sweep_directory);
  if (!std::filesystem::exists(path)) return std::nullopt;
  try {
    std::ifstream in(path);
    const json j = json::parse(in);
    if (j.at("format").get<std::string>() != format_name)
      throw SweepError(fmt::format("{}: not a gouge sweep manifest", path.string()));
    Manifest m;
    m.sweep_file = j.at("sweep_file").get<std::string>();
    m.backend = j.at("backend").get<std::string>();
    m.slurm_job = j.value("slurm_job", "");
    for (const json& r : j.at("runs")) {
      RunRecord record;
      record.name = r.at("name").get<std::string>();
      for (const auto& [key, value] : r.at("values").items())
        record.values.emplace_back(key, value.get<std::string>());
      record.state = state_from(r.at("state").get<std::string>());
      if (!r.at("exit_code").is_null()) record.exit_code = r.at("exit_code").get<int>();
      record.attempts = r.at("attempts").get<int>();
      record.started = r.value("started", "");
      record.finished = r.value("finished", "");
      record.seconds = r.value("seconds", 0.0);
      record.log_tail = r.value("log_tail", "");
      m.runs.push_back(std::move(record));
    }
    return m;
  } catch (const json::exception& error) {
    throw SweepError(
        fmt::format("{}: does not read as a manifest: {}", path.string(), error.what()));
  }
}

void write_manifest(const std::filesystem::path& sweep_directory, const Manifest& m) {
  json runs = json::array();
  for (const RunRecord& r : m.runs) {
    json values = json::object();
    for (const auto& [key, value] : r.values)
      values[key] = value;
    runs.push_back({{"name", r.name},
                    {"directory", run_directory(sweep_directory, r.name).string()},
                    {"log", log_path(sweep_directory, r.name).string()},
                    {"values", values},
                    {"state", state_name(r.state)},
                    {"exit_code", r.exit_code ? json(*r.exit_code) : json(nullptr)},
                    {"attempts", r.attempts},
                    {"started", r.started},
                    {"finished", r.finished},
                    {"seconds", r.seconds},
                    {"log_tail", r.log_tail}});
  }
  const json j = {{"format", format_name}, {"format_version", 1},      {"sweep_file", m.sweep_file},
                  {"backend", m.backend},  {"slurm_job", m.slurm_job}, {"runs", runs}};
  output::write_file_atomically(manifest_path(sweep_directory), j.dump(2) + "\n");
}

std::string status_table(const Manifest& m) {
  std::size_t width = 4;
  for (const RunRecord& r : m.runs)
    width = std::max(width, r.name.size());
  std::string out = fmt::format("{:<{}}  {:<8}  {:>4}  {:>8}  {:>9}  {}\n", "run", width, "state",
                                "exit", "attempts", "time (s)", "finished");
  std::size_t done = 0;
  for (const RunRecord& r : m.runs) {
    if (r.state == RunState::done) ++done;
    out += fmt::format("{:<{}}  {:<8}  {:>4}  {:>8}  {:>9.1f}  {}\n", r.name, width,
                       state_name(r.state), r.exit_code ? fmt::format("{}", *r.exit_code) : "-",
                       r.attempts, r.seconds, r.finished);
  }
  out += fmt::format("{} of {} runs done ({} backend)\n", done, m.runs.size(), m.backend);
  return out;
}

std::string utc_now() {
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", std::chrono::time_point_cast<std::chrono::seconds>(
                                                  std::chrono::system_clock::now()));
}

std::string file_tail(const std::filesystem::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (last.size() > lines) last.pop_front();
  }
  std::string out;
  for (const std::string& line : last)
    out += line + "\n";
  return out;
}

}  // namespace gouge::jobs
