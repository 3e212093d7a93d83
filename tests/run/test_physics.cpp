// The physics of a sheared layer, run as `gouge run` runs it: about 1000
// grains of 90–150 µm with grain friction 0.5 under 10 MPa, sheared at the
// default 12 mm/s for 0.015 s in a 4 mm period: a layer about 0.6 mm thick
// taken to a shear strain of about 0.3, past its peak friction.
//   - Dense granular layers dilate when shear starts (Reynolds dilatancy).
//   - The steady macroscopic friction of spheres with μ = 0.5 lies between
//     0.25 and 0.5 (e.g. Morgan 1999, Mair & Hazzard 2007: about 0.3–0.45).
//   - Stick-slip shows as drops of the friction series.
//   - The servo holds the mean normal stress within 1% of the target over the
//     last 10% of the run.
//   - The energy balance closes: the plates' work equals the change of kinetic
//     and elastic energy plus the three dissipations, within 1%; and that work
//     matches the shear force times the plate velocity integrated over time,
//     an independent measure (F_x from the top plate's friction series).

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <numeric>

#include "config/config.hpp"
#include "fresh_directory.hpp"
#include "output/run_file.hpp"
#include "run/driver.hpp"
#include "run/summary.hpp"

namespace gouge::test {
namespace {

// One run shared by the checks below. They are one test, not three: ctest runs
// every test in its own process, which would shear the layer three times.
struct ShearedLayer {
  ShearedLayer() {
    directory_ = fresh_directory("gouge-physics") / "run";
    config::Config config = config::default_config();
    config.sample.grains = 1000;
    config.sample.length = 4e-3;
    config.run.duration = 0.015;
    config.run.series_every = 1000;
    config.run.snapshot_every = 0;
    config.run.checkpoint_every = 0;
    config.run.output_directory = directory_.string();
    config::validate(config);
    run::RunRequest request;
    request.config = config;
    request.directory = directory_;
    request.threads = 2;
    exit_code = run::run_shear_cell(request);
    if (exit_code != 0) return;
    const output::RunFile file = output::RunFile::open(directory_, output::Access::read_only);
    for (const std::string& column : file.series_columns())
      series_[column] = file.read_series(column);
    normal_stress_ = config.loading.normal_stress;
    velocity_ = config.loading.shear_velocity;
    area_ = config.sample.length * config.sample.width;
  }
  // The rows while shearing: [first, end).
  std::pair<std::size_t, std::size_t> shear_rows() const {
    const std::vector<double>& phase = series_.at("phase");
    std::size_t first = 0;
    while (first < phase.size() && phase[first] < 2.0)
      ++first;
    return {first, phase.size()};
  }
  int exit_code = -1;
  std::filesystem::path directory_;
  std::map<std::string, std::vector<double>> series_;
  double normal_stress_ = 0.0, velocity_ = 0.0, area_ = 0.0;

  void dilates_and_reaches_a_steady_friction_with_stick_slip_drops() const;
  void holds_the_normal_stress_without_drift() const;
  void closes_the_energy_balance() const;
};

void ShearedLayer::dilates_and_reaches_a_steady_friction_with_stick_slip_drops() const {
  const auto [first, end] = shear_rows();
  ASSERT_GT(end - first, 500u);
  const run::ShearSummary s =
      run::summarise_shear(series_.at("phase"), series_.at("friction"), series_.at("thickness"),
                           series_.at("normal_stress"));
  std::printf(
      "steady friction %.3f +- %.3f, thickness %.4f -> %.4f mm (peak %.4f), %lld drops > "
      "%.2f, largest %.3f\n",
      s.steady_friction, s.friction_deviation, s.start_thickness * 1e3, s.steady_thickness * 1e3,
      s.peak_thickness * 1e3, static_cast<long long>(s.friction_drops), run::drop_threshold,
      s.largest_drop);
  EXPECT_GT(s.steady_thickness - s.start_thickness, 2e-3 * s.start_thickness) << "no dilation";
  EXPECT_GT(s.steady_friction, 0.25);
  EXPECT_LT(s.steady_friction, 0.5);
  EXPECT_GE(s.friction_drops, 3) << "no stick-slip drops in the friction series";
}

void ShearedLayer::holds_the_normal_stress_without_drift() const {
  const auto [first, end] = shear_rows();
  const std::vector<double>& stress = series_.at("normal_stress");
  const std::size_t tenth = (end - first) / 10;
  const double late = std::accumulate(stress.begin() + static_cast<long>(end - tenth),
                                      stress.begin() + static_cast<long>(end), 0.0) /
                      static_cast<double>(tenth);
  const double earlier = std::accumulate(stress.begin() + static_cast<long>(end - 5 * tenth),
                                         stress.begin() + static_cast<long>(end - 4 * tenth), 0.0) /
                         static_cast<double>(tenth);
  EXPECT_NEAR(late / normal_stress_, 1.0, 0.01);
  EXPECT_NEAR(earlier / normal_stress_, 1.0, 0.01);
}

void ShearedLayer::closes_the_energy_balance() const {
  const auto [first, end] = shear_rows();
  const auto change = [&](const char* column) {
    return series_.at(column)[end - 1] - series_.at(column)[first];
  };
  const double work = change("plate_work");
  const double stored = change("kinetic_energy") + change("elastic_energy");
  const double dissipated = change("normal_damping_dissipation") +
                            change("tangential_damping_dissipation") +
                            change("friction_dissipation") + change("breakage_dissipation");
  std::printf(
      "plate work %.6e J = stored %.6e + dissipated %.6e (normal %.3e, tangential %.3e, "
      "friction %.3e); residual %.3e\n",
      work, stored, dissipated, change("normal_damping_dissipation"),
      change("tangential_damping_dissipation"), change("friction_dissipation"),
      work - stored - dissipated);
  ASSERT_GT(work, 0.0);
  EXPECT_LT(std::abs(work - stored - dissipated), 0.01 * work);
  EXPECT_GT(change("friction_dissipation"), 0.0);
  EXPECT_GE(change("normal_damping_dissipation"), 0.0);
  EXPECT_GE(change("tangential_damping_dissipation"), 0.0);

  // Independently: the bottom plate puts in F_x v, with F_x the shear force
  // the layer transmits (μ F_y on the top plate, the same on average); the top
  // plate puts in −F_y dh as the layer's thickness h changes under it.
  // Trapezoid rule over the rows.
  const std::vector<double>& time = series_.at("time");
  const std::vector<double>& friction = series_.at("friction");
  const std::vector<double>& stress = series_.at("normal_stress");
  const std::vector<double>& thickness = series_.at("thickness");
  double shearing = 0.0, pressing = 0.0;
  for (std::size_t k = first + 1; k < end; ++k) {
    const double before = friction[k - 1] * stress[k - 1], after = friction[k] * stress[k];
    shearing += 0.5 * (before + after) * area_ * velocity_ * (time[k] - time[k - 1]);
    pressing -= 0.5 * (stress[k - 1] + stress[k]) * area_ * (thickness[k] - thickness[k - 1]);
  }
  std::printf("work from the plates' forces: shear %.6e J + normal %.6e J\n", shearing, pressing);
  EXPECT_NEAR((shearing + pressing) / work, 1.0, 0.05);
}

TEST(ShearedLayer, DilatesFlowsWithStickSlipHoldsTheStressAndBalancesEnergy) {
  const ShearedLayer layer;
  ASSERT_EQ(layer.exit_code, 0);
  {
    SCOPED_TRACE("dilation, steady friction, stick-slip");
    layer.dilates_and_reaches_a_steady_friction_with_stick_slip_drops();
  }
  {
    SCOPED_TRACE("servo");
    layer.holds_the_normal_stress_without_drift();
  }
  {
    SCOPED_TRACE("energy balance");
    layer.closes_the_energy_balance();
  }
}

}  // namespace
}  // namespace gouge::test
