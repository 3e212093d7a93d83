#pragma once
// The `gouge` command (or a helper script) started in a child process, as a user or a batch
// system starts it: with arguments, extra environment, its output in log files, a handle to
// signal it, and a timeout for the suites whose children may hang. Shared by the test suites.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace gouge::test {

// The whole of a file as bytes; empty when it cannot be read.
inline std::string read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct CommandResult {
  int exit_code = -1;  // the child's exit status, or -1 when a signal ended it
  int signal = 0;      // the signal that ended it, or 0
  // With one log for both streams (ChildLogs::combined) all of it is in standard_output.
  std::string standard_output, standard_error;
  double seconds = 0.0;  // wall-clock time

  // Everything the child wrote, for the checks that do not care which stream it went to.
  std::string output() const { return standard_output + standard_error; }
};

// The result as a failure message shows it.
inline std::string describe(const CommandResult& result) {
  return "exit code " + std::to_string(result.exit_code) + ", signal " +
         std::to_string(result.signal) + "\n--- stdout:\n" + result.standard_output +
         "--- stderr:\n" + result.standard_error;
}

// Where the child's stdout and stderr go: files, never pipes, so that a child that writes a lot
// never blocks on a parent that is busy waiting for it, and the logs stay for a failure's report.
struct ChildLogs {
  std::filesystem::path standard_output, standard_error;
  std::string name;  // what a timeout message calls the child

  // DIRECTORY/NAME.stdout and DIRECTORY/NAME.stderr, for the tests that check each stream.
  static ChildLogs separate(const std::filesystem::path& directory, const std::string& name) {
    return {directory / (name + ".stdout"), directory / (name + ".stderr"), name};
  }
  // Both streams into one file, interleaved as a terminal would show them.
  static ChildLogs combined(const std::filesystem::path& file) {
    return {file, file, file.filename().string()};
  }
};

// Meant for designated initialisers, {.own_process_group = true}; every member has an
// initialiser, `= {}` included, so that those leave the rest out without a warning.
struct ChildOptions {
  // Added to this process's environment, replacing a variable of the same name (SLURM_CONF).
  std::map<std::string, std::string> environment = {};
  // A process group of its own, so that a child that starts children of its own (`gouge sweep`
  // and its `gouge run`s) is killed with them when a test leaves it running.
  bool own_process_group = false;
  // After this long wait() stops the child: SIGTERM, then SIGKILL every 10 s until it ends. For
  // a child that may hang, and whose suite must still reach its tear-down (which ctest's own
  // timeout would skip).
  std::optional<double> timeout_seconds = {};
};

// A running child, `program arguments...` (program a path: PATH is not searched), with stdin
// from /dev/null so that nothing it starts (apt-get in start_slurm.sh) waits for a terminal. One
// still running when this is destroyed is killed (with its group, when it has one).
class ChildProcess {
 public:
  ChildProcess(const std::string& program, const std::vector<std::string>& arguments,
               const ChildLogs& logs, const ChildOptions& options = {})
      : logs_(logs), options_(options) {
    for (const std::filesystem::path& log : {logs.standard_output, logs.standard_error})
      if (log.has_parent_path()) std::filesystem::create_directories(log.parent_path());
    // Built before fork: the child only calls what is safe between fork and exec.
    std::vector<std::string> argument_strings = {program};
    argument_strings.insert(argument_strings.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& argument : argument_strings)
      argv.push_back(argument.data());
    argv.push_back(nullptr);
    std::vector<std::string> environment_strings;
    for (char** variable = environ; *variable != nullptr; ++variable) {
      const std::string entry = *variable;
      if (!options.environment.contains(entry.substr(0, entry.find('='))))
        environment_strings.push_back(entry);
    }
    for (const auto& [key, value] : options.environment)
      environment_strings.push_back(key + "=" + value);
    std::vector<char*> environment;
    for (std::string& entry : environment_strings)
      environment.push_back(entry.data());
    environment.push_back(nullptr);
    const bool one_log = logs.standard_output == logs.standard_error;

    // What the test printed so far goes out now, not after a child that may take minutes.
    std::cout.flush();
    std::cerr.flush();
    start_ = std::chrono::steady_clock::now();
    pid_ = fork();
    if (pid_ == 0) {
      if (options.own_process_group) setpgid(0, 0);
      const int flags = O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC;
      const int input = open("/dev/null", O_RDONLY | O_CLOEXEC);
      const int output = open(logs.standard_output.c_str(), flags, 0644);
      // One file opened once: two descriptors of their own would overwrite each other's bytes.
      const int error = one_log ? output : open(logs.standard_error.c_str(), flags, 0644);
      dup2(input, 0);
      dup2(output, 1);
      dup2(error, 2);
      execve(argv[0], argv.data(), environment.data());
      _exit(127);
    }
    // Also from here, so that the group exists before the child runs, for a kill that comes
    // at once.
    if (options.own_process_group) setpgid(pid_, pid_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (!finished_) {
      kill(target(), SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
  }

  // Sends `number` to the child alone, as `kill PID` does, not to its group.
  void signal(int number) const { kill(pid_, number); }

  // Whether the child still runs; one that has ended is reaped here. No timeout applies.
  bool running() {
    if (finished_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      finish(status);
      return false;
    }
    return true;
  }

  // Waits for the child to end (stopping it at the timeout, when there is one).
  const CommandResult& wait() {
    if (finished_) return result_;
    int status = 0;
    if (!options_.timeout_seconds) {
      waitpid(pid_, &status, 0);
      finish(status);
      return result_;
    }
    auto deadline = start_ + std::chrono::duration<double>(*options_.timeout_seconds);
    bool terminated = false;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        if (!terminated)
          std::cout << "[  timeout ] " << logs_.name << ": stopped after "
                    << *options_.timeout_seconds << " s\n";
        kill(target(), terminated ? SIGKILL : SIGTERM);
        terminated = true;
        deadline += std::chrono::seconds(10);  // for the SIGTERM, then SIGKILL
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    finish(status);
    return result_;
  }

 private:
  // The child, or its whole group when it has one.
  pid_t target() const { return options_.own_process_group ? -pid_ : pid_; }

  void finish(int status) {
    finished_ = true;
    result_.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (WIFEXITED(status)) result_.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) result_.signal = WTERMSIG(status);
    result_.standard_output = read_bytes(logs_.standard_output);
    if (logs_.standard_error != logs_.standard_output)
      result_.standard_error = read_bytes(logs_.standard_error);
  }

  ChildLogs logs_;
  ChildOptions options_;
  pid_t pid_ = -1;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  CommandResult result_;
};

// Starts the child and waits for it to end.
inline CommandResult run_child(const std::string& program,
                               const std::vector<std::string>& arguments, const ChildLogs& logs,
                               const ChildOptions& options = {}) {
  ChildProcess child(program, arguments, logs, options);
  return child.wait();
}

}  // namespace gouge::test
