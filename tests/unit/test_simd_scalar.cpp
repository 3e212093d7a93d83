// The SIMD pair kernels against the scalar reference (DESIGN §2: to 1e-12
// relative on random contacts). 100 000 isolated pairs of spheres, radii
// 45–75 µm, overlaps log-uniform from 1e-5 to 1e-2 of the smaller radius (2% of
// the pairs apart but within the skin), random normal directions, velocities
// (~1 m/s) and spins (~1e4 rad/s), three materials with different E, ν and six
// (μ, e) pair combinations (μ from 0 to 1), so that sticking and sliding
// contacts and pairs out of contact are mixed in every batch. One scalar step
// gives each contact a nonzero spring (and separates some of the shallowest).
// Then every kernel this processor runs (sse4.2, avx2, avx512) must give each
// particle's scalar force and torque to 1e-12 relative to that particle's own
// force (torque against |F| r), both for a force evaluation at fixed history and
// for a step that advances it (springs compared to 1e-12 of their own length).
//
// The kernels are compiled without FMA contraction, so they perform the same
// IEEE operations as the scalar reference lane by lane and in fact agree
// bitwise; with contraction the shallow contacts would differ by ~1e-7 of their
// force, because δ = (r_i + r_j) − |x_j − x_i| turns a last-bit difference in
// the distance into ~1e-20 m of overlap.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "physics.hpp"

namespace gouge::test {
namespace {

constexpr int pair_count = 100000;

std::unique_ptr<Simulation> random_contacts() {
  MaterialTable materials;
  const int m0 = materials.add({"a", 65e9, 0.25, 2900.0});
  const int m1 = materials.add({"b", 30e9, 0.2, 2500.0});
  const int m2 = materials.add({"c", 120e9, 0.35, 4000.0});
  materials.set_interaction(m0, m0, {0.05, 0.5});
  materials.set_interaction(m0, m1, {0.3, 0.87});
  materials.set_interaction(m1, m1, {1.0, 0.95});
  materials.set_interaction(m0, m2, {0.0, 1.0});
  materials.set_interaction(m1, m2, {0.5, 0.7});
  materials.set_interaction(m2, m2, {0.2, 0.87});
  SimulationSettings settings;
  settings.time_step = 1e-8;
  settings.skin = 5e-6;
  settings.threads = 2;
  settings.force_kernel = ForceKernel::scalar;
  auto sim = std::make_unique<Simulation>(settings, std::move(materials));

  std::mt19937_64 random(777);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double spacing = 400e-6;  // m between pair centres: pairs never meet
  const int side = static_cast<int>(std::ceil(std::cbrt(pair_count)));
  for (int p = 0; p < pair_count; ++p) {
    const Eigen::Vector3d centre(spacing * (p % side), spacing * ((p / side) % side),
                                 spacing * (p / (side * side)));
    const double r1 = 45e-6 + 30e-6 * uniform(random), r2 = 45e-6 + 30e-6 * uniform(random);
    // δ log-uniform in [1e-5, 1e-2] of the smaller radius; 2% of the pairs start
    // apart by up to 2 µm (within the skin: in the list, masked out).
    const double overlap = uniform(random) < 0.02
                               ? -2e-6 * uniform(random)
                               : std::min(r1, r2) * std::pow(10.0, -5.0 + 3.0 * uniform(random));
    Eigen::Vector3d n(gauss(random), gauss(random), gauss(random));
    n.normalize();
    const auto velocity = [&] {
      return Eigen::Vector3d(gauss(random), gauss(random), gauss(random));
    };
    const auto spin = [&] {
      return Eigen::Vector3d(1e4 * gauss(random), 1e4 * gauss(random), 1e4 * gauss(random));
    };
    const int ma = static_cast<int>(uniform(random) * 3.0),
              mb = static_cast<int>(uniform(random) * 3.0);
    // Centred on the site: every sphere surface stays within 150 µm of it, so pairs never meet.
    sim->add_particle({centre - 0.5 * (r1 + r2 - overlap) * n, velocity(), spin(), r1, ma});
    sim->add_particle({centre + 0.5 * (r1 + r2 - overlap) * n, velocity(), spin(), r2, mb});
  }
  sim->step();  // scalar: every touching pair gets a spring ξ = u_t dt
  return sim;
}

struct Snapshot {
  std::vector<std::int64_t> id;
  std::vector<Eigen::Vector3d> force, torque;
};
Snapshot snapshot(const Simulation& sim) {
  const auto& p = sim.particles();
  Snapshot s;
  for (std::size_t q = 0; q < p.size(); ++q) {
    s.id.push_back(p.id[q]);
    s.force.emplace_back(p.force_x[q], p.force_y[q], p.force_z[q]);
    s.torque.emplace_back(p.torque_x[q], p.torque_y[q], p.torque_z[q]);
  }
  return s;
}

// Largest |ΔF|/|F| and |ΔT|/(|F| r) over all particles, with |F| the scalar
// reference's own force on the particle; a particle the reference leaves
// force-free must get exactly zero.
double worst_difference(const Simulation& sim, const Snapshot& reference, const Snapshot& got) {
  const auto& p = sim.particles();
  double worst = 0.0;
  for (std::size_t q = 0; q < reference.id.size(); ++q) {
    EXPECT_EQ(reference.id[q], got.id[q]);
    const double own = reference.force[q].norm();
    const double force_error = (got.force[q] - reference.force[q]).norm();
    const double torque_error = (got.torque[q] - reference.torque[q]).norm();
    if (own == 0.0) {
      EXPECT_EQ(force_error, 0.0);
      EXPECT_EQ(torque_error, 0.0);
      continue;
    }
    worst = std::max({worst, force_error / own, torque_error / (own * p.radius[q])});
  }
  return worst;
}

// Largest |Δξ|/|ξ| over the pairs (a zero reference spring must stay zero).
double worst_spring_difference(const Simulation& reference, const Simulation& got) {
  const PairList &a = reference.pairs(), &b = got.pairs();
  double worst = 0.0;
  for (std::size_t k = 0; k < a.count; ++k) {
    EXPECT_EQ(a.first[k], b.first[k]);
    EXPECT_EQ(a.second[k], b.second[k]);
    const double length = std::hypot(a.spring_x[k], a.spring_y[k], a.spring_z[k]);
    const double difference =
        std::hypot(a.spring_x[k] - b.spring_x[k], a.spring_y[k] - b.spring_y[k],
                   a.spring_z[k] - b.spring_z[k]);
    if (length == 0.0) {
      EXPECT_EQ(difference, 0.0);
      continue;
    }
    worst = std::max(worst, difference / length);
  }
  return worst;
}

std::vector<ForceKernel> simd_kernels() {
  std::vector<ForceKernel> kernels;
  for (ForceKernel k : {ForceKernel::sse4_2, ForceKernel::avx2, ForceKernel::avx512})
    if (force_kernel_available(k)) kernels.push_back(k);
  return kernels;
}

TEST(SimdScalar, RandomContactsAtFixedHistory) {
  auto sim = random_contacts();
  ASSERT_EQ(sim->pairs().count, static_cast<std::size_t>(pair_count));

  // The sample covers what it should: sticking and sliding contacts, a few separated.
  const auto& p = sim->particles();
  const auto& pairs = sim->pairs();
  int sliding = 0, sticking = 0, apart = 0;
  for (std::size_t k = 0; k < pairs.count; ++k) {
    const auto i = static_cast<std::size_t>(pairs.first[k]),
               j = static_cast<std::size_t>(pairs.second[k]);
    const Eigen::Vector3d d(p.position_x[j] - p.position_x[i], p.position_y[j] - p.position_y[i],
                            p.position_z[j] - p.position_z[i]);
    if (d.norm() >= pairs.radius_sum[k]) {
      ++apart;
      continue;
    }
    const Eigen::Vector3d n = d.normalized(), f(p.force_x[i], p.force_y[i], p.force_z[i]);
    // Sliding: F_t = μ|F_n| exactly (sticking adds −γ_t u_t to −k_t ξ and may exceed it, as in
    // LIGGGHTS).
    const double f_n = std::abs(f.dot(n)), f_t = (f - f.dot(n) * n).norm();
    if (pairs.friction[k] > 0.0 && std::abs(f_t - pairs.friction[k] * f_n) <= 1e-9 * f_t)
      ++sliding;
    else
      ++sticking;
  }
  std::printf("contacts: %d sliding, %d sticking, %d apart\n", sliding, sticking, apart);
  EXPECT_GT(sliding, pair_count / 10);
  EXPECT_GT(sticking, pair_count / 10);
  EXPECT_GT(apart, 0);

  sim->compute_forces();
  const Snapshot reference = snapshot(*sim);
  const auto kernels = simd_kernels();
  EXPECT_FALSE(kernels.empty()) << "no SIMD kernel runs here: nothing compared";
  for (ForceKernel kernel : kernels) {
    sim->set_force_kernel(kernel);
    sim->compute_forces();
    const double worst = worst_difference(*sim, reference, snapshot(*sim));
    std::printf("%s vs scalar: worst relative difference %.3e\n", force_kernel_name(kernel).c_str(),
                worst);
    EXPECT_LT(worst, 1e-12) << force_kernel_name(kernel);
    sim->set_force_kernel(ForceKernel::scalar);
  }
}

TEST(SimdScalar, RandomContactsOneStep) {
  auto reference = random_contacts();
  reference->step();  // scalar
  const Snapshot expected = snapshot(*reference);
  for (ForceKernel kernel : simd_kernels()) {
    auto sim = random_contacts();
    sim->set_force_kernel(kernel);
    sim->step();
    ASSERT_EQ(sim->pairs().count, reference->pairs().count);
    const double worst = worst_difference(*sim, expected, snapshot(*sim));
    const double spring_worst = worst_spring_difference(*reference, *sim);
    std::printf("%s vs scalar after a step: forces %.3e, springs %.3e relative\n",
                force_kernel_name(kernel).c_str(), worst, spring_worst);
    EXPECT_LT(worst, 1e-12) << force_kernel_name(kernel);
    EXPECT_LT(spring_worst, 1e-12) << force_kernel_name(kernel);
  }
}

}  // namespace
}  // namespace gouge::test
