// Never losing a run: a run killed with SIGKILL at an arbitrary moment and
// resumed, or stopped by SIGTERM and resumed, ends bitwise identical to one
// that ran without a break (series, snapshots and final state), whatever the
// thread counts of the pieces.

#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <thread>

#include "run_case.hpp"

namespace gouge::test {
namespace {

constexpr std::int64_t shear_steps = 6000;

class Resume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    reference_ = fresh_directory("gouge-resume-reference");
    const CommandResult result = run_child(gouge_executable, small_run(reference_, shear_steps, 1),
                                           ChildLogs::combined(reference_.string() + ".log"));
    ASSERT_EQ(result.exit_code, 0) << result.output();
  }
  static std::filesystem::path reference_;
};
std::filesystem::path Resume::reference_;

TEST_F(Resume, KilledWithSigkillAndResumedIsBitwiseIdentical) {
  // Kill points spread over the run: after 2, 6 and 12 checkpoints, plus a random delay.
  std::mt19937 random(12345);
  for (const int checkpoints : {2, 6, 12}) {
    SCOPED_TRACE(checkpoints);
    const std::filesystem::path directory = fresh_directory("gouge-resume-killed");
    {
      ChildProcess child(gouge_executable, small_run(directory, shear_steps, 2),
                         ChildLogs::combined(directory.string() + ".log"));
      ASSERT_TRUE(wait_for_checkpoints(child, directory / "checkpoint.h5", checkpoints))
          << "the run ended before it could be killed";
      std::this_thread::sleep_for(std::chrono::milliseconds(random() % 40));
      child.signal(SIGKILL);
      const CommandResult killed = child.wait();
      ASSERT_EQ(killed.signal, SIGKILL) << killed.output();
    }
    std::vector<std::string> resume = small_run(directory, shear_steps, 1);
    resume.push_back("--resume");
    const CommandResult resumed =
        run_child(gouge_executable, resume, ChildLogs::combined(directory.string() + ".log2"));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output();
    EXPECT_NE(resumed.output().find("resuming"), std::string::npos) << resumed.output();
    expect_same_run(reference_, directory);
  }
}

TEST_F(Resume, SigtermCheckpointsExits143AndResumes) {
  const std::filesystem::path directory = fresh_directory("gouge-resume-terminated");
  {
    ChildProcess child(gouge_executable, small_run(directory, shear_steps, 2),
                       ChildLogs::combined(directory.string() + ".log"));
    ASSERT_TRUE(wait_for_checkpoints(child, directory / "checkpoint.h5", 8));
    child.signal(SIGTERM);
    const CommandResult stopped = child.wait();
    EXPECT_EQ(stopped.exit_code, 128 + SIGTERM) << stopped.output();
    EXPECT_NE(stopped.output().find("checkpoint written"), std::string::npos) << stopped.output();
  }
  // Resuming needs only the directory: the configuration is in it.
  const CommandResult resumed =
      run_child(gouge_executable, {"run", "--resume", "-o", directory.string()},
                ChildLogs::combined(directory.string() + ".log2"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output();
  expect_same_run(reference_, directory);
}

TEST_F(Resume, AFinishedRunGivenMoreStepsShearsOn) {
  const std::filesystem::path directory = fresh_directory("gouge-resume-extended");
  const CommandResult first = run_child(gouge_executable, small_run(directory, 2500, 2),
                                        ChildLogs::combined(directory.string() + ".log"));
  ASSERT_EQ(first.exit_code, 0) << first.output();
  std::vector<std::string> more = small_run(directory, shear_steps, 2);
  more.push_back("--resume");
  const CommandResult second =
      run_child(gouge_executable, more, ChildLogs::combined(directory.string() + ".log2"));
  ASSERT_EQ(second.exit_code, 0) << second.output();
  // The end of the short run wrote an extra row and snapshot; the longer run
  // does not have them, so compare the series only up to what both share.
  const output::RunFile a = output::RunFile::open(reference_, output::Access::read_only);
  const output::RunFile b = output::RunFile::open(directory, output::Access::read_only);
  const run::RunCheckpoint p = run::read_run_checkpoint(reference_ / "checkpoint.h5");
  const run::RunCheckpoint q = run::read_run_checkpoint(directory / "checkpoint.h5");
  EXPECT_EQ(p.kernel.step, q.kernel.step);
  EXPECT_TRUE(same_bits(std::vector<double>(p.kernel.particles.position_x.begin(),
                                            p.kernel.particles.position_x.end()),
                        std::vector<double>(q.kernel.particles.position_x.begin(),
                                            q.kernel.particles.position_x.end())));
  EXPECT_TRUE(same_bits(a.read_series("friction"), b.read_series("friction")));
}

}  // namespace
}  // namespace gouge::test
