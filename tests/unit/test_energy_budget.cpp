// The energy budget (Simulation::energy_budget): every joule the contacts take
// out of the motion is accounted for as normal damping, tangential damping or
// frictional sliding, and the boundaries' work is what they put in.
//  - impacts in free space and on a wall: the kinetic energy lost equals the
//    dissipation reported, category by category where the physics separates
//    them (a frictionless impact dissipates only by normal damping);
//  - a sheared packing with plates and frictional walls: kinetic + elastic +
//    dissipated − boundary work stays at its initial value within 1% of the
//    energy that flowed through the system;
//  - head-on impacts, two spheres and sphere on wall: the budget closes to
//    rounding, the step on which a contact ends included;
//  - tracking the budget does not change the trajectory.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "physics.hpp"
#include "sheared_packing.hpp"

namespace gouge::test {
namespace {

double dissipated(const EnergyBudget& b) {
  return b.normal_damping + b.tangential_damping + b.friction;
}

// The impacts' settings: one thread, dt 0.1 ns, skin 5 µm, the budget on.
SimulationSettings impact_settings() {
  SimulationSettings settings;
  settings.time_step = 1e-10;
  settings.skin = 5e-6;
  settings.threads = 1;
  settings.track_energy = true;
  return settings;
}

// Two 60 µm spheres meet at `speed` along x with an offset in y (impact
// parameter as a fraction of 2r), restitution e, friction μ.
std::unique_ptr<Simulation> two_spheres(double speed, double offset, double friction,
                                        double restitution = 0.87) {
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  materials.set_interaction(grain, grain, {friction, restitution});
  const SimulationSettings settings = impact_settings();
  auto sim = std::make_unique<Simulation>(settings, std::move(materials));
  // 1 µm apart in x before they touch, at x separation √((2r)² − y²).
  const double r = 60e-6, y = offset * 2.0 * r, x = std::sqrt(4.0 * r * r - y * y) + 1e-6;
  sim->add_particle(
      {{-0.5 * x, -0.5 * y, 0.0}, {0.5 * speed, 0.0, 0.0}, {0.0, 0.0, 0.0}, r, grain});
  sim->add_particle({{0.5 * x, 0.5 * y, 0.0}, {-0.5 * speed, 0.0, 0.0}, {0.0, 0.0, 0.0}, r, grain});
  return sim;
}

// Runs until the pair has touched and separated again.
void collide(Simulation& sim) {
  bool touched = false;
  for (int s = 0; s < 200000; ++s) {
    sim.step();
    const bool touching = sim.contact_count() > 0;
    if (touched && !touching) return;
    touched = touched || touching;
  }
  FAIL() << "the spheres never separated";
}

// A 60 µm sphere just above a floor (friction 0.3, restitution e), moving
// at `velocity`; run by bounce() until it has touched and left the floor.
struct FloorImpact {
  std::unique_ptr<Simulation> sim;
  std::int64_t id = 0;
  double radius = 60e-6;  // m
};
FloorImpact sphere_over_floor(const Eigen::Vector3d& velocity, double restitution) {
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  const int wall = materials.add({"wall", youngs, poisson, density});
  materials.set_interaction(grain, wall, {0.3, restitution});
  const SimulationSettings settings = impact_settings();
  FloorImpact impact;
  impact.sim = std::make_unique<Simulation>(settings, std::move(materials));
  impact.sim->add_wall({"floor", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, wall});
  const double r = impact.radius;
  impact.id =
      impact.sim->add_particle({{0.0, 0.0, r + 0.5e-6}, velocity, {0.0, 0.0, 0.0}, r, grain});
  return impact;
}
void bounce(FloorImpact& impact) {
  bool touched = false;
  for (int s = 0; s < 100000; ++s) {
    impact.sim->step();
    const bool touching = body(*impact.sim, impact.id).x.z() < impact.radius;
    if (touched && !touching) return;
    touched = touched || touching;
  }
  FAIL() << "the sphere never left the floor";
}

TEST(EnergyBudget, HeadOnImpactDissipatesByNormalDampingOnly) {
  auto sim = two_spheres(1.0, 0.0, 0.5);
  const double before = sim->kinetic_energy();
  collide(*sim);
  const EnergyBudget b = sim->energy_budget();
  std::printf("head-on: lost %.6e J, normal damping %.6e J\n", before - b.kinetic,
              b.normal_damping);
  EXPECT_GT(b.normal_damping, 0.1 * before);  // e = 0.87 loses 1 − e² ≈ 24%
  EXPECT_NEAR(b.normal_damping / (before - b.kinetic), 1.0, 1e-3);
  // Only rounding leaves any tangential motion in a head-on impact; friction,
  // the budget's remainder, holds just the O(dt) error of the damping count.
  EXPECT_LT(std::abs(b.tangential_damping), 1e-12 * before);
  EXPECT_LT(std::abs(b.friction), 1e-4 * before);
}

TEST(EnergyBudget, ObliqueImpactsBalance) {
  for (double friction : {0.1, 0.5}) {
    for (double offset : {0.3, 0.7}) {
      auto sim = two_spheres(1.0, offset, friction);
      const double before = sim->kinetic_energy();
      collide(*sim);
      const EnergyBudget b = sim->energy_budget();
      std::printf("mu %.1f offset %.1f: lost %.6e J, normal %.3e, tangential %.3e, friction %.3e\n",
                  friction, offset, before - b.kinetic, b.normal_damping, b.tangential_damping,
                  b.friction);
      EXPECT_GT(b.tangential_damping, 0.0);
      EXPECT_NEAR(dissipated(b) / (before - b.kinetic), 1.0, 1e-4);
    }
  }
}

TEST(EnergyBudget, WallImpactBalances) {
  FloorImpact impact = sphere_over_floor({2.0, 0.0, -0.5}, 0.87);
  const double before = impact.sim->kinetic_energy();
  bounce(impact);
  const EnergyBudget b = impact.sim->energy_budget();
  std::printf("wall: lost %.6e J, normal %.3e, tangential %.3e, friction %.3e\n",
              before - b.kinetic, b.normal_damping, b.tangential_damping, b.friction);
  EXPECT_GT(b.friction, 0.0);  // steep tangential speed: gross sliding
  EXPECT_NEAR(dissipated(b) / (before - b.kinetic), 1.0, 1e-4);
}

TEST(EnergyBudget, ShearedPackingBalancesWithinOnePercent) {
  auto sim = sheared_packing(2, 0.3, true);
  sim->compute_forces();
  const EnergyBudget start = sim->energy_budget();
  const double initial = start.kinetic + start.elastic;
  sim->run(3000);
  const EnergyBudget end = sim->energy_budget();
  const double total = end.kinetic + end.elastic + dissipated(end) - end.boundary_work;
  const double flow = dissipated(end) + std::abs(end.boundary_work);
  std::printf(
      "sheared: work %.4e J, dissipated %.4e (n %.3e, t %.3e, f %.3e), kinetic %.3e, elastic %.3e, "
      "imbalance %.3e of the flow\n",
      end.boundary_work, dissipated(end), end.normal_damping, end.tangential_damping, end.friction,
      end.kinetic, end.elastic, (total - initial) / flow);
  EXPECT_GT(end.boundary_work, 0.0);
  EXPECT_GT(end.friction, 0.0);
  EXPECT_LT(std::abs(total - initial), 0.01 * flow);
}

// Head on, the budget's trapezoid −½ (F_last + F)·u dt follows velocity
// Verlet's own energy change step by step, so the kinetic energy lost and the
// energy dissipated agree to rounding (measured: 1e-14 of the loss for
// e = 0.87, 0.3 and 0.1, dt 1e-10 and 1e-9 s). The step on which the contact
// ends still owes its half of the last force; a pass that skipped it (every
// pair of the batch apart) left 3e-5 of the loss unaccounted at e = 0.87,
// less than the balances above can see.
TEST(EnergyBudget, HeadOnImpactsCloseToRounding) {
  for (double restitution : {0.87, 0.3}) {
    auto sim = two_spheres(1.0, 0.0, 0.5, restitution);
    const double before = sim->kinetic_energy();
    collide(*sim);
    const EnergyBudget b = sim->energy_budget();
    const double lost = before - b.kinetic - b.elastic;
    std::printf("e %.2f: (dissipated - lost)/lost = %.3e\n", restitution,
                (dissipated(b) - lost) / lost);
    EXPECT_NEAR(dissipated(b) / lost, 1.0, 1e-10);
  }
  // A sphere dropped square onto a wall: the same for the wall's trapezoid.
  FloorImpact impact = sphere_over_floor({0.0, 0.0, -0.5}, 0.5);
  const double before = impact.sim->kinetic_energy();
  bounce(impact);
  const EnergyBudget b = impact.sim->energy_budget();
  const double lost = before - b.kinetic - b.elastic;
  std::printf("wall, e 0.5: (dissipated - lost)/lost = %.3e\n", (dissipated(b) - lost) / lost);
  EXPECT_NEAR(dissipated(b) / lost, 1.0, 1e-10);
}

TEST(EnergyBudget, TrackingDoesNotChangeTheTrajectory) {
  auto tracked = sheared_packing(2, 0.3, true);
  auto plain = sheared_packing(2, 0.3, false);
  tracked->run(300);
  plain->run(300);
  expect_bitwise_equal(*tracked, *plain);
}

}  // namespace
}  // namespace gouge::test

namespace gouge::test {
namespace {

TEST(EnergyBudget, SameBitsForAnyThreadCount) {
  auto one = sheared_packing(1, 0.3, true);
  auto two = sheared_packing(2, 0.3, true);
  one->run(300);
  two->run(300);
  const EnergyBudget a = one->energy_budget(), b = two->energy_budget();
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
}

// The sheared packing with the budget, frictional walls, and the z walls
// sliding in their planes, so that they work on the grains.
std::unique_ptr<Simulation> sheared_with_moving_walls(int threads, ForceKernel kernel) {
  auto sim = sheared_packing(threads, 0.3, true);
  sim->set_force_kernel(kernel);
  sim->walls()[2].velocity = {0.3, 0.0, 0.0};
  sim->walls()[3].velocity = {-0.2, 0.1, 0.0};
  return sim;
}

// The passes add each step's flows to running totals as eight partial sums,
// one per entry index modulo 8, whatever the lane width (LaneSums,
// pair_pass_impl.hpp): every kernel gives the scalar kernel's budget, bit for
// bit, at one and two threads, with frictional and moving walls.
TEST(EnergyBudget, SameBitsForEveryForceKernel) {
  int compared = 0;
  for (int threads : {1, 2}) {
    auto reference = sheared_with_moving_walls(threads, ForceKernel::scalar);
    reference->run(300);
    const EnergyBudget expected = reference->energy_budget();
    EXPECT_GT(expected.normal_damping, 0.0);
    EXPECT_NE(expected.boundary_work, 0.0);
    for (ForceKernel kernel : {ForceKernel::sse4_2, ForceKernel::avx2, ForceKernel::avx512}) {
      if (!force_kernel_available(kernel)) continue;
      SCOPED_TRACE(force_kernel_name(kernel));
      auto sim = sheared_with_moving_walls(threads, kernel);
      sim->run(300);
      const EnergyBudget budget = sim->energy_budget();
      EXPECT_EQ(std::memcmp(&budget, &expected, sizeof budget), 0)
          << "threads " << threads << ": normal " << budget.normal_damping << " against "
          << expected.normal_damping << ", work " << budget.boundary_work << " against "
          << expected.boundary_work;
      ++compared;
    }
  }
  if (compared == 0) GTEST_SKIP() << "no SIMD kernel runs on this processor";
}

// Files written before the running totals kept the budget per pair and per
// grain. A state holding such values keeps counting them, exactly, through
// rebuilds (the pairs' values carried by id or, for pairs gone, joining the
// totals) and particle removal, against the same state without them.
TEST(EnergyBudget, ValuesKeptPerPairAndPerGrainStillCount) {
  auto source = sheared_with_moving_walls(1, ForceKernel::automatic);
  source->run(200);
  const KernelState plain = source->save_state();
  KernelState old = plain;
  double normal = 0.0, work = 0.0, wall_work = 0.0;  // J, what the old values add
  for (std::size_t k = 0; k < old.dissipated_normal.size(); k += 3) {
    old.dissipated_normal[k] = 1e-9 * static_cast<double>(k % 7 + 1);
    normal += old.dissipated_normal[k];
    old.contact_work[k] = 2e-9;
    work += 2e-9;
  }
  const int wall_normal = old.particles.field_index("wall_dissipated_normal");
  const int wall_done = old.particles.field_index("wall_work");
  for (std::size_t q = 0; q < old.particles.size(); q += 5) {
    old.particles.field(wall_normal)[q] = 1e-9;
    normal += 1e-9;
    old.particles.field(wall_done)[q] = 3e-9;
    wall_work += 3e-9;
  }
  auto with = sheared_with_moving_walls(1, ForceKernel::automatic);
  auto without = sheared_with_moving_walls(1, ForceKernel::automatic);
  with->restore_state(old);
  without->restore_state(plain);
  const auto expect_the_difference = [&](const char* when) {
    const EnergyBudget a = with->energy_budget(), b = without->energy_budget();
    EXPECT_NEAR(a.normal_damping - b.normal_damping, normal, 1e-9 * normal) << when;
    EXPECT_NEAR(a.boundary_work - b.boundary_work, wall_work, 1e-9 * wall_work) << when;
    // Friction is the remainder: the contacts' work less the dampings.
    EXPECT_NEAR(a.friction - b.friction, work - normal, 1e-9 * work) << when;
  };
  expect_the_difference("restored");
  const auto rebuilds = with->phase_times().rebuilds;
  with->run(400);
  without->run(400);
  EXPECT_GE(with->phase_times().rebuilds - rebuilds, 3);
  expect_the_difference("after rebuilds");
  std::vector<std::int64_t> ids;
  for (std::size_t q = 0; q < 200; q += 5)
    ids.push_back(with->particles().id[q]);
  with->remove_particles(ids);
  without->remove_particles(ids);
  with->run(100);
  without->run(100);
  expect_the_difference("after removal");
}

// Forty grains sliding on a frictional floor; one jumps 20 µm (four skins)
// off it while in contact, so the next rebuild lists it only because it still
// has a spring and a last force. Two steps later the state is saved and
// resumed: the resumed run lists the wall's candidates anew, without that
// grain, which the pass has forgotten by then. The budgets of the two runs
// must stay bitwise equal (the remembered grains are listed after the near
// ones, wall_candidates.cpp).
TEST(EnergyBudget, ResumeAfterAGrainJumpsOffAWallKeepsItsBits) {
  const auto floor_row = [] {
    MaterialTable materials;
    const int grain = materials.add({"grain", youngs, poisson, density});
    const int wall = materials.add({"wall", youngs, poisson, density});
    materials.set_interaction(grain, wall, {0.3, 0.5});
    materials.set_interaction(grain, grain, {0.3, 0.5});
    const SimulationSettings settings = impact_settings();
    auto sim = std::make_unique<Simulation>(settings, std::move(materials));
    sim->add_wall({"floor", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, wall});
    const double r = 60e-6;
    for (int k = 0; k < 40; ++k) {
      sim->add_particle({{200e-6 * k, 0.0, r - 0.05e-6},
                         {1.0 + 0.1 * k, 0.3, -0.5},
                         {0.0, 0.0, 100.0 * k},
                         r,
                         grain});
    }
    return sim;
  };
  auto original = floor_row();
  original->run(5);
  ParticleStore& p = original->particles();
  const auto first = static_cast<std::size_t>(
      std::min_element(p.position_x.begin(), p.position_x.end()) - p.position_x.begin());
  p.position_z[first] += 20e-6;
  original->run(2);  // the rebuild (the grain remembered), then a pass apart
  const KernelState saved = original->save_state();
  auto resumed = floor_row();
  resumed->restore_state(saved);
  int differing = 0;
  for (int s = 0; s < 300; ++s) {
    original->step();
    resumed->step();
    const EnergyBudget a = original->energy_budget(), b = resumed->energy_budget();
    differing += std::memcmp(&a, &b, sizeof a) != 0 ? 1 : 0;
  }
  EXPECT_EQ(differing, 0) << "steps of 300 whose budgets differ";
  expect_bitwise_equal(*original, *resumed);
}

}  // namespace
}  // namespace gouge::test
