// Signal handling for runs (interrupt.hpp).

#include "run/interrupt.hpp"

#include <csignal>

namespace gouge::run {

namespace {

// Written only by the handler, read by the run loop: sig_atomic_t is what a
// handler may portably write.
volatile std::sig_atomic_t received = 0;

extern "C" void record_signal(int signal) {
  if (received == 0) received = signal;
}

struct sigaction previous_interrupt, previous_terminate;

}  // namespace

InterruptGuard::InterruptGuard() {
  received = 0;
  struct sigaction action {};
  action.sa_handler = record_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, &previous_interrupt);
  sigaction(SIGTERM, &action, &previous_terminate);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &previous_interrupt, nullptr);
  sigaction(SIGTERM, &previous_terminate, nullptr);
}

int interrupt_signal() {
  return received;
}

}  // namespace gouge::run
