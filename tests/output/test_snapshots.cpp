// Snapshots in the run file: what is written reads back, arrays may be left
// out, 3-vectors may come as components, bad sizes are refused before
// anything is written, and a resume removes the snapshots after its
// checkpoint.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <string>

#include "output/output_error.hpp"
#include "output/run_file.hpp"
#include "output_test_support.hpp"

namespace gouge::output {
namespace {

namespace fs = std::filesystem;
using testing::make_snapshot;
using testing::ScratchDirectory;
using testing::SnapshotData;

void expect_same(const Snapshot& read, const SnapshotData& written) {
  EXPECT_EQ(read.time, written.time);
  EXPECT_EQ(read.step, written.step);
  EXPECT_EQ(read.id, written.id);
  EXPECT_EQ(read.position, written.position);
  EXPECT_EQ(read.radius, written.radius);
  EXPECT_EQ(read.velocity, written.velocity);
  EXPECT_EQ(read.generation, written.generation);
  EXPECT_EQ(read.strength, written.strength);
  EXPECT_EQ(read.octahedral_stress, written.octahedral_stress);
  EXPECT_EQ(read.potential_energy, written.potential_energy);
  EXPECT_EQ(read.material, written.material);
  EXPECT_EQ(read.pair, written.pair);
  EXPECT_EQ(read.normal_force, written.normal_force);
  EXPECT_EQ(read.tangential_force, written.tangential_force);
}

TEST(RunFileSnapshots, WrittenSnapshotsReadBackAfterReopening) {
  ScratchDirectory scratch;
  // 20000 particles: more than one chunk of a compressed snapshot array.
  const SnapshotData first = make_snapshot(20000, 50000, 1, 0.01, 1000000);
  const SnapshotData second = make_snapshot(7, 3, 2, 0.02, 2000000);
  {
    RunFile run = RunFile::create(scratch.path(), RunFileSettings{});
    EXPECT_EQ(run.write_snapshot(first.view()), 1);
    EXPECT_EQ(run.write_snapshot(second.view()), 2);
  }
  RunFile run = RunFile::open(scratch.path(), Access::read_only);
  ASSERT_EQ(run.snapshots().size(), 2u);
  const SnapshotSummary& summary = run.snapshots()[0];
  EXPECT_EQ(summary.index, 1);
  EXPECT_EQ(summary.particles, 20000u);
  EXPECT_EQ(summary.contacts, 50000u);
  EXPECT_EQ(summary.particle_arrays.size(), 9u);
  EXPECT_EQ(summary.contact_arrays.size(), 3u);
  expect_same(run.read_snapshot(1), first);
  expect_same(run.read_snapshot(2), second);
  EXPECT_THROW(run.read_snapshot(3), OutputError);
}

// A run killed while writing a snapshot can leave its group linked but not
// whole (here: a group with none of its attributes or arrays). Only the newest
// can be such, and it is newer than the last checkpoint: opened for appending
// it is dropped, and the resumed run writes it again under the same index;
// read only it is passed over. The same in an older snapshot is damage.
TEST(RunFileSnapshots, AnUnfinishedNewestSnapshotIsDroppedAndWrittenAgain) {
  ScratchDirectory scratch;
  const SnapshotData first = make_snapshot(7, 3, 1, 0.01, 1000000);
  const SnapshotData second = make_snapshot(5, 2, 2, 0.02, 2000000);
  RunFile::create(scratch.path(), RunFileSettings{}).write_snapshot(first.view());
  const std::filesystem::path file = scratch.path() / "run.h5";
  const auto add_unfinished = [&](const char* name) {
    const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Gclose(H5Gcreate2(h5, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Fclose(h5);
  };
  add_unfinished("/snapshots/000002");
  {
    const RunFile run = RunFile::open(scratch.path(), Access::read_only);
    ASSERT_EQ(run.snapshots().size(), 1u);
    EXPECT_EQ(run.snapshots()[0].index, 1);
  }
  {
    RunFile run = RunFile::open(scratch.path(), Access::append);
    ASSERT_EQ(run.snapshots().size(), 1u);
    EXPECT_EQ(run.write_snapshot(second.view()), 2);
  }
  {
    const RunFile run = RunFile::open(scratch.path(), Access::read_only);
    ASSERT_EQ(run.snapshots().size(), 2u);
    expect_same(run.read_snapshot(1), first);
    expect_same(run.read_snapshot(2), second);
  }

  // Not the newest: damage, refused by name.
  add_unfinished("/snapshots/000000");
  try {
    RunFile::open(scratch.path(), Access::append);
    ADD_FAILURE() << "an unreadable older snapshot was accepted";
  } catch (const OutputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("/snapshots/000000"), std::string::npos) << message;
  }
}

TEST(RunFileSnapshots, UncompressedSnapshotsReadBackToo) {
  ScratchDirectory scratch;
  RunFileSettings settings;
  settings.snapshot_compression_level = 0;
  const SnapshotData data = make_snapshot(100, 200, 3);
  RunFile::create(scratch.path(), settings).write_snapshot(data.view());
  expect_same(RunFile::open(scratch.path(), Access::read_only).read_snapshot(1), data);
}

TEST(RunFileSnapshots, VectorsGivenAsComponentsAreStoredInterleaved) {
  ScratchDirectory scratch;
  const SnapshotData data = make_snapshot(40000, 0, 4);
  std::vector<double> x, y, z;
  for (size_t k = 0; k < data.id.size(); ++k) {
    x.push_back(data.position[3 * k]);
    y.push_back(data.position[3 * k + 1]);
    z.push_back(data.position[3 * k + 2]);
  }
  SnapshotView view = data.view();
  view.position = VectorField{{}, x, y, z};
  RunFile run = RunFile::create(scratch.path(), RunFileSettings{});
  run.write_snapshot(view);
  EXPECT_EQ(run.read_snapshot(1).position, data.position);
}

TEST(RunFileSnapshots, OptionalArraysMayBeLeftOut) {
  ScratchDirectory scratch;
  const SnapshotData data = make_snapshot(10, 0, 5);
  SnapshotView view;
  view.time = 1.5;
  view.step = 7;
  view.id = data.id;
  view.position.interleaved = data.position;
  view.radius = data.radius;
  RunFile run = RunFile::create(scratch.path(), RunFileSettings{});
  run.write_snapshot(view);
  const SnapshotSummary& summary = run.snapshots().front();
  EXPECT_EQ(summary.particle_arrays, (std::vector<std::string>{"id", "position", "radius"}));
  EXPECT_EQ(summary.contact_arrays, std::vector<std::string>{"pair"});
  const Snapshot read = run.read_snapshot(1);
  EXPECT_EQ(read.radius, data.radius);
  EXPECT_TRUE(read.velocity.empty());
  EXPECT_TRUE(read.pair.empty());
}

TEST(RunFileSnapshots, ScalarTangentialForceIsOneColumn) {
  ScratchDirectory scratch;
  SnapshotData data = make_snapshot(10, 4, 6);
  data.tangential_force = {1.0, 2.0, 3.0, 4.0};
  SnapshotView view = data.view();
  view.tangential_components = 1;
  RunFile::create(scratch.path(), RunFileSettings{}).write_snapshot(view);
  RunFile run = RunFile::open(scratch.path(), Access::read_only);
  EXPECT_EQ(run.snapshots().front().tangential_components, 1);
  EXPECT_EQ(run.read_snapshot(1).tangential_force, data.tangential_force);
}

TEST(RunFileSnapshots, EmptySnapshotIsAllowed) {
  ScratchDirectory scratch;
  RunFile run = RunFile::create(scratch.path(), RunFileSettings{});
  run.write_snapshot(SnapshotView{});
  EXPECT_EQ(run.snapshots().front().particles, 0u);
  EXPECT_TRUE(run.read_snapshot(1).position.empty());
}

TEST(RunFileSnapshots, WrongSizesAreRefusedBeforeWriting) {
  ScratchDirectory scratch;
  const SnapshotData data = make_snapshot(10, 5, 7);
  RunFile run = RunFile::create(scratch.path(), RunFileSettings{});
  const auto expect_refused = [&](SnapshotView view, const std::string& word) {
    try {
      run.write_snapshot(view);
      ADD_FAILURE() << "a snapshot with a bad '" << word << "' was accepted";
    } catch (const OutputError& error) {
      EXPECT_NE(std::string(error.what()).find(word), std::string::npos) << error.what();
    }
  };
  SnapshotView view = data.view();
  view.radius = view.radius.first(9);
  expect_refused(view, "radius");
  view = data.view();
  view.velocity.interleaved = view.velocity.interleaved.first(29);
  expect_refused(view, "velocity");
  view = data.view();
  view.position.interleaved = {};
  expect_refused(view, "position");
  view = data.view();
  view.pair = view.pair.first(9);
  expect_refused(view, "pair");
  view = data.view();
  view.tangential_components = 2;
  expect_refused(view, "tangential_components");
  view = data.view();
  view.generation = view.generation.first(3);
  expect_refused(view, "generation");
  // Nothing half-written was left behind.
  EXPECT_TRUE(run.snapshots().empty());
  EXPECT_EQ(run.write_snapshot(data.view()), 1);
}

TEST(RunFileSnapshots, ResumeRemovesLaterSnapshotsAndNumbersOn) {
  ScratchDirectory scratch;
  {
    RunFile run = RunFile::create(scratch.path(), RunFileSettings{});
    for (int k = 1; k <= 4; ++k) {
      run.write_snapshot(make_snapshot(5, 2, k, 0.001 * k, 1000 * k).view());
    }
  }
  RunFile run = RunFile::open(scratch.path(), Access::append);
  run.remove_snapshots_after(2500);  // the checkpoint was at step 2500
  ASSERT_EQ(run.snapshots().size(), 2u);
  EXPECT_EQ(run.write_snapshot(make_snapshot(5, 2, 9, 0.003, 3000).view()), 3);
  run.close();
  RunFile reopened = RunFile::open(scratch.path(), Access::read_only);
  ASSERT_EQ(reopened.snapshots().size(), 3u);
  EXPECT_EQ(reopened.snapshots()[2].step, 3000);
  expect_same(reopened.read_snapshot(3), make_snapshot(5, 2, 9, 0.003, 3000));
}

}  // namespace
}  // namespace gouge::output
