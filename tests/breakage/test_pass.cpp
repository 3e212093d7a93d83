// The breakage pass on a layer at 10 MPa (a quarter of shear8k, sheared):
// over many passes with weak grains, every pass conserves mass to 1e-12 and
// linear momentum, never raises the elastic energy, keeps the contact history
// of the pairs it did not touch, and leaves every fragment inside the box; a
// relaxation that cannot converge gives the break up and changes nothing; the
// pass gives the same bits on 1 and 2 threads.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <utility>

#include "gouge/breakage/pass.hpp"
#include "sheared_packing.hpp"

namespace gouge::breakage {
namespace {

BreakageSettings weak_grains(double critical_strength = 15e6) {
  BreakageSettings settings;
  // Weak grains: at 15 MPa some tens break in each pass at 10 MPa, at 30 MPa about ten.
  settings.law = {critical_strength, 2.17, 250e-6};
  settings.min_diameter = 60e-6;
  settings.fragment_material = 0;
  settings.relaxation = {1e-3, 1000};
  return settings;
}

struct Totals {
  double mass = 0.0;
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  double momentum_scale = 0.0;  // Σ m |v|
};

Totals totals(const Simulation& simulation) {
  const ParticleStore& p = simulation.particles();
  Totals t;
  for (std::size_t q = 0; q < p.size(); ++q) {
    if (p.group[q] >= 0) continue;
    const double m = 1.0 / p.inverse_mass[q];
    const Eigen::Vector3d v{p.velocity_x[q], p.velocity_y[q], p.velocity_z[q]};
    t.mass += m;
    t.momentum += m * v;
    t.momentum_scale += m * v.norm();
  }
  return t;
}

using PairKey = std::pair<std::int64_t, std::int64_t>;

// Springs of the pairs in contact (δ > 0 in the last force pass), by (smaller
// id, larger id), signed for that order.
std::map<PairKey, Eigen::Vector3d> springs_by_ids(const Simulation& simulation) {
  const ParticleStore& p = simulation.particles();
  const PairList& pairs = simulation.pairs();
  std::map<PairKey, Eigen::Vector3d> springs;
  for (std::size_t k = 0; k < pairs.count; ++k) {
    if (!(pairs.results[k].half_overlap > 0.0)) continue;
    const std::int64_t a = p.id[static_cast<std::size_t>(pairs.first[k])];
    const std::int64_t b = p.id[static_cast<std::size_t>(pairs.second[k])];
    const Eigen::Vector3d spring{pairs.spring_x[k], pairs.spring_y[k], pairs.spring_z[k]};
    springs[{std::min(a, b), std::max(a, b)}] = a < b ? spring : Eigen::Vector3d(-spring);
  }
  return springs;
}

std::map<std::int64_t, Eigen::Vector3d> positions_by_id(const Simulation& simulation) {
  const ParticleStore& p = simulation.particles();
  std::map<std::int64_t, Eigen::Vector3d> positions;
  for (std::size_t q = 0; q < p.size(); ++q)
    positions[p.id[q]] = {p.position_x[q], p.position_y[q], p.position_z[q]};
  return positions;
}

TEST(BreakagePass, InvariantsOverManyPassesOnALayerAtTenMegapascals) {
  auto simulation = test::sheared_packing(2);
  std::mt19937_64 random(2024);
  const BreakageSettings settings = weak_grains(30e6);
  assign_strengths(*simulation, settings.law, random);
  PassBuffers buffers;
  std::int64_t broken = 0, given_up = 0;
  for (int pass = 0; pass < 8; ++pass) {
    SCOPED_TRACE(pass);
    simulation->run(250);
    const Totals before = totals(*simulation);
    const double elastic_before = simulation->elastic_energy();
    const auto springs_before = springs_by_ids(*simulation);
    const auto positions_before = positions_by_id(*simulation);
    // The hardest a grain presses a side wall before the pass, as a fraction of its radius.
    double wall_pressing = 0.0;
    for (std::size_t q = 0; q < simulation->particles().size(); ++q) {
      const ParticleStore& p = simulation->particles();
      if (p.group[q] >= 0) continue;
      const double r = p.radius[q];
      wall_pressing =
          std::max({wall_pressing, (r - p.position_z[q]) / r, (p.position_z[q] + r - 0.8e-3) / r,
                    (r - p.position_x[q]) / r, (p.position_x[q] + r - 2.75e-3) / r});
    }

    const PassResult result = breakage_pass(*simulation, settings, random, buffers);
    broken += static_cast<std::int64_t>(result.broken.size());
    given_up += result.given_up;
    simulation->rebuild_neighbours();
    simulation->compute_forces();

    const Totals after = totals(*simulation);
    EXPECT_NEAR(after.mass, before.mass, 1e-12 * before.mass);
    EXPECT_LE((after.momentum - before.momentum).norm(), 1e-12 * before.momentum_scale);
    EXPECT_LE(simulation->elastic_energy(), elastic_before * (1.0 + 1e-12));

    // Untouched pairs: both particles still there and not moved by the pass.
    const auto positions_after = positions_by_id(*simulation);
    const auto springs_after = springs_by_ids(*simulation);
    std::size_t kept = 0;
    for (const auto& [key, spring] : springs_before) {
      const auto a = positions_after.find(key.first), b = positions_after.find(key.second);
      if (a == positions_after.end() || b == positions_after.end()) continue;  // a parent
      if (a->second != positions_before.at(key.first) ||
          b->second != positions_before.at(key.second))
        continue;  // moved by a relaxation
      const auto found = springs_after.find(key);
      ASSERT_NE(found, springs_after.end());
      EXPECT_EQ(found->second, spring);
      ++kept;
    }
    EXPECT_GT(kept, 100u);  // the check has pairs to look at

    // Fragments inside the box: between the plates, and pressing the walls no
    // harder than the grains already did (with a margin of half of that).
    const ParticleStore& p = simulation->particles();
    double bottom = INFINITY, top = -INFINITY;
    for (std::size_t q = 0; q < p.size(); ++q) {
      if (p.group[q] == 0) bottom = std::min(bottom, p.position_y[q]);
      if (p.group[q] == 1) top = std::max(top, p.position_y[q]);
    }
    for (const BreakageRecord& record : result.broken) {
      for (const std::int64_t id : record.fragment_ids) {
        const auto q = static_cast<std::size_t>(simulation->index_of(id));
        const double r = p.radius[q], slack = 1.5 * wall_pressing * r;
        EXPECT_GT(p.position_y[q], bottom);
        EXPECT_LT(p.position_y[q], top);
        EXPECT_GE(p.position_z[q] - r, -slack);
        EXPECT_LE(p.position_z[q] + r, 0.8e-3 + slack);
        EXPECT_GE(p.position_x[q] - r, -slack);  // the quarter packing has walls in x
        EXPECT_LE(p.position_x[q] + r, 2.75e-3 + slack);
      }
    }
  }
  std::printf("%lld grains broken over 8 passes, %lld breaks given up\n",
              static_cast<long long>(broken), static_cast<long long>(given_up));
  EXPECT_LT(given_up, broken);
  EXPECT_GT(broken, 10);
}

TEST(BreakagePass, ARelaxationThatCannotConvergeChangesNothing) {
  auto simulation = test::sheared_packing(1);
  std::mt19937_64 random(3);
  BreakageSettings settings = weak_grains();
  settings.relaxation.max_iterations = 1;
  assign_strengths(*simulation, settings.law, random);
  simulation->run(200);
  const auto positions_before = positions_by_id(*simulation);
  const std::size_t count = simulation->particles().size();
  PassBuffers buffers;
  const PassResult result = breakage_pass(*simulation, settings, random, buffers);
  EXPECT_GT(result.candidates, 0);
  EXPECT_TRUE(result.broken.empty());
  EXPECT_EQ(result.given_up, result.candidates - result.too_small);
  EXPECT_EQ(simulation->particles().size(), count);
  EXPECT_EQ(positions_by_id(*simulation), positions_before);
}

TEST(BreakagePass, SameBitsOnOneAndTwoThreads) {
  auto one = test::sheared_packing(1), two = test::sheared_packing(2);
  std::mt19937_64 random_one(8), random_two(8);
  const BreakageSettings settings = weak_grains(30e6);
  assign_strengths(*one, settings.law, random_one);
  assign_strengths(*two, settings.law, random_two);
  PassBuffers buffers_one, buffers_two;
  for (int pass = 0; pass < 3; ++pass) {
    one->run(200);
    two->run(200);
    breakage_pass(*one, settings, random_one, buffers_one);
    breakage_pass(*two, settings, random_two, buffers_two);
  }
  one->run(100);
  two->run(100);
  test::expect_bitwise_equal(*one, *two);
}

}  // namespace
}  // namespace gouge::breakage
