#pragma once
// Which thread computes how many blocks (Simulation::slice_blocks_): cut by
// measurement, since the cores of one machine need not be equally fast (on
// the 2-vCPU machines gouge is measured on, one vCPU at times runs the same
// code 1.2–1.3 times slower than the other, and which one changes). The cut
// never changes the results, only the time.
//
// Every interval the threads' time in their slices is compared. If the
// slowest took more than `imbalance` longer than the fastest, one block moves
// from it to the fastest, for one interval on trial: kept if the slowest
// thread's time fell by at least `gain`, else undone, and that cut is not tried
// again for `patience` intervals. Trial and error rather than a model of time
// per block: on shear8k at two threads a thread's time is not proportional to
// its blocks (with the master on the faster vCPU, 5 blocks against 3 took
// 19.4 ns per grain-step against 22.1 for 4 and 4, which time per block said
// would be no faster). The model only rules out a move it says overshoots by
// more than `slack`: the fastest thread, given the block, would be slower than
// the slowest is now (with two blocks, one thread alone).

#include <cstddef>
#include <vector>

namespace gouge::detail {

class ThreadBalance {
 public:
  static constexpr double imbalance = 0.08;
  static constexpr double gain = 0.02;
  static constexpr int patience = 16;
  static constexpr double slack = 0.05;

  // After an interval run with cut `blocks` (blocks per thread, in thread
  // order), in which thread t spent seconds[t] in its slices: the cut to run next, in place;
  // whether it differs.
  bool next_cut(std::vector<std::size_t>& blocks, const std::vector<double>& seconds);
  // Forget trials and rejections (the blocks or threads changed).
  void reset();

 private:
  bool on_trial_ = false;
  double slowest_before_ = 0.0;        // s, the slowest thread's time before the trial
  std::vector<std::size_t> before_;    // the cut before the trial
  std::vector<std::size_t> rejected_;  // the cut last undone
  int rejected_for_ = 0;               // intervals it stays rejected
};

}  // namespace gouge::detail
