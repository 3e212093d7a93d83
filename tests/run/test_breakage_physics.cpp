// Breakage on a sheared layer against the same run with unbreakable grains
// (q_crit = inf): about 1000 grains at 10 MPa, breakage on from 1 ms after the
// shear began, 4 ms of shear in all.
//   - The number of broken grains falls as q_crit rises (25 → 60 MPa → inf: none).
//   - The layer compacts: fragments fill the pores (paper Fig. 2b, 8b).
//   - Energy still balances, the breakage passes' share included.
// The paper's rise of friction with breakage is a long-term effect (it grows
// over 0.6 s as the fragments, with friction 0.9, accumulate); in these 3 ms
// after the onset the first wave of breaks releases the load and friction
// falls, so it is reported here, not asserted. jobs/sweep-friction-rise.toml
// measures it on the same kind of layer over 30 ms (too long for CI): over
// 18–30 ms of shear, friction 0.389 ± 0.007 at 25 MPa against 0.349 ± 0.006
// for unbreakable grains.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "config/config.hpp"
#include "fresh_directory.hpp"
#include "output/run_file.hpp"
#include "run/driver.hpp"

namespace gouge::test {
namespace {

struct Outcome {
  double broken = 0.0, friction = 0.0, thickness = 0.0, balance = 0.0;
};

// Means over the last half of the shear; balance: the energy residual over the plates' work.
Outcome shear_layer(double critical_strength, const std::string& name) {
  const std::filesystem::path directory = fresh_directory("gouge-breakage-" + name) / "run";
  config::Config config = config::default_config();
  config.sample.grains = 1000;
  config.sample.length = 4e-3;
  config.run.duration = 0.004;
  config.run.snapshot_every = 0;
  config.run.checkpoint_every = 0;
  config.breakage.enabled = true;
  config.breakage.start_time = 0.001;
  config.breakage.critical_strength = critical_strength;
  config.run.output_directory = directory.string();
  config::validate(config);
  run::RunRequest request;
  request.config = config;
  request.directory = directory;
  request.threads = 2;
  std::FILE* log = std::fopen((directory.string() + ".log").c_str(), "w");
  request.log = log;
  const int code = run::run_shear_cell(request);
  std::fclose(log);
  EXPECT_EQ(code, 0) << name;
  const output::RunFile file = output::RunFile::open(directory, output::Access::read_only);
  std::map<std::string, std::vector<double>> s;
  for (const std::string& column : file.series_columns())
    s[column] = file.read_series(column);
  std::size_t first = 0;
  while (first < s["phase"].size() && s["phase"][first] < 2.0)
    ++first;
  const std::size_t end = s["phase"].size(), half = first + (end - first) / 2;
  Outcome outcome;
  outcome.broken = s["broken"].back();
  for (std::size_t k = half; k < end; ++k) {
    outcome.friction += s["friction"][k] / static_cast<double>(end - half);
    outcome.thickness += s["thickness"][k] / static_cast<double>(end - half);
  }
  const auto change = [&](const char* column) { return s[column][end - 1] - s[column][first]; };
  const double work = change("plate_work");
  outcome.balance =
      (work - change("kinetic_energy") - change("elastic_energy") -
       change("normal_damping_dissipation") - change("tangential_damping_dissipation") -
       change("friction_dissipation") - change("breakage_dissipation")) /
      work;
  std::printf("q_crit %s: %.0f broken, friction %.3f, thickness %.4f mm, energy residual %.2e\n",
              name.c_str(), outcome.broken, outcome.friction, outcome.thickness * 1e3,
              outcome.balance);
  return outcome;
}

TEST(BreakagePhysics, WeakerGrainsBreakMoreAndTheLayerCompacts) {
  const Outcome weak = shear_layer(25e6, "25MPa");
  const Outcome strong = shear_layer(60e6, "60MPa");
  const Outcome unbreakable = shear_layer(INFINITY, "inf");
  EXPECT_GT(weak.broken, strong.broken);
  EXPECT_GT(strong.broken, 0.0);
  EXPECT_EQ(unbreakable.broken, 0.0);
  EXPECT_LT(weak.thickness, unbreakable.thickness - 5e-6) << "no compaction from breakage";
  for (const Outcome& outcome : {weak, strong, unbreakable})
    EXPECT_LT(std::abs(outcome.balance), 0.01);
}

}  // namespace
}  // namespace gouge::test
