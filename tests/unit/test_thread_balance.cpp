// Thread balance (kernel/src/thread_balance.hpp): which thread computes how
// many blocks. The cut must never change the results (checked on shear8k
// against one thread, bitwise, for cuts a balancer would never choose), and
// the trial-and-error balancer must find the fastest cut of a machine whose
// threads run at different speeds (a model of seconds per block).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "shear8k.hpp"
#include "sheared_packing.hpp"
#include "thread_balance.hpp"

namespace gouge::test {
namespace {

// Seconds each thread takes for its blocks on a machine where thread t takes
// per_block[t] for each block.
std::vector<double> modelled_seconds(const std::vector<std::size_t>& blocks,
                                     const std::vector<double>& per_block) {
  std::vector<double> seconds(blocks.size());
  for (std::size_t t = 0; t < blocks.size(); ++t)
    seconds[t] = static_cast<double>(blocks[t]) * per_block[t];
  return seconds;
}

// The cuts the balancer runs over `intervals` intervals, from `start`.
std::vector<std::vector<std::size_t>> cuts_run(std::vector<std::size_t> start,
                                               const std::vector<double>& per_block,
                                               int intervals) {
  detail::ThreadBalance balance;
  std::vector<std::vector<std::size_t>> run;
  for (int i = 0; i < intervals; ++i) {
    run.push_back(start);
    balance.next_cut(start, modelled_seconds(start, per_block));
  }
  return run;
}

TEST(ThreadBalance, MovesBlocksToTheFasterThreadAndStaysAtTheFastestCut) {
  // One thread 1.5 times slower: 4/4 takes max(4, 6) = 6, 5/3 max(5, 4.5) = 5,
  // 6/2 max(6, 3) = 6. The fastest cut is 5/3, and from there the slower is
  // thread 0 (5 > 4.5), whose block would make thread 1 take 6: not tried.
  const auto run = cuts_run({4, 4}, {1.0, 1.5}, 60);
  const std::vector<std::size_t> fastest{5, 3};
  EXPECT_EQ(run[0], std::vector<std::size_t>({4, 4}));
  for (std::size_t i = 1; i < run.size(); ++i)
    EXPECT_EQ(run[i], fastest) << "interval " << i;
}

TEST(ThreadBalance, TriesNoMoveThatOvershoots) {
  // Two blocks, one thread 1.5 times slower: 2/0 would take 2 against 1.5.
  for (const auto& cut : cuts_run({1, 1}, {1.0, 1.5}, 40))
    EXPECT_EQ(cut, std::vector<std::size_t>({1, 1}));
}

TEST(ThreadBalance, LeavesABalancedCutAlone) {
  for (const auto& cut : cuts_run({4, 4}, {1.0, 1.05}, 40))
    EXPECT_EQ(cut, std::vector<std::size_t>({4, 4}));
}

TEST(ThreadBalance, UndoesATrialThatIsNoFasterAndWaitsBeforeTryingAgain) {
  // 1.23 times slower: 4/4 takes max(4, 4.92) = 4.92, 5/3 max(5, 3.69) = 5,
  // within the slack of a trial, and no faster.
  const auto run = cuts_run({4, 4}, {1.0, 1.23}, 40);
  const std::vector<std::size_t> even{4, 4}, trial{5, 3};
  EXPECT_EQ(run[1], trial);
  EXPECT_EQ(run[2], even);
  const int patience = detail::ThreadBalance::patience;
  for (int i = 2; i < 2 + patience; ++i)
    EXPECT_EQ(run[static_cast<std::size_t>(i)], even) << "interval " << i;
  // Then tried again, and undone again, every patience + 1 intervals.
  EXPECT_EQ(run[static_cast<std::size_t>(2 + patience)], trial);
  EXPECT_EQ(std::count(run.begin(), run.end(), trial), 3);  // at 1, 18 and 35 of 40
}

TEST(ThreadBalance, MovesBlocksAcrossThreeThreads) {
  // Thread 2 three times as slow: 3/3/2 takes 6; the fastest cuts (4/3/1,
  // 3/4/1) take 4, and no cut of 8 blocks takes less.
  const std::vector<double> per_block{1.0, 1.0, 3.0};
  const auto run = cuts_run({3, 3, 2}, per_block, 34);
  int fastest = 0;
  for (const auto& cut : run) {
    EXPECT_EQ(cut[0] + cut[1] + cut[2], 8u);
    const auto seconds = modelled_seconds(cut, per_block);
    fastest += *std::max_element(seconds.begin(), seconds.end()) <= 4.0 ? 1 : 0;
  }
  EXPECT_GE(fastest, 33 - (33 / detail::ThreadBalance::patience + 1));  // all but the trials
}

// Simulations with fixed cuts, changed as the run goes, against one thread:
// every cut gives the same bits, including all blocks on one thread of two and
// none on the first of three.
TEST(ThreadBalance, AnyCutOfTheBlocksGivesTheSameBitsOnShear8k) {
  const auto shear8k = [](int threads) {
    bench::Shear8kOptions options;
    options.threads = threads;
    return bench::make_shear8k(options);
  };
  auto one = shear8k(1), two = shear8k(2), three = shear8k(3);
  const std::vector<std::vector<double>> cuts_of_two{{1, 0}, {7, 1}, {1, 3}, {0, 1}, {}, {5, 3}};
  const std::vector<std::vector<double>> cuts_of_three{{0, 1, 1}, {6, 1, 1}, {1, 0, 3},
                                                       {1, 1, 0}, {2, 5, 1}, {}};
  for (std::size_t part = 0; part < cuts_of_two.size(); ++part) {
    // A cut between steps that skip their results, so while the grains' next
    // first half is already done (Simulation::grains_ahead_).
    two->set_thread_shares(cuts_of_two[part]);
    three->set_thread_shares(cuts_of_three[part]);
    one->run(50);
    two->run(50);
    three->run(50);
  }
  expect_bitwise_equal(*one, *two);
  expect_bitwise_equal(*one, *three);
  two->set_thread_shares({1, 0});
  EXPECT_EQ(two->thread_blocks(), std::vector<std::size_t>({8, 0}));
  three->set_thread_shares({1, 1, 2});
  EXPECT_EQ(three->thread_blocks(), std::vector<std::size_t>({2, 2, 4}));
}

TEST(ThreadBalance, BadSharesAreRefusedByName) {
  bench::Shear8kOptions options;
  options.threads = 2;
  auto two = bench::make_shear8k(options);
  two->run(1);  // the first build cuts the blocks
  const auto refusal = [&](const std::vector<double>& shares) {
    try {
      two->set_thread_shares(shares);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal({1, 2, 3}),
            "thread shares: 3 given for 2 threads; allowed: one per thread, or none");
  EXPECT_EQ(refusal({1, -1}),
            "thread share = -1.000000 is out of range; allowed: a finite "
            "value >= 0");
  EXPECT_EQ(refusal({0, 0}), "thread shares are all 0; allowed: at least one > 0");
  // Shares whose sum overflows are fine: only their proportions count.
  EXPECT_EQ(refusal({1e308, 1e308}), "accepted");
  EXPECT_EQ(two->thread_blocks(), std::vector<std::size_t>({4, 4}));
  EXPECT_EQ(refusal({1e308, 0}), "accepted");
  EXPECT_EQ(two->thread_blocks(), std::vector<std::size_t>({8, 0}));
  EXPECT_EQ(refusal({}), "accepted");
  EXPECT_EQ(two->thread_blocks(), std::vector<std::size_t>({4, 4}));  // as before
}

}  // namespace
}  // namespace gouge::test
