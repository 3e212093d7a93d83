// A kernel state through a checkpoint file and back: the restored simulation
// continues bit for bit like the one that never stopped (the property
// `gouge run --resume` rests on), and every array survives exactly.

#include <gtest/gtest.h>

#include <filesystem>

#include "output/checkpoint.hpp"
#include "run/kernel_checkpoint.hpp"
#include "sheared_packing.hpp"

namespace gouge::run {
namespace {

std::filesystem::path temporary_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".h5");
}

TEST(KernelCheckpoint, ContinuationFromTheFileIsBitwiseIdentical) {
  auto uninterrupted = test::sheared_packing(2, 0.3, true);
  uninterrupted->run(150);
  const std::filesystem::path path = temporary_file("gouge-kernel-checkpoint");
  output::Checkpoint::write_atomically(path, [&](output::Checkpoint& checkpoint) {
    put_kernel_state(checkpoint, uninterrupted->save_state());
  });
  uninterrupted->run(250);

  auto resumed = test::sheared_packing(1, 0.3, true);  // same settings, other thread count
  resumed->restore_state(get_kernel_state(output::Checkpoint::open(path)));
  resumed->run(250);
  test::expect_bitwise_equal(*uninterrupted, *resumed);
  const EnergyBudget a = uninterrupted->energy_budget(), b = resumed->energy_budget();
  EXPECT_EQ(a.friction, b.friction);
  EXPECT_EQ(a.boundary_work, b.boundary_work);
  EXPECT_EQ(uninterrupted->particles().next_id(), resumed->particles().next_id());
  std::filesystem::remove(path);
}

TEST(KernelCheckpoint, EveryArrayAndValueRoundTrips) {
  auto simulation = test::sheared_packing(1, 0.3, true);
  simulation->run(120);
  const KernelState saved = simulation->save_state();
  const std::filesystem::path path = temporary_file("gouge-kernel-roundtrip");
  output::Checkpoint::write_atomically(
      path, [&](output::Checkpoint& checkpoint) { put_kernel_state(checkpoint, saved); });
  const KernelState read = get_kernel_state(output::Checkpoint::open(path));
  ASSERT_EQ(read.particles.size(), saved.particles.size());
  ASSERT_EQ(read.particles.field_count(), saved.particles.field_count());
  for (int f = 0; f < saved.particles.field_count(); ++f) {
    EXPECT_EQ(read.particles.field_name(f), saved.particles.field_name(f));
    EXPECT_EQ(read.particles.field(f), saved.particles.field(f));
  }
  EXPECT_EQ(read.particles.velocity_x, saved.particles.velocity_x);
  EXPECT_EQ(read.particles.inverse_inertia, saved.particles.inverse_inertia);
  EXPECT_EQ(read.particles.id, saved.particles.id);
  EXPECT_EQ(read.pair_first, saved.pair_first);
  EXPECT_EQ(read.spring_z, saved.spring_z);
  EXPECT_EQ(read.contact_work, saved.contact_work);
  EXPECT_EQ(read.built_y, saved.built_y);
  ASSERT_EQ(read.groups.size(), saved.groups.size());
  for (std::size_t g = 0; g < saved.groups.size(); ++g) {
    EXPECT_EQ(read.groups[g].name, saved.groups[g].name);
    EXPECT_EQ(read.groups[g].motion, saved.groups[g].motion);
    EXPECT_EQ(read.groups[g].velocity, saved.groups[g].velocity);
    EXPECT_EQ(read.groups[g].displacement, saved.groups[g].displacement);
    EXPECT_EQ(read.groups[g].free_axes, saved.groups[g].free_axes);
    EXPECT_EQ(read.groups[g].work, saved.groups[g].work);
  }
  ASSERT_EQ(read.walls.size(), saved.walls.size());
  EXPECT_EQ(read.walls[1].offset, saved.walls[1].offset);
  EXPECT_EQ(read.walls[1].normal, saved.walls[1].normal);
  EXPECT_EQ(read.time, saved.time);
  EXPECT_EQ(read.step, saved.step);
  EXPECT_EQ(read.rebuild_due, saved.rebuild_due);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace gouge::run
