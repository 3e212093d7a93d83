#pragma once
// Who gathers the late particles (Simulation::late_grains_, late_members_),
// inside the force pass's one fork, with no barrier and no lock.
//
// A late particle may be gathered once every block that adds to it is done:
// those blocks are also all that read its record, so nothing reads what its
// gather writes. Each slice, after its own blocks, gathers those runs of its
// own late particles whose writers in other slices have finished (each block
// marks itself done with the pass's number, a release store). The slice that
// leaves last (a counter every slice adds to on leaving) gathers the runs
// nobody took. Nobody waits: a slice that a thread runs after another one
// finds what it needs done or leaves it, so any number of threads, one
// included, runs any number of slices.
//
// Who gathers a particle never changes what is written: its sums are complete
// and added in their fixed order either way (slices.cpp), and the largest
// move is a maximum. The records of a thread's late particles stay in its
// own core's cache, where its first blocks read them the next step.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace gouge::detail {

// A run of late particles of one slice: late_grains_ (or late_members_)
// [first, last), gathered together, ready once the blocks
// LateGather::writers[writers_begin, writers_end) of other slices are done.
// No run ends inside an aligned group of eight (slices.cpp).
struct LateRun {
  std::size_t first = 0, last = 0;
  bool members = false;
  std::size_t writers_begin = 0, writers_end = 0;
};

class LateGather {
 public:
  // Slice s gathers runs[run_begin[s], run_begin[s + 1]) when they are ready.
  std::vector<LateRun> runs;
  std::vector<std::size_t> run_begin;
  std::vector<std::uint32_t> writers;  // block indices

  // Room for `blocks` blocks and `run_count` runs. Marks kept from before
  // hold older pass numbers, which never match. Called at rebuilds only, so
  // that a recut allocates nothing.
  void resize(std::size_t blocks, std::size_t run_count) {
    if (blocks > block_capacity_) {
      block_done_ = std::make_unique<std::atomic<std::uint64_t>[]>(blocks);
      block_capacity_ = blocks;
    }
    if (run_count > run_capacity_) {
      run_taken_ = std::make_unique<std::atomic<std::uint64_t>[]>(run_count);
      run_capacity_ = run_count;
    }
  }

  // Before the fork: a new pass, no slice finished yet. Returns its number.
  std::uint64_t start_pass() {
    finished_.store(0, std::memory_order_relaxed);
    return ++pass_;
  }
  // After block b's pairs and walls, all its sums and cross slots written.
  void block_done(std::size_t block, std::uint64_t pass) {
    block_done_[block].store(pass, std::memory_order_release);
  }
  // Whether run r's writers have all finished this pass.
  bool ready(const LateRun& run, std::uint64_t pass) const {
    for (std::size_t w = run.writers_begin; w < run.writers_end; ++w)
      if (block_done_[writers[w]].load(std::memory_order_acquire) != pass) return false;
    return true;
  }
  void take(std::size_t run, std::uint64_t pass) {
    run_taken_[run].store(pass, std::memory_order_relaxed);
  }
  bool taken(std::size_t run, std::uint64_t pass) const {
    return run_taken_[run].load(std::memory_order_relaxed) == pass;
  }
  // A slice leaves; true for the last of `slices`, which then sees every
  // other slice's blocks done and runs taken (the counter's release sequence).
  bool leave_is_last(std::size_t slices) {
    return finished_.fetch_add(1, std::memory_order_acq_rel) + 1 == slices;
  }

 private:
  std::unique_ptr<std::atomic<std::uint64_t>[]> block_done_;  // per block: pass number
  std::unique_ptr<std::atomic<std::uint64_t>[]> run_taken_;   // per run: pass number
  std::size_t block_capacity_ = 0, run_capacity_ = 0;
  std::atomic<std::size_t> finished_{0};
  std::uint64_t pass_ = 0;
};

}  // namespace gouge::detail
