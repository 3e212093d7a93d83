#pragma once
// SIGINT and SIGTERM ask a run to stop: the handler only records the signal;
// the run loop sees it between two chunks of steps, writes a checkpoint and
// returns. A second Ctrl-C while it does so is ignored (the checkpoint is
// written atomically, so killing the process then loses nothing either).

namespace gouge::run {

// Installs the handlers for the lifetime of the object and restores the old ones after.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

// The signal received (SIGINT, SIGTERM), or 0.
int interrupt_signal();

}  // namespace gouge::run
