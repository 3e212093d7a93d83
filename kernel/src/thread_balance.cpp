#include "thread_balance.hpp"

#include <algorithm>

namespace gouge::detail {

void ThreadBalance::reset() {
  on_trial_ = false;
  rejected_.clear();
  rejected_for_ = 0;
}

bool ThreadBalance::next_cut(std::vector<std::size_t>& blocks, const std::vector<double>& seconds) {
  if (blocks.size() < 2) return false;
  const auto [fastest, slowest] = std::minmax_element(seconds.begin(), seconds.end());
  if (rejected_for_ > 0) --rejected_for_;
  if (on_trial_) {
    on_trial_ = false;
    if (*slowest <= (1.0 - gain) * slowest_before_) return false;  // kept
    rejected_ = blocks;
    rejected_for_ = patience;
    blocks = before_;
    return true;
  }
  if (*slowest <= (1.0 + imbalance) * *fastest) return false;
  const auto from = static_cast<std::size_t>(slowest - seconds.begin());
  const auto to = static_cast<std::size_t>(fastest - seconds.begin());
  if (blocks[from] == 0) return false;
  // Not a move that time per block says overshoots by more than `slack`
  // (with two blocks, one thread alone; such a trial would cost a whole interval).
  const double to_after = *fastest * static_cast<double>(blocks[to] + 1) /
                          static_cast<double>(std::max<std::size_t>(blocks[to], 1));
  if (to_after >= (1.0 + slack) * *slowest) return false;
  before_ = blocks;
  --blocks[from];
  ++blocks[to];
  if (rejected_for_ > 0 && blocks == rejected_) {
    blocks = before_;
    return false;
  }
  slowest_before_ = *slowest;
  on_trial_ = true;
  return true;
}

}  // namespace gouge::detail
