// Determinism and read-only-ness of the per-particle sums on the sheared
// packing of the kernel's own determinism tests (tests/unit/sheared_packing.hpp):
//  - one simulation state, stress and energy computed at 1, 2 and 4 threads:
//    bitwise equal (memcmp, no tolerance);
//  - a run that computes them every 50 steps stays bitwise equal to one that
//    does not (output never changes the trajectory);
//  - repeated calls reuse the caller's buffers (no reallocation);
//  - every q equals the invariant form of its tensor.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "cluster.hpp"
#include "sheared_packing.hpp"

namespace gouge::test {
namespace {

struct Results {
  breakage::ParticleStress stress;
  std::vector<double> energy;
  std::vector<WallContact> walls;
};

void compute(const Simulation& sim, Results& results) {
  sim.wall_contacts(results.walls);
  breakage::particle_stress(sim, results.walls, results.stress);
  breakage::particle_potential_energy(sim, results.walls, results.energy);
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(BreakageThreads, OneTwoAndFourThreadsGiveTheSameBits) {
  auto sim = sheared_packing(1, 0.3);
  sim->run(200);
  Results one;
  compute(*sim, one);
  const double* data = one.stress.xx.data();
  compute(*sim, one);  // again: the buffers are reused
  EXPECT_EQ(one.stress.xx.data(), data);

  for (const int threads : {2, 4}) {
    sim->set_threads(threads);
    ASSERT_EQ(sim->threads(), threads);
    Results many;
    compute(*sim, many);
    const breakage::ParticleStress &a = one.stress, &b = many.stress;
    EXPECT_TRUE(bitwise_equal(a.xx, b.xx)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(a.yy, b.yy)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(a.zz, b.zz)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(a.xy, b.xy)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(a.xz, b.xz)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(a.yz, b.yz)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(a.octahedral_shear, b.octahedral_shear)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(one.energy, many.energy)) << threads << " threads";
  }

  // q is the tensor's invariant; grains (not plate spheres) are mostly compressed.
  const ParticleStore& p = sim->particles();
  std::size_t grains = 0, compressed = 0;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const Eigen::Matrix3d sigma = one.stress.tensor(q);
    EXPECT_NEAR(one.stress.octahedral_shear[q], octahedral_from_components(sigma),
                1e-12 * largest(sigma));
    if (p.group[q] >= 0) continue;
    ++grains;
    compressed += sigma.trace() < 0.0 ? 1 : 0;
  }
  EXPECT_GT(compressed, grains * 9 / 10);
}

TEST(BreakageThreads, ComputingThemNeverChangesTheTrajectory) {
  auto quiet = sheared_packing(2, 0.3);
  auto observed = sheared_packing(2, 0.3);
  Results results;
  for (int block = 0; block < 4; ++block) {
    quiet->run(50);
    observed->run(50);
    compute(*observed, results);
  }
  expect_bitwise_equal(*quiet, *observed);
}

}  // namespace
}  // namespace gouge::test
