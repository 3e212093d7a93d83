// Validation: every rule fires, alone, naming its key; the Rayleigh limit; derived quantities.

#include <cmath>
#include <functional>
#include <limits>
#include <ostream>

#include <gtest/gtest.h>

#include "config/config.hpp"
#include "config/schema.hpp"
#include "config_test_support.hpp"

namespace gouge::config {
namespace {

using testing::config_errors;
using testing::contains;
using testing::TemporaryDirectory;

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Hand computation for a 90 µm grain (r = 45 µm) with E = 65 GPa, ν = 0.25, ρ = 2900 kg/m³:
// G = E / (2 (1 + ν)) = 26 GPa, √(ρ/G) = √(2900 / 26e9) = 3.339737e-4 s/m, π r = 1.413717e-4 m,
// 0.1631 ν + 0.8766 = 0.917375, so T_R = 1.413717e-4 · 3.339737e-4 / 0.917375 = 5.146688e-8 s
// and the limit 0.2 T_R = 1.029338e-8 s: the paper's 1e-8 s is just below it.
TEST(Rayleigh, NinetyMicronGrainOfThePaper) {
  EXPECT_NEAR(rayleigh_time(45e-6, 65e9, 0.25, 2900.0), 5.146688e-8, 1e-14);
  EXPECT_NEAR(time_step_limit(paper_config()), 1.029338e-8, 1e-14);
  EXPECT_EQ(rayleigh_fraction, 0.2);
  EXPECT_LT(paper_config().integration.time_step, time_step_limit(paper_config()));
  // Linear in the radius, 1/√E.
  EXPECT_NEAR(rayleigh_time(90e-6, 65e9, 0.25, 2900.0), 2.0 * 5.146688e-8, 2e-14);
  EXPECT_NEAR(rayleigh_time(45e-6, 65e9 / 4.0, 0.25, 2900.0), 2.0 * 5.146688e-8, 2e-14);
}

TEST(Derived, PlatesOfThePaper) {
  const Config c = paper_config();
  const PlateLattice lattice = plate_lattice(c);
  EXPECT_EQ(lattice.count_x, 73);  // 11 mm / 73 = 150.685 µm (bench/data/shear8k.md)
  EXPECT_EQ(lattice.count_z, 5);   // z = 100, 250, ..., 700 µm
  EXPECT_DOUBLE_EQ(lattice.spacing_x, 11e-3 / 73);
  EXPECT_DOUBLE_EQ(lattice.spacing_z, 150e-6);
  EXPECT_DOUBLE_EQ(lattice.first_z, 100e-6);
  EXPECT_NEAR(top_plate_mass(c), 1.8705239e-6, 1e-13);  // 365 · 2900 · π/6 · (150 µm)³
  EXPECT_DOUBLE_EQ(normal_force(c), 88.0);
  Config heavy = c;
  heavy.plates.top_mass = 1e-3;
  EXPECT_EQ(top_plate_mass(heavy), 1e-3);
  EXPECT_NEAR(smallest_fragment_diameter(c), 44.0972e-6, 1e-10);  // 70 µm · 4^(-1/3)
  EXPECT_NEAR(mean_grain_volume(c), 9.613274e-13, 1e-18);  // π/6 (150⁴ − 90⁴)/(4 · 60) µm³
}

TEST(Validate, PresetsPassAndValidateThrowsEverything) {
  EXPECT_NO_THROW(validate(default_config()));
  EXPECT_NO_THROW(validate(paper_config()));
  Config c = default_config();
  c.sample.grains = 0;
  c.material.poisson_ratio = 0.7;
  c.run.output_directory.clear();
  const auto errors = config_errors([&] { validate(c); });
  EXPECT_EQ(errors.size(), 3u);
}

// Every key with a bound, set just outside it, gives one message naming the key and the range.
TEST(Validate, EveryRangeNamesItsKey) {
  int checked = 0;
  for (const Key& key : schema()) {
    if (key.kind != Kind::quantity && key.kind != Kind::number && key.kind != Kind::integer)
      continue;
    std::vector<double> outside;
    if (std::isfinite(key.range.lower))
      outside.push_back(key.range.lower_open ? key.range.lower : key.range.lower - 1.0);
    if (std::isfinite(key.range.upper))
      outside.push_back(key.range.upper_open ? key.range.upper : key.range.upper + 1.0);
    for (double value : outside) {
      Config c = default_config();
      if (key.kind == Kind::integer)
        key.integer(c) = static_cast<std::int64_t>(value);
      else
        key.real(c) = value;
      const auto errors = validation_errors(c);
      ASSERT_EQ(errors.size(), 1u) << key.full_name() << " = " << value;
      EXPECT_EQ(errors[0].rfind(key.full_name() + " = ", 0), 0u) << errors[0];
      EXPECT_TRUE(contains(errors[0], "is out of range; allowed: " + key.range.describe()))
          << errors[0];
      ++checked;
    }
  }
  EXPECT_GE(checked, 40);
}

TEST(Validate, NonFiniteValues) {
  Config c = default_config();
  c.sample.density = nan;
  auto errors = validation_errors(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "sample.density = nan is out of range; allowed: a finite value > 0");
  c = default_config();
  c.integration.skin = inf;
  errors = validation_errors(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "integration.skin = inf is out of range; allowed: a finite value > 0");
  c = default_config();
  c.breakage.critical_strength = inf;  // unbreakable
  EXPECT_EQ(validation_errors(c), std::vector<std::string>{});
  c.breakage.critical_strength = -inf;
  errors = validation_errors(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "breakage.critical_strength = -inf")) << errors[0];
}

struct Rule {
  const char* name;
  std::function<void(Config&)> change;
  const char* key;      // the message starts with "key = "
  const char* message;  // and contains this
};

void PrintTo(const Rule& rule, std::ostream* out) {
  *out << rule.name;
}

class Rules : public ::testing::TestWithParam<Rule> {};

TEST_P(Rules, FiresAloneNamingTheKey) {
  const Rule& rule = GetParam();
  Config c = default_config();
  rule.change(c);
  const auto errors = validation_errors(c);
  ASSERT_EQ(errors.size(), 1u) << ::testing::PrintToString(errors);
  EXPECT_EQ(errors[0].rfind(std::string(rule.key) + " = ", 0), 0u) << errors[0];
  EXPECT_TRUE(contains(errors[0], rule.message)) << errors[0];
  EXPECT_TRUE(contains(errors[0], "allowed")) << errors[0];
}

std::string rule_name(const ::testing::TestParamInfo<Rule>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(
    Validate, Rules,
    ::testing::Values(
        Rule{"Distribution", [](Config& c) { c.sample.distribution = "normal"; },
             "sample.distribution", "'normal' is not a choice; allowed: \"uniform\""},
        Rule{"ServoTypo", [](Config& c) { c.loading.servo = "newtonain"; }, "loading.servo",
             "(did you mean \"newtonian\"?)"},
        Rule{"EmptyOutputDirectory", [](Config& c) { c.run.output_directory.clear(); },
             "run.output_directory", "is empty"},
        Rule{"NoDurationNoSteps", [](Config& c) { c.run.duration = 0.0; }, "run.duration",
             "run.steps = 0: the run would not shear"},
        Rule{"DiametersReversed",
             [](Config& c) {
               c.sample.diameter_min = 150e-6;
               c.sample.diameter_max = 90e-6;
             },
             "sample.diameter_min",
             "150 um is larger than sample.diameter_max = 90 um: the diameter range is reversed"},
        Rule{"GrainTallerThanTheLayer",
             [](Config& c) {
               c.sample.thickness = 0.14e-3;
               c.sample.grains = 10;
             },
             "sample.diameter_max", "150 um does not fit into the box"},
        Rule{"TooManyGrains", [](Config& c) { c.sample.grains = 2500; }, "sample.grains",
             "a solid fraction of at most 0.64, i.e. at most 2196 grains in this box"},
        Rule{"PeriodTooShort",
             [](Config& c) {
               c.sample.length = 0.4e-3;
               c.sample.grains = 100;
             },
             "sample.length", "three contact cut-offs: 3 x (150 um largest diameter + 10 um skin)"},
        Rule{"PlateSpacingWiderThanTheBox", [](Config& c) { c.plates.spacing = 1e-3; },
             "plates.spacing", "no row of plate spheres fits"},
        Rule{"TimeStepAboveRayleigh", [](Config& c) { c.integration.time_step = 1.1e-8; },
             "integration.time_step",
             "above the stability limit 1.029e-8 s: 0.2 of the Rayleigh time 5.147e-8 s of the "
             "smallest grain"},
        Rule{"TimeStepAboveRayleighOfSmallerGrains",
             [](Config& c) {
               c.sample.diameter_min = 60e-6;
               c.loading.compaction_time_step = 5e-9;
             },
             "integration.time_step", "above the stability limit 6.862e-9 s"},
        Rule{"CompactionTimeStepAboveRayleigh",
             [](Config& c) { c.loading.compaction_time_step = 1.2e-8; },
             "loading.compaction_time_step", "above the stability limit 1.029e-8 s"},
        Rule{"TimeStepBoundsReversed", [](Config& c) { c.integration.time_step_min = 2e-8; },
             "integration.time_step_min", "is larger than integration.time_step_max"},
        Rule{"TimeStepOutsideItsBounds", [](Config& c) { c.integration.time_step = 4e-9; },
             "integration.time_step", "is outside [integration.time_step_min"},
        Rule{"FragmentsTooSmallForTheTimeStep",
             [](Config& c) {
               c.breakage.enabled = true;
               c.breakage.min_diameter = 50e-6;
             },
             "integration.time_step_min",
             "above the stability limit 3.602e-9 s of the smallest fragment"},
        Rule{"BreakageStartsAfterTheEnd",
             [](Config& c) {
               c.breakage.enabled = true;
               c.breakage.start_time = 0.05;
             },
             "breakage.start_time", "is not before the end of the run (run.duration = 0.02 s)"},
        Rule{"ParticleFileMissing",
             [](Config& c) { c.sample.particle_file = "/nonexistent/packing.csv"; },
             "sample.particle_file", "'/nonexistent/packing.csv': does not exist"},
        Rule{"ParticleFileIsADirectory", [](Config& c) { c.sample.particle_file = "/"; },
             "sample.particle_file", "is a directory"}),
    rule_name);

TEST(Validate, RulesThatMustNotFire) {
  Config c = default_config();
  c.run.duration = 0.0;
  c.run.steps = 1000;  // steps instead of a duration
  c.breakage.enabled = true;
  c.breakage.start_time = 1.0;  // beyond the duration, but the run is counted in steps
  EXPECT_EQ(validation_errors(c), std::vector<std::string>{});

  c = default_config();
  c.breakage.enabled = true;  // 70 um fragments are fine with time_step_min = 5e-9 s
  EXPECT_EQ(validation_errors(c), std::vector<std::string>{});

  c = default_config();
  c.breakage.min_diameter = 50e-6;                // breakage off: fragments do not matter
  c.sample.diameter_max = c.sample.diameter_min;  // one size
  EXPECT_EQ(validation_errors(c), std::vector<std::string>{});

  c = paper_config();
  c.loading.compaction_youngs_modulus = 10e9;  // softer: larger steps are stable
  c.loading.compaction_time_step = 2e-8;
  EXPECT_EQ(validation_errors(c), std::vector<std::string>{});

  c = paper_config();
  c.sample.grains = 8787;  // the most that fit at 0.64
  EXPECT_EQ(validation_errors(c), std::vector<std::string>{});
  c.sample.grains = 8788;
  EXPECT_EQ(validation_errors(c).size(), 1u);
}

TEST(Validate, ParticleFiles) {
  TemporaryDirectory directory;
  Config c = default_config();
  c.sample.particle_file = GOUGE_SHEAR8K_CSV;
  EXPECT_EQ(validation_errors(c), std::vector<std::string>{});

  c.sample.particle_file = directory.write("empty.csv", "").string();
  auto errors = validation_errors(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "is empty; expected a CSV header line")) << errors[0];

  c.sample.particle_file = directory.write("no-header.csv", "1,grain,0,0,0,1e-4\n").string();
  errors = validation_errors(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "has no column 'x' in its header line")) << errors[0];

  c.sample.particle_file = directory.write("ok.csv", "x, y, z, diameter\r\n").string();
  EXPECT_EQ(validation_errors(c), std::vector<std::string>{});
}

TEST(OutputDirectory, NewOrEmptyOnly) {
  TemporaryDirectory directory;
  EXPECT_NO_THROW(check_output_directory(directory.path() / "new"));
  EXPECT_NO_THROW(check_output_directory(directory.path()));  // exists, empty
  const auto file = directory.write("series.h5", "x");
  auto errors = config_errors([&] { check_output_directory(directory.path()); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("run.output_directory = '", 0), 0u) << errors[0];
  EXPECT_TRUE(contains(errors[0], "exists and is not an empty directory")) << errors[0];
  errors = config_errors([&] { check_output_directory(file); });
  EXPECT_EQ(errors.size(), 1u);
}

}  // namespace
}  // namespace gouge::config
