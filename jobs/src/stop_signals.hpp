#pragma once
// Internal: SIGINT and SIGTERM caught for the lifetime of a backend's loop, so
// that a sweep asked to stop can pass the signal on (local runs) or stop
// following (a Slurm array) and still write its manifest. The handler sets a
// flag and nothing else (all that is async-signal-safe); it is installed
// without SA_RESTART, so a blocking waitpid returns at once with EINTR.

#include <signal.h>

namespace gouge::jobs::detail {

class StopSignals {
 public:
  StopSignals() {
    received_ = 0;
    struct sigaction action {};
    action.sa_handler = [](int signal) { received_ = signal; };
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_interrupt_);
    sigaction(SIGTERM, &action, &old_terminate_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_interrupt_, nullptr);
    sigaction(SIGTERM, &old_terminate_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The signal that arrived, or 0.
  int received() const { return received_; }

 private:
  static inline volatile sig_atomic_t received_ = 0;
  struct sigaction old_interrupt_ {};
  struct sigaction old_terminate_ {};
};

}  // namespace gouge::jobs::detail
