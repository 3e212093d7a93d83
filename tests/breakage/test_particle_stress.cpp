// Particle stress (paper Eq. 3) on static contacts whose forces theory gives:
// Hertz F = 4/3 E* √R* δ^{3/2} (DESIGN §2), computed here from the material
// constants (physics.hpp), never from the kernel's coefficients. With the
// contact point at r − δ/2 from the centre along the line of centres and the
// force on the particle, σ = (1/V) Σ sym((x_c − x_p) ⊗ F), V = 4/3 π r³, in the
// mechanics convention (compression negative).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cluster.hpp"

namespace gouge::test {
namespace {

double volume(double radius) {
  return 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
}

// Hertz normal force of two grains of the test material, N.
double hertz_force(double radius_i, double radius_j, double overlap) {
  const double r_eff = radius_i * radius_j / (radius_i + radius_j);
  return 4.0 / 3.0 * effective_youngs() * std::sqrt(r_eff) * std::pow(overlap, 1.5);
}

void expect_tensor_near(const Eigen::Matrix3d& actual, const Eigen::Matrix3d& expected,
                        double relative) {
  const double tolerance = relative * largest(expected);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(actual(a, b), expected(a, b), tolerance)
          << "component (" << a << ", " << b << ")";
}

// Three grains on a line along `axis`: the middle one (radius r) squeezed by
// two outer ones (radius r_o) with overlap δ each. The middle grain has two
// contacts at ±(r − δ/2) u with forces ∓F u: σ = −2 F (r − δ/2)/V u ⊗ u, a
// uniaxial state with q = √2/3 |σ_uu|. Each outer grain has one contact:
// σ = −F (r_o − δ/2)/V_o u ⊗ u.
void check_squeezed_line(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d u = axis.normalized();
  const double r = 60e-6, r_outer = 45e-6, nominal_overlap = 0.4e-6;  // m
  auto sim = cluster_simulation();
  const Eigen::Vector3d centre(0.3e-3, 0.2e-3, 0.1e-3);
  const Eigen::Vector3d offset = (r + r_outer - nominal_overlap) * u;
  const auto middle = sim->add_particle(grain_spec(centre, r));
  const auto low = sim->add_particle(grain_spec(centre - offset, r_outer));
  const auto high = sim->add_particle(grain_spec(centre + offset, r_outer));
  sim->compute_forces();
  ASSERT_EQ(sim->contact_count(), 2);

  // δ of the placed geometry (rounding of the positions aside it is nominal_overlap).
  const double overlap = r + r_outer - ((centre + offset) - centre).norm();
  const double force = hertz_force(r, r_outer, overlap);
  const auto loads = loads_by_id(*sim);
  const Eigen::Matrix3d axial = u * u.transpose();

  const Eigen::Matrix3d expected_middle = -2.0 * force * (r - 0.5 * overlap) / volume(r) * axial;
  expect_tensor_near(loads.at(middle).stress, expected_middle, 1e-10);
  const double sigma_axial = u.dot(expected_middle * u);
  EXPECT_LT(sigma_axial, 0.0);  // compression is negative
  EXPECT_NEAR(loads.at(middle).octahedral_shear, std::sqrt(2.0) / 3.0 * std::abs(sigma_axial),
              1e-10 * std::abs(sigma_axial));

  const Eigen::Matrix3d expected_outer =
      -force * (r_outer - 0.5 * overlap) / volume(r_outer) * axial;
  expect_tensor_near(loads.at(low).stress, expected_outer, 1e-10);
  expect_tensor_near(loads.at(high).stress, expected_outer, 1e-10);
}

TEST(ParticleStress, GrainSqueezedAlongYIsUniaxial) {
  check_squeezed_line(Eigen::Vector3d::UnitY());
}

TEST(ParticleStress, GrainSqueezedAlongAnObliqueLineHasTheRotatedTensor) {
  check_squeezed_line(Eigen::Vector3d(0.8, -0.5, 0.33));  // all six components non-zero
}

// A sliding-free shear contact: grain i moves tangentially (along y) against j
// with speed v, along the line of centres x. At a force evaluation (history not
// advanced, spring zero) the force on i is −F_n x̂ − γ_t v ŷ, with
// γ_t = −2√(5/6) β √(S_t m*), S_t = 8 G* √(R* δ) (DESIGN §2). The off-diagonal
// σ_xy is half of a_x F_y (the symmetrised sum), on i and on j alike.
TEST(ParticleStress, TangentialForceEntersSymmetrised) {
  const double r_i = 55e-6, r_j = 65e-6, nominal_overlap = 0.5e-6, speed = 2e-3;  // m, m/s
  const double restitution = 0.87;
  auto sim = cluster_simulation(1, {}, 0.9, restitution);
  const auto i = sim->add_particle(grain_spec({0.0, 0.0, 0.0}, r_i, {0.0, speed, 0.0}));
  const auto j = sim->add_particle(grain_spec({r_i + r_j - nominal_overlap, 0.0, 0.0}, r_j));
  sim->compute_forces();
  const double overlap = r_i + r_j - (r_i + r_j - nominal_overlap);
  const double r_eff = r_i * r_j / (r_i + r_j);
  const double m_i = sphere_mass(r_i), m_j = sphere_mass(r_j), m_eff = m_i * m_j / (m_i + m_j);
  const double normal = hertz_force(r_i, r_j, overlap);
  const double tangential_stiffness = 8.0 * effective_shear() * std::sqrt(r_eff * overlap);
  const double tangential_damping = -2.0 * std::sqrt(5.0 / 6.0) * damping_beta(restitution) *
                                    std::sqrt(tangential_stiffness * m_eff);
  const double tangential = tangential_damping * speed;  // |F_t|, N, along −y on i
  ASSERT_LT(tangential, 0.9 * normal);                   // sticking

  const auto loads = loads_by_id(*sim);
  // i: a = (r_i − δ/2) x̂, F = (−F_n, −F_t, 0).  j: a = −(r_j − δ/2) x̂, F = (F_n, F_t, 0).
  for (const auto& [id, radius] : {std::pair{i, r_i}, std::pair{j, r_j}}) {
    const double lever = radius - 0.5 * overlap, v = volume(radius);
    Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
    expected(0, 0) = -lever * normal / v;
    expected(0, 1) = expected(1, 0) = -0.5 * lever * tangential / v;
    const Eigen::Matrix3d& actual = loads.at(id).stress;
    EXPECT_NEAR(actual(0, 0), expected(0, 0), 1e-10 * std::abs(expected(0, 0)));
    EXPECT_NEAR(actual(0, 1), expected(0, 1), 1e-9 * std::abs(expected(0, 1)));
    EXPECT_NEAR(actual(1, 0), expected(1, 0), 1e-9 * std::abs(expected(0, 1)));
    for (const auto& [a, b] : {std::pair{1, 1}, std::pair{2, 2}, std::pair{0, 2}, std::pair{1, 2}})
      EXPECT_NEAR(actual(a, b), 0.0, 1e-12 * std::abs(expected(0, 0)));
    EXPECT_NEAR(loads.at(id).octahedral_shear, octahedral_from_components(expected),
                1e-9 * octahedral_from_components(expected));
  }
}

// A grain with six equal neighbours on ±x, ±y, ±z is compressed isotropically:
// σ = −2 F (r − δ/2)/V I and q = 0 to rounding.
TEST(ParticleStress, IsotropicCompressionHasNoOctahedralShear) {
  const double r = 50e-6, nominal_overlap = 0.6e-6;  // m
  auto sim = cluster_simulation();
  const Eigen::Vector3d centre(0.2e-3, 0.2e-3, 0.2e-3);
  const auto middle = sim->add_particle(grain_spec(centre, r));
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      Eigen::Vector3d position = centre;
      position[axis] += side * (2.0 * r - nominal_overlap);
      sim->add_particle(grain_spec(position, r));
    }
  }
  sim->compute_forces();
  ASSERT_EQ(sim->contact_count(), 6);
  const double overlap = 2.0 * r - ((centre.x() + (2.0 * r - nominal_overlap)) - centre.x());
  const double pressure = 2.0 * hertz_force(r, r, overlap) * (r - 0.5 * overlap) / volume(r);
  const Loads loads = loads_by_id(*sim).at(middle);
  expect_tensor_near(loads.stress, -pressure * Eigen::Matrix3d::Identity(), 1e-9);
  EXPECT_LE(loads.octahedral_shear, 1e-12 * pressure);
}

// A grain pressed against a planar z wall and, from above, by another grain.
// The wall (a different material: E = 200 GPa, ν = 0.3, frictionless) is a flat
// body: R* = r, 1/E* = (1 − ν_g²)/E_g + (1 − ν_w²)/E_w, F_w = 4/3 E* √r δ_w^{3/2}
// along +z at x_c − x_p = −(r − δ_w/2) ẑ. With the pair's F_p along −z at
// +(r − δ_p/2) ẑ: σ_zz = −((r − δ_w/2) F_w + (r − δ_p/2) F_p)/V.
TEST(ParticleStress, WallContactContributes) {
  const double r = 60e-6, r_top = 50e-6, wall_overlap = 0.5e-6, pair_overlap = 0.3e-6;  // m
  const double wall_youngs = 200e9, wall_poisson = 0.3;
  MaterialTable materials;
  const int grain = materials.add({"grain", youngs, poisson, density});
  const int steel = materials.add({"wall", wall_youngs, wall_poisson, 7800.0});
  materials.set_interaction(grain, grain, {0.5, 0.87});
  materials.set_interaction(grain, steel, {0.0, 0.87});
  SimulationSettings settings;
  settings.skin = 5e-6;
  settings.threads = 1;
  Simulation sim(settings, materials);
  sim.add_wall({"z_low", {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, steel});
  sim.add_wall({"z_high", {0.0, 0.0, -1.0}, -0.8e-3, {0.0, 0.0, 0.0}, steel});  // untouched
  const Eigen::Vector3d bottom(0.4e-3, 0.3e-3, r - wall_overlap);
  const Eigen::Vector3d top = bottom + Eigen::Vector3d(0.0, 0.0, r + r_top - pair_overlap);
  const auto bottom_id =
      sim.add_particle(grain_spec(bottom, r, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, -1, grain));
  const auto top_id =
      sim.add_particle(grain_spec(top, r_top, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, -1, grain));

  std::vector<WallContact> walls;
  EXPECT_THROW(sim.wall_contacts(walls), std::logic_error);  // no force pass yet
  sim.compute_forces();
  sim.wall_contacts(walls);
  ASSERT_EQ(walls.size(), 1u);

  const double delta_w = r - bottom.z(), delta_p = r + r_top - (top.z() - bottom.z());
  const double wall_e_eff = 1.0 / ((1.0 - poisson * poisson) / youngs +
                                   (1.0 - wall_poisson * wall_poisson) / wall_youngs);
  const double wall_force = 4.0 / 3.0 * wall_e_eff * std::sqrt(r) * std::pow(delta_w, 1.5);
  const double pair_force = hertz_force(r, r_top, delta_p);

  const WallContact& contact = walls[0];
  EXPECT_EQ(contact.particle, static_cast<std::size_t>(sim.index_of(bottom_id)));
  EXPECT_EQ(contact.wall, 0);
  EXPECT_NEAR(contact.overlap, delta_w, 1e-12 * delta_w);
  EXPECT_NEAR(contact.force.z(), wall_force, 1e-10 * wall_force);
  EXPECT_EQ(contact.force.x(), 0.0);
  EXPECT_EQ(contact.force.y(), 0.0);
  const Eigen::Vector3d point = bottom - (r - 0.5 * delta_w) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((contact.contact_point - point).norm(), 0.0, 1e-15);
  // Hertz wall energy 8/15 E* √r δ^{5/2}.
  const double wall_energy = 8.0 / 15.0 * wall_e_eff * std::sqrt(r) * std::pow(delta_w, 2.5);
  EXPECT_NEAR(contact.elastic_energy, wall_energy, 1e-10 * wall_energy);

  const auto loads = loads_by_id(sim);
  Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
  expected(2, 2) =
      -((r - 0.5 * delta_w) * wall_force + (r - 0.5 * delta_p) * pair_force) / volume(r);
  expect_tensor_near(loads.at(bottom_id).stress, expected, 1e-10);
  // Without the wall contacts only the pair's term remains: the wall's is additive.
  breakage::ParticleStress pairs_only;
  breakage::particle_stress(sim, {}, pairs_only);
  const auto q = static_cast<std::size_t>(sim.index_of(bottom_id));
  const double pair_term = -(r - 0.5 * delta_p) * pair_force / volume(r);
  EXPECT_NEAR(pairs_only.zz[q], pair_term, 1e-10 * std::abs(pair_term));

  // Potential energy: the wall's all, the pair's half (8/15 E* √R* δ^{5/2}).
  const double r_eff = r * r_top / (r + r_top);
  const double pair_energy =
      8.0 / 15.0 * effective_youngs() * std::sqrt(r_eff) * std::pow(delta_p, 2.5);
  EXPECT_NEAR(loads.at(bottom_id).potential_energy, wall_energy + 0.5 * pair_energy,
              1e-10 * (wall_energy + pair_energy));
  EXPECT_NEAR(loads.at(top_id).potential_energy, 0.5 * pair_energy, 1e-10 * pair_energy);
  EXPECT_NEAR(loads.at(bottom_id).potential_energy + loads.at(top_id).potential_energy,
              sim.elastic_energy(), 1e-14 * sim.elastic_energy());
}

TEST(ParticleStress, RefusesAStaleNeighbourList) {
  auto sim = cluster_simulation();
  sim->add_particle(grain_spec({0.0, 0.0, 0.0}, 50e-6));
  breakage::ParticleStress stress;
  std::vector<double> energy;
  EXPECT_THROW(breakage::particle_stress(*sim, {}, stress), std::logic_error);
  EXPECT_THROW(breakage::particle_potential_energy(*sim, {}, energy), std::logic_error);
  sim->compute_forces();
  breakage::particle_stress(*sim, {}, stress);
  ASSERT_EQ(stress.size(), 1u);
  EXPECT_EQ(stress.octahedral_shear[0], 0.0);  // no contacts, no stress
  WallContact stray;
  stray.particle = 5;
  const std::vector<WallContact> walls{stray};
  EXPECT_THROW(breakage::particle_stress(*sim, walls, stress), std::invalid_argument);
  // A step that skipped the per-pair results leaves nothing current to read.
  sim->step(Simulation::PairResults::skip);
  EXPECT_THROW(breakage::particle_stress(*sim, {}, stress), std::logic_error);
  sim->step();
  breakage::particle_stress(*sim, {}, stress);
}

}  // namespace
}  // namespace gouge::test
