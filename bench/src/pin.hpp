#pragma once
// Pinning the calling thread to one CPU, for the machine/* benchmarks.

#include <pthread.h>
#include <sched.h>

#include <string>

namespace gouge::bench {

inline bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

// Whether this process may run on `cpu`.
inline bool available(int cpu) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  return sched_getaffinity(0, sizeof allowed, &allowed) == 0 && CPU_ISSET(cpu, &allowed);
}

// The calling thread's CPUs, to put back after pinning.
class SavedAffinity {
 public:
  SavedAffinity() { pthread_getaffinity_np(pthread_self(), sizeof set_, &set_); }
  ~SavedAffinity() { pthread_setaffinity_np(pthread_self(), sizeof set_, &set_); }
  SavedAffinity(const SavedAffinity&) = delete;
  SavedAffinity& operator=(const SavedAffinity&) = delete;

 private:
  cpu_set_t set_{};
};

}  // namespace gouge::bench
