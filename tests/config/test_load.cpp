// Presets, loading TOML, --set overrides, unknown keys, rendering and its round trip, paper.toml.

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "config/command.hpp"
#include "config/config.hpp"
#include "config/schema.hpp"
#include "config_test_support.hpp"

namespace gouge::config {
namespace {

using testing::config_errors;
using testing::contains;
using testing::TemporaryDirectory;

constexpr double inf = std::numeric_limits<double>::infinity();

Config with(const std::vector<std::string>& overrides, std::string_view preset = "default") {
  return parse_config("", overrides, preset);
}

// ---- presets -----------------------------------------------------------------------------------

TEST(Presets, BothAreValid) {
  EXPECT_EQ(validation_errors(default_config()), std::vector<std::string>{});
  EXPECT_EQ(validation_errors(paper_config()), std::vector<std::string>{});
  EXPECT_EQ(preset_config("paper"), paper_config());
  EXPECT_EQ(preset_config("default"), default_config());
  const auto errors = config_errors([] { preset_config("papr"); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "unknown preset 'papr'")) << errors[0];
}

// Wang, Carmeliet, Zhou & Dorostkar, Table 1, and DESIGN §4.
TEST(Presets, PaperIsTable1) {
  const Config c = paper_config();
  EXPECT_EQ(c.sample.grains, 7996);
  EXPECT_EQ(c.sample.diameter_min, 90e-6);
  EXPECT_EQ(c.sample.diameter_max, 150e-6);
  EXPECT_EQ(c.sample.distribution, "uniform");
  EXPECT_EQ(c.sample.length, 11e-3);
  EXPECT_EQ(c.sample.thickness, 1.5e-3);
  EXPECT_EQ(c.sample.width, 0.8e-3);
  EXPECT_EQ(c.sample.density, 2900.0);
  EXPECT_EQ(c.material.youngs_modulus, 65e9);
  EXPECT_EQ(c.material.poisson_ratio, 0.25);
  EXPECT_EQ(c.material.restitution, 0.87);
  EXPECT_EQ(c.material.grain_friction, 0.5);
  EXPECT_EQ(c.material.fragment_friction, 0.9);
  EXPECT_EQ(c.material.wall_friction, 0.0);
  EXPECT_EQ(c.loading.normal_stress, 10e6);
  EXPECT_EQ(c.loading.shear_velocity, 12e-3);
  EXPECT_EQ(c.integration.time_step, 1e-8);
  EXPECT_EQ(c.integration.time_step_min, 0.5e-8);
  EXPECT_EQ(c.integration.time_step_max, 1.5e-8);
  EXPECT_EQ(c.integration.skin, 10e-6);
  EXPECT_EQ(c.plates.sphere_diameter, 150e-6);
  EXPECT_EQ(c.plates.spacing, 150e-6);
  EXPECT_EQ(c.breakage.weibull_modulus, 2.17);
  EXPECT_EQ(c.breakage.characteristic_diameter, 250e-6);
  EXPECT_EQ(c.breakage.check_every, 5000);
  EXPECT_EQ(c.breakage.start_time, 0.15);
  EXPECT_FALSE(c.breakage.enabled);
  EXPECT_EQ(c.run.duration, 0.75);
}

// The default is the paper's layer in half its period and half its thickness: the same solid
// fraction, ~2000 grains.
TEST(Presets, DefaultIsAShorterThinnerPaperLayer) {
  const Config d = default_config(), p = paper_config();
  EXPECT_EQ(d.sample.grains, 2000);
  const auto fraction = [](const Config& c) {
    return static_cast<double>(c.sample.grains) * mean_grain_volume(c) /
           (c.sample.length * c.sample.width * c.sample.thickness);
  };
  EXPECT_NEAR(fraction(d), fraction(p), 0.01 * fraction(p));
  EXPECT_EQ(d.material, p.material);
  EXPECT_EQ(d.integration, p.integration);
  EXPECT_EQ(d.loading, p.loading);
  EXPECT_LT(d.run.duration, p.run.duration);
  EXPECT_LT(d.breakage.start_time, d.run.duration);
}

// ---- files -------------------------------------------------------------------------------------

TEST(Load, PaperTomlEqualsThePaperPreset) {
  EXPECT_EQ(load_config(GOUGE_PAPER_TOML, {}, "default"), paper_config());
}

TEST(Load, AFileOverlaysThePresetAndOverridesComeLast) {
  const Config c = parse_config(R"(
[sample]
grains = 1500
diameter_min = "0.1 mm"
[loading]
normal_stress = "20 MPa"
shear_velocity = 0.006    # plain SI: m/s
[breakage]
enabled = true
critical_strength = inf
)",
                                {"loading.normal_stress=5 MPa"});
  EXPECT_EQ(c.sample.grains, 1500);
  EXPECT_EQ(c.sample.diameter_min, 0.1e-3);
  EXPECT_EQ(c.loading.normal_stress, 5e6);
  EXPECT_EQ(c.loading.shear_velocity, 0.006);
  EXPECT_TRUE(c.breakage.enabled);
  EXPECT_EQ(c.breakage.critical_strength, inf);
  EXPECT_EQ(c.sample.length, default_config().sample.length);  // not in the file: the preset's
}

TEST(Load, UnknownKeySuggestsTheNearestWithItsLine) {
  const auto errors = config_errors([] {
    parse_config("[sample]\ngrains = 100\ndiamter_min = \"90 um\"\n", {}, "default", "run.toml");
  });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0],
            "run.toml:3: unknown key sample.diamter_min; did you mean sample.diameter_min?");
}

TEST(Load, KeyInTheWrongSectionSuggestsItsSection) {
  const auto errors =
      config_errors([] { parse_config("[sample]\nyoungs_modulus = \"65 GPa\"\n"); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "did you mean material.youngs_modulus?")) << errors[0];
}

TEST(Load, UnknownSectionAndKeysOutsideSections) {
  auto errors = config_errors([] { parse_config("[loadng]\nnormal_stress = \"10 MPa\"\n"); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "unknown section [loadng]; did you mean [loading]?"))
      << errors[0];
  errors = config_errors([] { parse_config("grains = 100\n"); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0],
                       "unknown key grains outside any section; did you mean "
                       "sample.grains?"))
      << errors[0];
  errors = config_errors([] { parse_config("[sample]\nfoo = 1\n"); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "unknown key sample.foo; the keys of [sample] are: grains,"))
      << errors[0];
  errors = config_errors([] { parse_config("[sample.box]\nlength = 1\n"); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "unknown key sample.box")) << errors[0];
}

TEST(Load, WrongTypesAndUnitsNameKeyValueAndWhatIsAllowed) {
  const auto errors = config_errors([] {
    parse_config(R"([loading]
normal_stress = "12 mm/s"
[sample]
grains = "many"
diameter_max = true
distribution = 3
[breakage]
enabled = "yes"
check_every = 2.5
[material]
poisson_ratio = "0.25"
)",
                 {}, "default", "bad.toml");
  });
  ASSERT_EQ(errors.size(), 7u);
  EXPECT_EQ(errors[0],
            "bad.toml:2: loading.normal_stress = '12 mm/s': expected a stress (Pa, kPa, MPa, GPa); "
            "'mm/s' is a velocity");
  EXPECT_EQ(errors[1], "bad.toml:4: sample.grains = 'many': expected an integer, not a string");
  EXPECT_EQ(errors[2],
            "bad.toml:5: sample.diameter_max = true: expected a length (m, cm, mm, um, nm) or a "
            "plain number in m, not a boolean");
  EXPECT_EQ(errors[3], "bad.toml:6: sample.distribution = 3: expected a string, not an integer");
  EXPECT_EQ(errors[4],
            "bad.toml:8: breakage.enabled = 'yes': expected true or false, not a string");
  EXPECT_EQ(errors[5], "bad.toml:9: breakage.check_every = 2.5: expected an integer");
  EXPECT_EQ(errors[6],
            "bad.toml:11: material.poisson_ratio = '0.25': expected a number, not a string");
}

TEST(Load, InfinityOnlyWhereAllowed) {
  const auto errors = config_errors([] { parse_config("[integration]\nskin = inf\n"); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "integration.skin = inf: must be finite")) << errors[0];
  EXPECT_EQ(parse_config("[breakage]\ncritical_strength = \"inf\"\n").breakage.critical_strength,
            inf);
  EXPECT_EQ(parse_config("[sample]\ngrains = 2e3\n").sample.grains, 2000);  // an integral float
}

TEST(Load, SyntaxErrorsGiveLineAndColumn) {
  const auto errors =
      config_errors([] { parse_config("[run]\nseed = = 3\n", {}, "default", "x.toml"); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "x.toml:2:")) << errors[0];
  EXPECT_TRUE(contains(errors[0], "TOML syntax error")) << errors[0];
}

TEST(Load, MissingFile) {
  const auto errors = config_errors([] { load_config("/nonexistent/gouge.toml"); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "cannot read the configuration file '/nonexistent/gouge.toml'"))
      << errors[0];
}

TEST(Load, ParticleFileIsRelativeToTheConfigFile) {
  TemporaryDirectory directory;
  std::filesystem::create_directories(directory.path() / "data");
  directory.write("data/packing.csv", testing::particle_header);
  const auto file = directory.write("run.toml", "[sample]\nparticle_file = \"data/packing.csv\"\n");
  const Config c = load_config(file);
  EXPECT_EQ(c.sample.particle_file, (directory.path() / "data/packing.csv").string());
}

TEST(Load, LoadValidates) {
  const auto errors = config_errors([] { parse_config("[sample]\ngrains = 0\n"); });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors[0], "sample.grains = 0 is out of range; allowed: >= 1")) << errors[0];
}

// ---- --set -------------------------------------------------------------------------------------

TEST(Overrides, ValuesAreReadAsTomlValues) {
  const Config c = with({"loading.normal_stress=20 MPa", "loading.shear_velocity = 6 mm/s",
                         "breakage.enabled=true", "breakage.critical_strength=inf",
                         "sample.grains=1500", "material.grain_friction=0.3",
                         "integration.time_step=5e-9", "sample.diameter_min=\"95 um\"",
                         "run.steps=2e4", "run.output_directory=out/run-1", "run.seed=7_001"});
  EXPECT_EQ(c.loading.normal_stress, 20e6);
  EXPECT_EQ(c.loading.shear_velocity, 6e-3);
  EXPECT_TRUE(c.breakage.enabled);
  EXPECT_EQ(c.breakage.critical_strength, inf);
  EXPECT_EQ(c.sample.grains, 1500);
  EXPECT_EQ(c.material.grain_friction, 0.3);
  EXPECT_EQ(c.integration.time_step, 5e-9);
  EXPECT_EQ(c.sample.diameter_min, 95e-6);
  EXPECT_EQ(c.run.steps, 20000);
  EXPECT_EQ(c.run.output_directory, "out/run-1");
  EXPECT_EQ(c.run.seed, 7001);
}

TEST(Overrides, StringKeysTakeTheTextAsWritten) {
  EXPECT_EQ(with({"run.output_directory=2024"}).run.output_directory, "2024");
  EXPECT_EQ(with({"run.output_directory=true"}).run.output_directory, "true");
  EXPECT_EQ(with({"run.output_directory='a b'"}).run.output_directory, "a b");
  EXPECT_EQ(with({"loading.servo=proportional"}).loading.servo, "proportional");
}

TEST(Overrides, LaterOverridesWin) {
  EXPECT_EQ(with({"sample.grains=100", "sample.grains=200"}).sample.grains, 200);
}

TEST(Overrides, ErrorsNameTheOverride) {
  const auto errors = config_errors([] {
    with({"loading.normal_stres=10 MPa", "sample.grains=many", "breakage.enabled=yes",
          "sample.grains=2.5", "justtext", "loading.normal_stress=12 mm/s"});
  });
  ASSERT_EQ(errors.size(), 6u);
  EXPECT_EQ(errors[0],
            "--set unknown key loading.normal_stres; did you mean loading.normal_stress?");
  EXPECT_EQ(errors[1], "--set sample.grains = 'many': expected an integer, not a string");
  EXPECT_EQ(errors[2], "--set breakage.enabled = 'yes': expected true or false, not a string");
  EXPECT_EQ(errors[3], "--set sample.grains = 2.5: expected an integer");
  EXPECT_EQ(errors[4], "--set 'justtext': expected section.key=value");
  EXPECT_EQ(errors[5],
            "--set loading.normal_stress = '12 mm/s': expected a stress (Pa, kPa, MPa, GPa); "
            "'mm/s' is a velocity");
}

TEST(Overrides, OnTopOfTheChosenPreset) {
  const Config c = with({"sample.grains=5000"}, "paper");
  EXPECT_EQ(c.sample.grains, 5000);
  EXPECT_EQ(c.sample.length, 11e-3);
}

// ---- rendering ---------------------------------------------------------------------------------

TEST(Render, EveryKeyOnceWithAComment) {
  const std::string text = render_config(paper_config());
  std::set<std::string> seen;
  std::istringstream lines(text);
  std::string previous, line;
  while (std::getline(lines, line)) {
    if (!line.empty() && line[0] != '#' && line[0] != '[') {
      const std::string name = line.substr(0, line.find(" = "));
      EXPECT_TRUE(seen.insert(name).second) << name;
      EXPECT_EQ(previous.rfind("# ", 0), 0u) << "no comment above " << name;
    }
    EXPECT_LE(line.size(), 100u) << line;
    previous = line;
  }
  EXPECT_EQ(seen.size(), schema().size());
}

TEST(Render, RoundTripsBothPresets) {
  for (std::string_view preset : preset_names()) {
    const Config c = preset_config(preset);
    EXPECT_EQ(parse_config(render_config(c)), c) << preset;
    // Loaded on top of the other preset too: the output is complete.
    EXPECT_EQ(parse_config(render_config(c), {}, preset == "paper" ? "default" : "paper"), c);
  }
}

TEST(Render, RoundTripsAwkwardValues) {
  TemporaryDirectory directory;
  const auto particles = directory.write("we\"ird\\name.csv", testing::particle_header);
  Config c = default_config();
  c.sample.length = 5.5e-3 + 1.0 / 3.0 * 1e-6;  // no short text in mm
  c.sample.diameter_min = 90e-6 * (1.0 + 1e-15);
  c.loading.servo_gain = 1.0 / 7.0 * 1e-8;
  c.breakage.enabled = true;
  c.breakage.critical_strength = inf;
  c.material.wall_friction = 0.1;
  c.run.output_directory = "out/with \"quotes\" and \\ and \t tab";
  c.sample.particle_file = particles.string();
  c.run.steps = 123456789;
  ASSERT_EQ(validation_errors(c), std::vector<std::string>{});
  const std::string text = render_config(c);
  EXPECT_EQ(parse_config(text), c) << text;
}

TEST(Render, ValueTextAndSetValueRoundTripEveryKey) {
  const Config paper = paper_config();
  Config c = default_config();
  for (const Key& key : schema())
    set_value(c, key.full_name(), value_text(paper, key.full_name()));
  EXPECT_EQ(c, paper);
}

TEST(Render, ValueText) {
  const Config c = paper_config();
  EXPECT_EQ(value_text(c, "loading.normal_stress"), "\"10 MPa\"");
  EXPECT_EQ(value_text(c, "integration.time_step"), "\"1e-8 s\"");
  EXPECT_EQ(value_text(c, "sample.grains"), "7996");
  EXPECT_EQ(value_text(c, "material.wall_friction"), "0.0");
  EXPECT_EQ(value_text(c, "breakage.enabled"), "false");
  EXPECT_EQ(value_text(with({"breakage.critical_strength=inf"}), "breakage.critical_strength"),
            "inf");
}

// ---- gouge config ------------------------------------------------------------------------------

TEST(ConfigCommand, OutputParsesBackToTheSameConfig) {
  for (std::string_view preset : preset_names()) {
    ConfigCommandOptions options;
    options.preset = preset;
    options.overrides = {"sample.grains=1000"};
    ::testing::internal::CaptureStdout();
    const int status = run_config_command(options);
    const std::string output = ::testing::internal::GetCapturedStdout();
    EXPECT_EQ(status, 0);
    Config expected = preset_config(preset);
    expected.sample.grains = 1000;
    EXPECT_EQ(parse_config(output), expected) << preset;
  }
}

TEST(ConfigCommand, InvalidConfigExitsWithTwo) {
  ConfigCommandOptions options;
  options.overrides = {"sample.grains=0", "loading.normal_stress=12 mm/s"};
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int status = run_config_command(options);
  const std::string output = ::testing::internal::GetCapturedStdout();
  const std::string errors = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, config_error_exit_code);
  EXPECT_EQ(config_error_exit_code, 2);
  EXPECT_EQ(output, "");
  EXPECT_TRUE(contains(errors, "gouge: --set loading.normal_stress = '12 mm/s': expected a stress"))
      << errors;
}

}  // namespace
}  // namespace gouge::config
