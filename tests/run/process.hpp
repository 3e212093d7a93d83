#pragma once
// Running the gouge command in a child process, as a user or a batch system
// does: with arguments, output captured, and a handle to signal it.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace gouge::test {

struct ProcessResult {
  int exit_code = -1;  // the child's exit status, or -1 when a signal ended it
  int signal = 0;      // the signal that ended it, or 0
  std::string output;  // stdout and stderr
};

class ChildProcess {
 public:
  // Starts `executable arguments...` with stdout and stderr to `log`.
  ChildProcess(const std::string& executable, const std::vector<std::string>& arguments,
               const std::filesystem::path& log)
      : log_(log) {
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(executable.c_str()));
      for (const std::string& argument : arguments)
        argv.push_back(const_cast<char*>(argument.c_str()));
      argv.push_back(nullptr);
      execv(executable.c_str(), argv.data());
      _exit(127);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (!waited_) {
      kill(pid_, SIGKILL);
      wait();
    }
  }
  void signal(int number) const { kill(pid_, number); }
  bool running() {
    if (waited_) return false;
    int status = 0;
    const pid_t done = waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      finish(status);
      return false;
    }
    return true;
  }
  ProcessResult wait() {
    if (!waited_) {
      int status = 0;
      waitpid(pid_, &status, 0);
      finish(status);
    }
    return result_;
  }

 private:
  void finish(int status) {
    waited_ = true;
    if (WIFEXITED(status)) result_.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) result_.signal = WTERMSIG(status);
    std::ifstream in(log_);
    std::stringstream text;
    text << in.rdbuf();
    result_.output = text.str();
  }
  std::filesystem::path log_;
  pid_t pid_ = -1;
  bool waited_ = false;
  ProcessResult result_;
};

inline ProcessResult run_process(const std::string& executable,
                                 const std::vector<std::string>& arguments,
                                 const std::filesystem::path& log) {
  ChildProcess child(executable, arguments, log);
  return child.wait();
}

// A fresh, empty directory under the system's temporary directory.
inline std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

}  // namespace gouge::test
