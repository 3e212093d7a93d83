// Elastic (e = 1), frictionless (μ = 0) head-on impact of two identical spheres
// in free space, against the Hertz solution (physics.hpp):
//   δ_max = (15 m* v² / (16 E* √R*))^{2/5},   F_max = 4/3 E* √R* δ_max^{3/2},
//   t_c   = 2.868 (m*² / (R* E*² v))^{1/5},
// R* = r/2, m* = m/2, v the relative approach speed. Each within 1% (issue
// requirement); velocity Verlet at dt = t_c/2000 is far more accurate than that,
// so a wrong stiffness prefactor, exponent or mixing rule fails the test.

#include <gtest/gtest.h>

#include <cmath>

#include "physics.hpp"

namespace gouge::test {
namespace {

struct ImpactResult {
  double contact_time = 0.0;   // s, from the interpolated first and last instants with δ > 0
  double max_overlap = 0.0;    // m, largest sampled δ
  double max_force = 0.0;      // N, largest sampled |F| on one sphere
  double rebound_speed = 0.0;  // m/s, relative separation speed after the impact
};

ImpactResult head_on_impact(double radius, double speed) {
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  materials.set_interaction(grain, grain, {0.0, 1.0});  // μ = 0, e = 1

  const double m_eff = 0.5 * sphere_mass(radius), r_eff = 0.5 * radius, e_eff = effective_youngs();
  const double t_c = hertz_contact_time(m_eff, r_eff, e_eff, speed);
  SimulationSettings settings;
  settings.time_step = t_c / 2000.0;
  settings.skin = 0.2 * radius;
  settings.threads = 1;
  settings.force_kernel = ForceKernel::scalar;
  Simulation sim(settings, materials);

  // Along x, a gap of 100 steps of approach, each sphere at ±v/2.
  const double gap = 100.0 * settings.time_step * speed;
  const auto a =
      sim.add_particle({{0.0, 0.0, 0.0}, {0.5 * speed, 0.0, 0.0}, {0.0, 0.0, 0.0}, radius, grain});
  const auto b = sim.add_particle(
      {{2.0 * radius + gap, 0.0, 0.0}, {-0.5 * speed, 0.0, 0.0}, {0.0, 0.0, 0.0}, radius, grain});

  ImpactResult result;
  double previous_time = 0.0, previous_overlap = -gap;
  double entry = -1.0, exit = -1.0;
  for (int s = 0; s < 10000 && exit < 0.0; ++s) {
    sim.step();
    const Body first = body(sim, a), second = body(sim, b);
    const double overlap = 2.0 * radius - (second.x - first.x).norm();
    if (overlap > 0.0 && previous_overlap <= 0.0)
      entry = zero_crossing(previous_time, previous_overlap, sim.time(), overlap);
    if (overlap <= 0.0 && previous_overlap > 0.0)
      exit = zero_crossing(previous_time, previous_overlap, sim.time(), overlap);
    result.max_overlap = std::max(result.max_overlap, overlap);
    result.max_force = std::max(result.max_force, first.f.norm());
    previous_time = sim.time();
    previous_overlap = overlap;
  }
  EXPECT_GT(entry, 0.0) << "the spheres never touched";
  EXPECT_GT(exit, entry) << "the spheres never separated";
  result.contact_time = exit - entry;
  sim.run(10);
  result.rebound_speed = body(sim, b).v.x() - body(sim, a).v.x();
  return result;
}

class HertzNormalImpact : public ::testing::TestWithParam<double> {};

TEST_P(HertzNormalImpact, MatchesHertzTheory) {
  const double radius = 60e-6, speed = GetParam();  // m, m/s
  const double m_eff = 0.5 * sphere_mass(radius), r_eff = 0.5 * radius, e_eff = effective_youngs();
  const ImpactResult got = head_on_impact(radius, speed);

  // The textbook constant: 2 (15/16)^{2/5} (2/5) B(2/5, 1/2) = 2.868.
  EXPECT_NEAR(2.0 * hertz_integral_constant() * std::pow(15.0 / 16.0, 0.4), 2.868, 1e-3);

  const double t_c = 2.868 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * speed), 0.2);
  const double delta_max = hertz_max_overlap(m_eff, r_eff, e_eff, speed);
  const double force_max = hertz_max_force(m_eff, r_eff, e_eff, speed);
  const double time_error = got.contact_time / hertz_contact_time(m_eff, r_eff, e_eff, speed) - 1.0;
  const double overlap_error = got.max_overlap / delta_max - 1.0;
  const double force_error = got.max_force / force_max - 1.0;
  RecordProperty("contact_time_error", std::to_string(time_error));
  RecordProperty("max_overlap_error", std::to_string(overlap_error));
  RecordProperty("max_force_error", std::to_string(force_error));
  std::printf(
      "v = %g m/s: t_c = %.6g s (Hertz %.6g s, 2.868 form %.6g s), error %.3e; delta_max error "
      "%.3e; F_max error %.3e\n",
      speed, got.contact_time, hertz_contact_time(m_eff, r_eff, e_eff, speed), t_c, time_error,
      overlap_error, force_error);
  EXPECT_LT(std::abs(time_error), 0.01);
  EXPECT_LT(std::abs(overlap_error), 0.01);
  EXPECT_LT(std::abs(force_error), 0.01);
  // e = 1: the rebound is elastic (Verlet's error is O((dt/t_c)²)).
  EXPECT_NEAR(got.rebound_speed / speed, 1.0, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Speeds, HertzNormalImpact, ::testing::Values(0.01, 0.1, 1.0),
                         [](const ::testing::TestParamInfo<double>& param) {
                           std::string name = "v";
                           name += std::to_string(std::lround(param.param * 1000));
                           name += "mm_per_s";
                           return name;
                         });

}  // namespace
}  // namespace gouge::test
