// The run file's series and breakage events: appending, flushing, reopening,
// resuming, and what survives a process that dies without closing the file.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include "output/output_error.hpp"
#include "output/run_file.hpp"
#include "output_test_support.hpp"

namespace gouge::output {
namespace {

namespace fs = std::filesystem;

using testing::make_row;
using testing::ScratchDirectory;

// How many columns default_series_columns() has.
constexpr size_t default_width = 23;

RunFileSettings small_settings() {
  RunFileSettings settings;
  settings.config = "[run]\nname = \"test\"\n# ünïcødé survives\n";
  return settings;
}

TEST(RunFileSeries, DefaultColumnsAreTheDesignsObservablesAndEnergyBudget) {
  const std::vector<std::string> columns = default_series_columns();
  ASSERT_EQ(columns.size(), default_width);
  EXPECT_EQ(columns.front(), "time");
  EXPECT_EQ(columns[11], "broken");
  EXPECT_EQ(columns[12], "breaks_given_up");
  EXPECT_EQ(columns[13], "breaks_unconverged");
  EXPECT_EQ(columns[14], "breaks_waiting");
  EXPECT_EQ(columns[15], "time_step");
  EXPECT_EQ(columns[19], "friction_dissipation");
  EXPECT_EQ(columns[20], "breakage_dissipation");
  EXPECT_EQ(columns.back(), "phase");
}

TEST(RunFileSeries, RowsAppendedAndFlushedReadBackAfterReopening) {
  ScratchDirectory scratch;
  const fs::path directory = scratch.path() / "run";
  {
    RunFile run = RunFile::create(directory, small_settings());
    EXPECT_TRUE(fs::exists(directory / "run.h5"));
    EXPECT_TRUE(fs::exists(directory / "run.xmf"));
    for (size_t row = 0; row < 10; ++row)
      run.append_row(make_row(default_width, row));
    EXPECT_EQ(run.series_rows(), 10u);
    // Buffered rows are visible to the writer before they reach the file.
    EXPECT_EQ(run.read_series("friction")[9], make_row(default_width, 9)[2]);
    run.close();
  }
  RunFile run = RunFile::open(directory, Access::read_only);
  EXPECT_FALSE(run.writable());
  EXPECT_EQ(run.series_columns(), default_series_columns());
  EXPECT_EQ(run.config(), small_settings().config);
  ASSERT_EQ(run.series_rows(), 10u);
  for (size_t c = 0; c < default_width; ++c) {
    const std::vector<double> column = run.read_series(run.series_columns()[c]);
    ASSERT_EQ(column.size(), 10u);
    for (size_t row = 0; row < 10; ++row)
      EXPECT_EQ(column[row], make_row(default_width, row)[c]);
  }
}

TEST(RunFileSeries, ColumnListIsAParameterStoredInTheFile) {
  ScratchDirectory scratch;
  RunFileSettings settings;
  settings.series_columns = {"time", "friction", "my_observable"};
  {
    RunFile run = RunFile::create(scratch.path(), settings);
    run.append_row(std::vector<double>{1.0, 0.5, 42.0});
  }  // the destructor flushes
  RunFile run = RunFile::open(scratch.path(), Access::read_only);
  EXPECT_EQ(run.series_columns(), settings.series_columns);
  EXPECT_EQ(run.read_series("my_observable"), std::vector<double>{42.0});
}

TEST(RunFileSeries, RowOfTheWrongWidthAndUnknownColumnAreErrors) {
  ScratchDirectory scratch;
  RunFile run = RunFile::create(scratch.path(), small_settings());
  EXPECT_THROW(run.append_row(std::vector<double>{1.0, 2.0}), OutputError);
  try {
    run.read_series("frction");
    FAIL() << "an unknown column must throw";
  } catch (const OutputError& error) {
    EXPECT_NE(std::string(error.what()).find("frction"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("friction"), std::string::npos) << error.what();
  }
}

TEST(RunFileSeries, InvalidOrRepeatedColumnNamesAreRefused) {
  ScratchDirectory scratch;
  RunFileSettings settings;
  settings.series_columns = {"time", "time"};
  EXPECT_THROW(RunFile::create(scratch.path() / "a", settings), OutputError);
  settings.series_columns = {"time", "a/b"};
  EXPECT_THROW(RunFile::create(scratch.path() / "b", settings), OutputError);
  settings.series_columns = {};
  EXPECT_THROW(RunFile::create(scratch.path() / "c", settings), OutputError);
}

TEST(RunFileSeries, CreateRefusesToOverwriteUnlessAsked) {
  ScratchDirectory scratch;
  RunFile::create(scratch.path(), small_settings()).close();
  EXPECT_THROW(RunFile::create(scratch.path(), small_settings()), OutputError);
  RunFileSettings settings = small_settings();
  settings.overwrite = true;
  EXPECT_NO_THROW(RunFile::create(scratch.path(), settings));
}

TEST(RunFileSeries, ManyRowsCrossChunksAndFlushByThemselves) {
  ScratchDirectory scratch;
  RunFileSettings settings;
  settings.series_columns = {"time", "friction"};
  settings.chunk_rows = 64;
  const size_t rows = 1000;
  {
    RunFile run = RunFile::create(scratch.path(), settings);
    for (size_t row = 0; row < rows; ++row)
      run.append_row(make_row(2, row));
    // The buffer never holds more than one chunk: the rest is in the file.
    RunFile reader_view = RunFile::open(scratch.path(), Access::read_only);
    EXPECT_EQ(reader_view.series_rows(), rows - rows % 64);
  }
  RunFile run = RunFile::open(scratch.path(), Access::read_only);
  const std::vector<double> time = run.read_series("time");
  ASSERT_EQ(time.size(), rows);
  for (size_t row = 0; row < rows; ++row)
    EXPECT_EQ(time[row], static_cast<double>(row));
}

TEST(RunFileSeries, ResumeTruncatesAndContinues) {
  ScratchDirectory scratch;
  {
    RunFile run = RunFile::create(scratch.path(), small_settings());
    for (size_t row = 0; row < 50; ++row)
      run.append_row(make_row(default_width, row));
  }
  {
    // The last checkpoint was taken after row 30.
    RunFile run = RunFile::open(scratch.path(), Access::append);
    EXPECT_EQ(run.series_rows(), 50u);
    run.truncate_series(30);
    EXPECT_EQ(run.series_rows(), 30u);
    EXPECT_THROW(run.truncate_series(31), OutputError);
    for (size_t row = 30; row < 40; ++row)
      run.append_row(make_row(default_width, 1000 + row));
  }
  RunFile run = RunFile::open(scratch.path(), Access::read_only);
  const std::vector<double> time = run.read_series("time");
  ASSERT_EQ(time.size(), 40u);
  EXPECT_EQ(time[29], 29.0);
  EXPECT_EQ(time[30], 1030.0);
  EXPECT_EQ(time[39], 1039.0);
}

TEST(RunFileSeries, ReadOnlyRefusesWrites) {
  ScratchDirectory scratch;
  RunFile::create(scratch.path(), small_settings()).close();
  RunFile run = RunFile::open(scratch.path(), Access::read_only);
  EXPECT_THROW(run.append_row(make_row(default_width, 0)), OutputError);
  EXPECT_THROW(run.truncate_series(0), OutputError);
  EXPECT_THROW(run.append_breakage(BreakageEvent{}), OutputError);
}

BreakageEvent make_event(int k) {
  BreakageEvent event;
  event.time = 0.15 + 1e-6 * k;
  event.step = 15000000 + 5000 * k;
  event.parent_id = 17 + k;
  event.parent_diameter = 120e-6;
  event.q = 3e8 + k;
  event.strength = 2.9e8;
  event.fragment_ids = {8000 + 4 * k, 8001 + 4 * k, 8002 + 4 * k, 8003 + 4 * k};
  event.position = {1e-3 * k, 2e-4, 3e-4};
  return event;
}

void expect_same_event(const BreakageEvent& a, const BreakageEvent& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.parent_id, b.parent_id);
  EXPECT_EQ(a.parent_diameter, b.parent_diameter);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.strength, b.strength);
  EXPECT_EQ(a.fragment_ids, b.fragment_ids);
  EXPECT_EQ(a.position, b.position);
}

TEST(RunFileEvents, BreakageEventsRoundTripAndTruncate) {
  ScratchDirectory scratch;
  {
    RunFile run = RunFile::create(scratch.path(), small_settings());
    for (int k = 0; k < 5; ++k)
      run.append_breakage(make_event(k));
    EXPECT_EQ(run.breakage_events(), 5u);
  }
  {
    RunFile run = RunFile::open(scratch.path(), Access::append);
    const std::vector<BreakageEvent> events = run.read_breakage_events();
    ASSERT_EQ(events.size(), 5u);
    for (int k = 0; k < 5; ++k)
      expect_same_event(events[static_cast<size_t>(k)], make_event(k));
    run.truncate_breakage_events(2);
    run.append_breakage(make_event(9));
  }
  RunFile run = RunFile::open(scratch.path(), Access::read_only);
  const std::vector<BreakageEvent> events = run.read_breakage_events();
  ASSERT_EQ(events.size(), 3u);
  expect_same_event(events[1], make_event(1));
  expect_same_event(events[2], make_event(9));
}

// Runs `body` in a child process, which must end it with ::_exit(0): no
// destructor, no HDF5 atexit handler, no flush, which is what a killed run
// leaves behind. Returns the child's exit status (3 if body threw, 4 if it
// returned).
template <class Body>
int in_dying_child(Body body) {
  const pid_t child = ::fork();
  if (child == 0) {
    try {
      body();
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(4);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RunFileCrash, ReopenedFileHasExactlyTheFlushedRows) {
  ScratchDirectory scratch;
  const int status = in_dying_child([&] {
    RunFile run = RunFile::create(scratch.path(), small_settings());
    for (size_t row = 0; row < 10; ++row)
      run.append_row(make_row(default_width, row));
    run.append_breakage(make_event(0));
    run.flush();
    for (size_t row = 10; row < 17; ++row)
      run.append_row(make_row(default_width, row));
    run.append_breakage(make_event(1));
    ::_exit(0);
  });
  ASSERT_EQ(status, 0);
  RunFile run = RunFile::open(scratch.path(), Access::read_only);
  EXPECT_EQ(run.series_rows(), 10u);
  EXPECT_EQ(run.read_series("time").back(), 9.0);
  EXPECT_EQ(run.breakage_events(), 1u);
}

TEST(RunFileCrash, AutomaticFlushesAndSnapshotsSurviveToo) {
  ScratchDirectory scratch;
  const testing::SnapshotData snapshot = testing::make_snapshot(20, 30, 5);
  const int status = in_dying_child([&] {
    RunFileSettings settings = small_settings();
    settings.chunk_rows = 8;
    RunFile run = RunFile::create(scratch.path(), settings);
    for (size_t row = 0; row < 20; ++row)
      run.append_row(make_row(default_width, row));  // flushed at 8, 16
    run.write_snapshot(snapshot.view());             // flushes rows 16–19 with it
    for (size_t row = 20; row < 23; ++row)
      run.append_row(make_row(default_width, row));
    ::_exit(0);
  });
  ASSERT_EQ(status, 0);
  {
    RunFile run = RunFile::open(scratch.path(), Access::read_only);
    EXPECT_EQ(run.series_rows(), 20u);
    ASSERT_EQ(run.snapshots().size(), 1u);
    EXPECT_EQ(run.read_snapshot(1).position, snapshot.position);
  }
  // And the crashed file resumes: the last checkpoint was at row 16.
  RunFile run = RunFile::open(scratch.path(), Access::append);
  run.rewind(16, 0, snapshot.step - 1);
  run.append_row(make_row(default_width, 99));
  run.close();
  RunFile reopened = RunFile::open(scratch.path(), Access::read_only);
  EXPECT_EQ(reopened.series_rows(), 17u);
  EXPECT_EQ(reopened.read_series("time").back(), 99.0);
  EXPECT_TRUE(reopened.snapshots().empty());
}

TEST(RunFileCrash, KilledDuringFlushesKeepsEarlierRowsOrSaysItIsDamaged) {
  // SIGKILL at an arbitrary moment of a writer that does little but flush.
  // HDF5 1.10 has no journal, so a kill inside a flush may damage the file
  // (about 1 kill in 40 here; see run_file.hpp). What must hold: the file
  // opens, or reading it throws an OutputError; every column has the same
  // length, a whole number of flushes; every row before the last flush is
  // exact.
  int intact = 0;
  for (int trial = 0; trial < 5; ++trial) {
    ScratchDirectory scratch;
    const fs::path ready = scratch.path() / "ready";
    const pid_t child = ::fork();
    if (child == 0) {
      try {
        RunFile run = RunFile::create(scratch.path() / "run", small_settings());
        for (size_t row = 0;; ++row) {
          run.append_row(make_row(default_width, row));
          if (row % 100 == 99) run.flush();
          if (row == 99) std::ofstream(ready).put('1');
        }
      } catch (...) {
        ::_exit(3);
      }
    }
    for (int wait = 0; wait < 1000 && !fs::exists(ready); ++wait) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20 + 37 * trial));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself";
    try {
      RunFile run = RunFile::open(scratch.path() / "run", Access::read_only);
      const size_t rows = run.series_rows();
      ASSERT_GE(rows, 100u);
      EXPECT_EQ(rows % 100, 0u) << "trial " << trial;
      bool last_flush_exact = true;
      for (size_t c = 0; c < default_width; ++c) {
        const std::vector<double> column = run.read_series(run.series_columns()[c]);
        ASSERT_EQ(column.size(), rows);
        for (size_t row = 0; row < rows; ++row) {
          if (row + 100 >= rows) {
            last_flush_exact = last_flush_exact && column[row] == make_row(default_width, row)[c];
          } else {
            ASSERT_EQ(column[row], make_row(default_width, row)[c])
                << "row " << row << " column " << c;
          }
        }
      }
      intact += last_flush_exact ? 1 : 0;
    } catch (const OutputError& error) {
      std::printf("trial %d: damage reported: %s\n", trial, error.what());
    }
  }
  std::printf("%d of 5 files intact after SIGKILL during flushes\n", intact);
}

}  // namespace
}  // namespace gouge::output
