#pragma once
// Pinning the calling thread to one CPU, for the machine/* benchmarks.

#include <pthread.h>
#include <sched.h>

#include <string>

namespace gouge::bench {

// Whether this process may run on `cpu`.
inline bool available(int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return false;
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  return sched_getaffinity(0, sizeof allowed, &allowed) == 0 && CPU_ISSET(cpu, &allowed);
}

inline bool pin_to(int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return false;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

// The calling thread's CPUs, put back by restore() or at the end of scope, so
// that a pinned benchmark leaves no thread (nor the TBB workers it would
// start later) on one CPU.
class SavedAffinity {
 public:
  SavedAffinity() : saved_(pthread_getaffinity_np(pthread_self(), sizeof set_, &set_) == 0) {}
  ~SavedAffinity() { restore(); }
  SavedAffinity(const SavedAffinity&) = delete;
  SavedAffinity& operator=(const SavedAffinity&) = delete;

  bool saved() const { return saved_; }
  // Whether the CPUs are back (false if they could not be read or set).
  bool restore() {
    if (!saved_) return false;
    if (!restored_) restored_ = pthread_setaffinity_np(pthread_self(), sizeof set_, &set_) == 0;
    return restored_;
  }

 private:
  cpu_set_t set_{};
  bool saved_ = false;
  bool restored_ = false;
};

// Pins the calling thread to `cpu`, once `saved` holds the CPUs to put back:
// empty if it did, else what went wrong (for State::SkipWithError).
inline std::string pin_after_saving(const SavedAffinity& saved, int cpu) {
  if (!available(cpu)) return "CPU " + std::to_string(cpu) + " is not available to this process";
  if (!saved.saved()) return "could not read this thread's CPUs, to put them back after pinning";
  if (!pin_to(cpu)) return "could not pin to CPU " + std::to_string(cpu);
  return {};
}
inline constexpr const char* restore_failed = "could not put this thread's CPUs back after pinning";

}  // namespace gouge::bench
