// The gather of a step does the free grains' first half of the next step ahead
// (Simulation::grains_ahead_, kernel/src/gather.cpp). That must change nothing
// a user can see:
//  - a step that integrates from the particle store (as after any write access
//    to it) gives the same bits as one that starts from what the gather did ahead;
//  - every force kernel's gather (AVX-512 has its own, gather_avx512.cpp) gives
//    the scalar kernel's bits, step after step;
//  - edits between steps (a velocity, a position, the time step) take effect in
//    the next step exactly, against x' = x + dt v for a grain in free flight.

#include <gtest/gtest.h>

#include <cstdio>

#include "physics.hpp"
#include "sheared_packing.hpp"

namespace gouge::test {
namespace {

// ~1900 sheared grains at two threads, 600 steps with several rebuilds: one
// simulation steps on from what each gather did ahead (skipping its results,
// so its store is not written), the other takes write access to the store
// before every step, so that it integrates from the store (which its steps,
// keeping their results, write).
TEST(StepAhead, IntegratingFromTheStoreGivesTheSameBits) {
  auto ahead = sheared_packing(2);
  auto from_store = sheared_packing(2);
  for (int s = 0; s < 600; ++s) {
    ahead->step(Simulation::PairResults::skip);
    [[maybe_unused]] ParticleStore& store = from_store->particles();
    from_store->step(Simulation::PairResults::keep);
  }
  ahead->step();
  from_store->step();
  EXPECT_GT(ahead->phase_times().rebuilds, 3);
  EXPECT_GT(ahead->contact_count(), 2000);
  expect_bitwise_equal(*ahead, *from_store);
}

// The SIMD kernels compute the scalar reference's operations lane for lane (no
// FMA contraction), the gather's kicks and drift included; 400 steps with
// rebuilds, at one thread, where the grains with cross slots are gathered in
// SIMD batches (their slots folded into their own sums, gather_avx512.cpp),
// and at two, where those of the second thread are late grains.
TEST(StepAhead, EveryForceKernelGivesTheScalarKernelsBits) {
  int compared = 0;
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    auto reference = sheared_packing(threads);
    reference->set_force_kernel(ForceKernel::scalar);
    reference->run(400);
    for (ForceKernel kernel : {ForceKernel::sse4_2, ForceKernel::avx2, ForceKernel::avx512}) {
      if (!force_kernel_available(kernel)) continue;
      SCOPED_TRACE(force_kernel_name(kernel));
      auto sim = sheared_packing(threads);
      sim->set_force_kernel(kernel);
      sim->run(400);
      expect_bitwise_equal(*reference, *sim);
      ++compared;
    }
  }
  if (compared == 0) GTEST_SKIP() << "no SIMD kernel runs on this processor";
}

// The pair pass takes the coefficients that depend on the materials alone from
// a table by material pair when there are at most eight material pairs, else
// from each pair's own arrays. Two grain materials of different tangential
// ratios and friction, then the same with a spare third material (nine pairs,
// no table): every kernel, one and two threads, the same bits.
TEST(StepAhead, TheMaterialPairTableGivesThePairArraysBits) {
  int compared = 0;
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    auto arrays = sheared_packing(threads, 0.0, false, 1, true, 1);
    arrays->set_force_kernel(ForceKernel::scalar);
    arrays->run(300);
    EXPECT_GT(arrays->contact_count(), 2000);
    for (ForceKernel kernel :
         {ForceKernel::scalar, ForceKernel::sse4_2, ForceKernel::avx2, ForceKernel::avx512}) {
      if (!force_kernel_available(kernel)) continue;
      SCOPED_TRACE(force_kernel_name(kernel));
      auto table = sheared_packing(threads, 0.0, false, 1, true, 0);
      table->set_force_kernel(kernel);
      table->run(300);
      expect_bitwise_equal(*arrays, *table);
      ++compared;
    }
  }
  EXPECT_GT(compared, 1);
  if (!force_kernel_available(ForceKernel::avx512))
    std::printf("no AVX-512 here: the table's permute lookup went untested\n");
}

class FreeFlight : public ::testing::Test {
 protected:
  FreeFlight() : sim(settings(), materials()) {
    id = sim.add_particle({{1e-3, 2e-3, 3e-3}, {0.4, -0.3, 0.2}, {0.0, 0.0, 0.0}, 50e-6, 0});
    sim.run(5);  // steps on from what the gathers did ahead
  }
  static SimulationSettings settings() {
    SimulationSettings s;
    s.time_step = 1e-8;
    s.skin = 5e-6;
    s.threads = 1;
    return s;
  }
  static MaterialTable materials() {
    MaterialTable table;
    table.add({"grain", youngs, poisson, density});
    return table;
  }
  Eigen::Vector3d position() const { return body(sim, id).x; }
  std::size_t index() const { return static_cast<std::size_t>(sim.index_of(id)); }

  Simulation sim;
  std::int64_t id = 0;
};

TEST_F(FreeFlight, AVelocitySetBetweenStepsMovesTheNextStep) {
  const Eigen::Vector3d before = position();
  const std::size_t q = index();
  sim.particles().velocity_x[q] = -0.7;
  sim.particles().velocity_z[q] = 0.9;
  sim.step();
  const double dt = sim.settings().time_step;
  EXPECT_EQ(position().x(), before.x() + dt * -0.7);
  EXPECT_EQ(position().y(), before.y() + dt * -0.3);
  EXPECT_EQ(position().z(), before.z() + dt * 0.9);
}

TEST_F(FreeFlight, APositionSetBetweenStepsIsWhereTheNextStepStarts) {
  const std::size_t q = index();
  const double y = sim.particles().position_y[q] + 1e-6;
  sim.particles().position_y[q] = y;
  sim.step();
  EXPECT_EQ(position().y(), y + sim.settings().time_step * -0.3);
}

TEST_F(FreeFlight, ATimeStepSetBetweenStepsIsTheNextStepsOwn) {
  const Eigen::Vector3d before = position();
  sim.set_time_step(3e-8);
  sim.step();
  EXPECT_EQ(position().x(), before.x() + 3e-8 * 0.4);
  EXPECT_EQ(position().z(), before.z() + 3e-8 * 0.2);
}

}  // namespace
}  // namespace gouge::test
