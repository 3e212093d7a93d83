// The local backend (local_backend.hpp).
#include "gouge/jobs/local_backend.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <map>

#include <fmt/format.h>

#include "stop_signals.hpp"

extern char** environ;

namespace gouge::jobs {

namespace {

// gouge run's exit codes for SIGINT and SIGTERM (128 + signal): it checkpointed and stopped.
bool interrupted(int code) {
  return code == 128 + SIGINT || code == 128 + SIGTERM;
}

struct Child {
  std::size_t run = 0;
  std::chrono::steady_clock::time_point start;
};

pid_t spawn_run(const std::filesystem::path& sweep_directory, const RunRecord& record,
                const LocalSettings& settings, int threads) {
  const std::filesystem::path directory = run_directory(sweep_directory, record.name);
  const std::string log = log_path(sweep_directory, record.name).string();
  std::vector<std::string> arguments = {settings.gouge.string(),
                                        "run",
                                        (directory / "config.toml").string(),
                                        "-o",
                                        directory.string(),
                                        "--resume",
                                        "--threads",
                                        std::to_string(threads)};
  std::vector<char*> argv;
  for (std::string& a : arguments)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  const int status = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (status != 0)
    throw std::runtime_error(
        fmt::format("cannot start {}: {}", settings.gouge.string(), std::strerror(status)));
  return pid;
}

}  // namespace

std::pair<int, int> local_sizing(int runs, int cores, int jobs, int threads) {
  cores = std::max(cores, 1);
  if (jobs <= 0) jobs = std::max(1, std::min(runs, cores));
  if (threads <= 0) threads = std::max(1, cores / jobs);
  return {jobs, threads};
}

int run_local(const std::filesystem::path& sweep_directory, Manifest& manifest,
              const LocalSettings& settings) {
  std::vector<std::size_t> queue;
  for (std::size_t k = 0; k < manifest.runs.size(); ++k)
    if (manifest.runs[k].state != RunState::done) queue.push_back(k);
  const int cores = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  const auto [jobs, threads] =
      local_sizing(static_cast<int>(queue.size()), cores, settings.jobs, settings.threads);
  std::cout << fmt::format("gouge sweep: {} of {} runs to do, {} at a time with {} thread{} each\n",
                           queue.size(), manifest.runs.size(), jobs, threads,
                           threads == 1 ? "" : "s")
            << std::flush;

  const detail::StopSignals stop;

  std::map<pid_t, Child> running;
  std::map<std::size_t, int> attempts_now;  // starts in this invocation
  std::size_t next = 0;
  bool forwarded = false;
  while (true) {
    while (stop.received() == 0 && static_cast<int>(running.size()) < jobs && next < queue.size()) {
      const std::size_t k = queue[next++];
      RunRecord& record = manifest.runs[k];
      const pid_t pid = spawn_run(sweep_directory, record, settings, threads);
      running[pid] = {k, std::chrono::steady_clock::now()};
      record.state = RunState::running;
      record.exit_code.reset();
      ++record.attempts;
      ++attempts_now[k];
      record.started = utc_now();
      write_manifest(sweep_directory, manifest);
      std::cout << fmt::format("  started  {} (attempt {})\n", record.name, record.attempts)
                << std::flush;
    }
    if (running.empty()) break;
    if (stop.received() != 0 && !forwarded) {
      for (const auto& [pid, child] : running)
        kill(pid, stop.received());
      forwarded = true;
      std::cout << "gouge sweep: stopping: the runs checkpoint and stop\n" << std::flush;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("waitpid: {}", std::strerror(errno)));
    }
    const auto found = running.find(pid);
    if (found == running.end()) continue;
    const Child child = found->second;
    running.erase(found);
    RunRecord& record = manifest.runs[child.run];
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    record.exit_code = code;
    record.finished = utc_now();
    record.seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - child.start).count();
    const std::filesystem::path log = log_path(sweep_directory, record.name);
    if (code == 0) {
      record.state = RunState::done;
      record.log_tail.clear();
    } else if (interrupted(code) && stop.received() != 0) {
      record.state = RunState::pending;  // resumes from its checkpoint next time
    } else if (attempts_now[child.run] < 2 && stop.received() == 0) {
      record.state = RunState::pending;
      queue.push_back(child.run);  // once more, from its checkpoint
      std::cout << fmt::format("  failed   {} (exit {}); starting it once more\n", record.name,
                               code);
    } else {
      record.state = RunState::failed;
      record.log_tail = file_tail(log, 20);
      std::cout << fmt::format("  FAILED   {} (exit {}) twice; the end of {}:\n{}", record.name,
                               code, log.string(), record.log_tail);
    }
    if (code == 0) {
      std::size_t done = 0;
      for (const RunRecord& r : manifest.runs)
        done += r.state == RunState::done ? 1 : 0;
      std::cout << fmt::format("  done     {} in {:.0f} s ({} of {} runs done)\n", record.name,
                               record.seconds, done, manifest.runs.size());
    }
    std::cout << std::flush;
    write_manifest(sweep_directory, manifest);
  }
  return stop.received();
}

}  // namespace gouge::jobs
