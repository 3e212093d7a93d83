// The Slurm backend (slurm_backend.hpp).
#include "gouge/jobs/slurm_backend.hpp"

#include <signal.h>
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include <fmt/format.h>

#include "output/atomic_replace.hpp"
#include "stop_signals.hpp"

namespace gouge::jobs {

namespace {

// Runs a shell command, returning its standard output; throws when it fails.
std::string capture(const std::string& command) {
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run: " + command);
  std::string out;
  std::array<char, 4096> buffer{};
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe))
    out.append(buffer.data(), n);
  const int status = pclose(pipe);
  if (status != 0)
    throw std::runtime_error(fmt::format("`{}` failed (exit code {}): {}", command,
                                         WIFEXITED(status) ? WEXITSTATUS(status) : status, out));
  return out;
}

std::string trimmed(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    text.pop_back();
  return text;
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Whether any task of the job is still queued or running. squeue refuses a job id it no
// longer knows ("Invalid job id"): that job is over. Any other failure (the controller busy or
// restarting) is tried again a few times before it is believed, so that a hiccup does not end
// the following and have the next invocation submit running tasks twice.
bool job_alive(const std::string& job) {
  if (job.empty()) return false;
  for (int attempt = 0;; ++attempt) {
    try {
      return !trimmed(capture("squeue -h -j " + job + " -o %i")).empty();
    } catch (const std::exception& error) {
      if (std::string(error.what()).find("Invalid job id") != std::string::npos) return false;
      if (attempt == 4) throw;
      std::this_thread::sleep_for(std::chrono::seconds(3));
    }
  }
}

// A task's "exit_code seconds" (array.sh writes it when the run ends).
struct TaskEnd {
  int code = 0;
  double seconds = 0.0;
};
std::optional<TaskEnd> exit_status(const std::filesystem::path& directory) {
  std::ifstream in(directory / "exit_status");
  TaskEnd end;
  if (!(in >> end.code)) return std::nullopt;
  in >> end.seconds;
  return end;
}

// Updates the manifest from the tasks' exit_status files; returns how many are known.
std::size_t collect(const std::filesystem::path& sweep_directory, Manifest& manifest, bool final) {
  std::size_t known = 0;
  for (RunRecord& r : manifest.runs) {
    if (r.state != RunState::running) continue;
    const std::optional<TaskEnd> end = exit_status(run_directory(sweep_directory, r.name));
    if (!end) {
      if (final) r.state = RunState::pending;  // never ran, or cancelled
      continue;
    }
    ++known;
    const int* code = &end->code;
    r.exit_code = *code;
    r.seconds += end->seconds;
    r.finished = utc_now();
    if (*code == 0) {
      r.state = RunState::done;
      r.log_tail.clear();
    } else if (*code == 128 + SIGINT || *code == 128 + SIGTERM) {
      r.state = RunState::pending;  // stopped with a checkpoint: the next submission resumes it
    } else {
      r.state = RunState::failed;
      r.log_tail = file_tail(log_path(sweep_directory, r.name), 20);
    }
  }
  return known;
}

}  // namespace

std::string slurm_script(const std::filesystem::path& sweep_directory, const Sweep& sweep,
                         const std::vector<std::size_t>& tasks, const SlurmRunSettings& settings) {
  std::vector<std::string> indices;
  for (std::size_t k : tasks)
    indices.push_back(std::to_string(k));
  const std::filesystem::path slurm = sweep_directory / "slurm";
  const std::string threads =
      settings.threads > 0 ? std::to_string(settings.threads) : "${SLURM_CPUS_PER_TASK:-1}";
  std::string script = "#!/bin/bash\n";
  script += fmt::format("#SBATCH --job-name=gouge-{}\n", sweep.name);
  script += fmt::format("#SBATCH --array={}\n", fmt::join(indices, ","));
  script += fmt::format("#SBATCH --cpus-per-task={}\n", sweep.slurm.cpus_per_task);
  script += fmt::format("#SBATCH --time={}\n", sweep.slurm.time);
  script += fmt::format("#SBATCH --mem={}\n", sweep.slurm.memory);
  if (!sweep.slurm.partition.empty())
    script += fmt::format("#SBATCH --partition={}\n", sweep.slurm.partition);
  script += fmt::format("#SBATCH --output={}\n", (slurm / "task-%a.out").string());
  script +=
      fmt::format(R"script(# Written by gouge sweep for {sweep}: task i runs line i + 1 of runs.txt.
set -u
name=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" {runs})
dir={directory}/"$name"
rm -f "$dir/exit_status"
start=$SECONDS
run() {{ {gouge} run "$dir/config.toml" -o "$dir" --resume --threads {threads} >> "$dir/log.txt" 2>&1; }}
run
code=$?
if [ "$code" -ne 0 ] && [ "$code" -ne 130 ] && [ "$code" -ne 143 ]; then
  echo "gouge sweep (slurm task $SLURM_ARRAY_TASK_ID): exit $code; starting it once more" >> "$dir/log.txt"
  run
  code=$?
fi
echo "$code $((SECONDS - start))" > "$dir/exit_status.tmp" && mv "$dir/exit_status.tmp" "$dir/exit_status"
exit "$code"
)script",
                  fmt::arg("sweep", sweep.file.string()),
                  fmt::arg("runs", quoted((slurm / "runs.txt").string())),
                  fmt::arg("directory", quoted((sweep_directory / "runs").string())),
                  fmt::arg("gouge", quoted(settings.gouge.string())), fmt::arg("threads", threads));
  return script;
}

int run_slurm(const std::filesystem::path& sweep_directory, const Sweep& sweep, Manifest& manifest,
              const SlurmRunSettings& settings) {
  const detail::StopSignals stop;

  if (job_alive(manifest.slurm_job)) {
    std::cout << fmt::format("gouge sweep: following array job {}, submitted earlier\n",
                             manifest.slurm_job);
    for (RunRecord& r : manifest.runs)
      if (r.state == RunState::pending) r.state = RunState::running;  // its tasks
  } else {
    collect(sweep_directory, manifest, /*final=*/true);  // what an earlier array finished
    std::vector<std::size_t> tasks;
    for (std::size_t k = 0; k < manifest.runs.size(); ++k)
      if (manifest.runs[k].state != RunState::done) tasks.push_back(k);
    if (tasks.empty()) {
      std::cout << "gouge sweep: every run is done; no new array job\n";
      write_manifest(sweep_directory, manifest);
      return 0;
    }
    const std::filesystem::path slurm = sweep_directory / "slurm";
    std::filesystem::create_directories(slurm);
    std::string names;
    for (const RunRecord& r : manifest.runs)
      names += r.name + "\n";
    output::write_file_atomically(slurm / "runs.txt", names);
    for (std::size_t k : tasks)
      std::filesystem::remove(run_directory(sweep_directory, manifest.runs[k].name) /
                              "exit_status");
    const std::filesystem::path script = slurm / "array.sh";
    output::write_file_atomically(script, slurm_script(sweep_directory, sweep, tasks, settings));
    const std::string job = trimmed(capture("sbatch --parsable " + quoted(script.string())));
    manifest.slurm_job = job.substr(0, job.find(';'));  // "id;cluster" on federated set-ups
    for (std::size_t k : tasks) {
      RunRecord& r = manifest.runs[k];
      r.state = RunState::running;
      r.exit_code.reset();
      ++r.attempts;
      r.started = utc_now();
    }
    std::cout << fmt::format("gouge sweep: submitted array job {} ({} tasks): {}\n",
                             manifest.slurm_job, tasks.size(), script.string());
  }
  write_manifest(sweep_directory, manifest);

  const auto start = std::chrono::steady_clock::now();
  std::size_t reported = 0;
  while (stop.received() == 0 && job_alive(manifest.slurm_job)) {
    const std::size_t known = collect(sweep_directory, manifest, /*final=*/false);
    if (known > 0) write_manifest(sweep_directory, manifest);
    std::size_t done = 0;
    for (const RunRecord& r : manifest.runs)
      done += r.state == RunState::done ? 1 : 0;
    if (done != reported) {
      std::cout
          << fmt::format(
                 "  {} of {} runs done after {:.0f} s\n", done, manifest.runs.size(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
          << std::flush;
      reported = done;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(settings.poll_seconds));
  }
  const int signal = stop.received();
  if (signal == 0) {
    collect(sweep_directory, manifest, /*final=*/true);
    std::size_t done = 0;
    for (const RunRecord& r : manifest.runs)
      done += r.state == RunState::done ? 1 : 0;
    std::cout << fmt::format("  {} of {} runs done; array job {} has ended\n", done,
                             manifest.runs.size(), manifest.slurm_job);
  } else
    std::cout << fmt::format(
        "gouge sweep: stopped following; array job {} goes on (squeue -j {})\n", manifest.slurm_job,
        manifest.slurm_job);
  write_manifest(sweep_directory, manifest);
  return signal;
}

}  // namespace gouge::jobs
