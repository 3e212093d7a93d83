#pragma once
// The configuration of a gouge run: a plain struct of SI values, loaded from a TOML file on top of
// a built-in preset, changed by `--set section.key=value`, validated before anything runs, and
// written back as commented TOML by `gouge config`.
//
// Every key, its meaning, unit, allowed range and preset values live in one table (schema.cpp);
// loading, validation and the `gouge config` output all read it. The comments on the fields
// below are short: `gouge config` prints the full ones.
//
//   const Config config = load_config("run.toml", {"loading.normal_stress=20 MPa"}, "default");
//
// A value-initialised Config is all zeros and not valid: start from default_config(),
// paper_config() or load_config().

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gouge::config {

struct RunConfig {
  double duration = 0.0;              // s of shearing, counted from the end of compaction
  std::int64_t steps = 0;             // shear steps; when > 0 it replaces duration
  std::int64_t seed = 0;              // >= 0; every random draw derives from it
  std::int64_t threads = 0;           // 0: all cores
  std::string output_directory;       // where the run writes
  std::int64_t series_every = 0;      // steps between rows of the time series
  std::int64_t snapshot_every = 0;    // steps between snapshots; 0: none
  std::int64_t checkpoint_every = 0;  // steps between checkpoints; 0: only on SIGINT/SIGTERM
  bool operator==(const RunConfig&) const = default;
};

struct SampleConfig {
  std::int64_t grains = 0;    // number of grains generated
  double diameter_min = 0.0;  // m
  double diameter_max = 0.0;  // m
  std::string distribution;   // "uniform": diameters uniform in [diameter_min, diameter_max]
  double length = 0.0;        // m, period along x (shear direction)
  double width = 0.0;         // m, between the frictionless z walls
  double thickness = 0.0;     // m, initial layer thickness along y, between the plates
  double density = 0.0;       // kg/m³
  std::string particle_file;  // CSV packing to start from; empty: generate
  bool operator==(const SampleConfig&) const = default;
};

struct MaterialConfig {
  double youngs_modulus = 0.0;     // Pa
  double poisson_ratio = 0.0;      // 1
  double restitution = 0.0;        // 1, normal coefficient of restitution
  double grain_friction = 0.0;     // grain–grain
  double fragment_friction = 0.0;  // any contact with a fragment, except plates and walls
  double plate_friction = 0.0;     // grain or fragment against a plate sphere
  double wall_friction = 0.0;      // against the z walls
  bool operator==(const MaterialConfig&) const = default;
};

struct PlatesConfig {
  double sphere_diameter = 0.0;  // m
  double spacing = 0.0;          // m, nominal lattice spacing (see plate_lattice)
  double top_mass = 0.0;         // kg; 0: the mass of its spheres (see top_plate_mass)
  bool operator==(const PlatesConfig&) const = default;
};

struct LoadingConfig {
  double normal_stress = 0.0;                // Pa on the top plate
  double shear_velocity = 0.0;               // m/s of the bottom plate along x
  std::string servo;                         // "newtonian" or "proportional"
  double servo_gain = 0.0;                   // m/(s·Pa), proportional servo
  double servo_max_velocity = 0.0;           // m/s, proportional servo
  bool prepare = true;                       // compact and settle first; false: shear at once
  double compaction_velocity = 0.0;          // m/s of the top plate while compacting
  double compaction_friction = 0.0;          // grain–grain μ while compacting and settling
  double compaction_youngs_modulus = 0.0;    // Pa while compacting
  double compaction_time_step = 0.0;         // s while compacting
  std::int64_t compaction_settle_steps = 0;  // steps held at the target stress before shearing
  std::int64_t compaction_max_steps = 0;     // give up compacting after this many steps
  bool operator==(const LoadingConfig&) const = default;
};

struct IntegrationConfig {
  double time_step = 0.0;      // s, at the start of shearing
  double time_step_min = 0.0;  // s, lower bound of the adaptive step
  double time_step_max = 0.0;  // s, upper bound of the adaptive step
  double skin = 0.0;           // m, Verlet skin of the neighbour list
  bool operator==(const IntegrationConfig&) const = default;
};

struct BreakageConfig {
  bool enabled = false;
  double critical_strength = 0.0;        // Pa, q_crit of the Weibull law; +inf: unbreakable
  double weibull_modulus = 0.0;          // m
  double characteristic_diameter = 0.0;  // m, d0
  std::int64_t check_every = 0;          // steps between breakage passes
  double start_time = 0.0;               // s after the start of shearing
  double min_diameter = 0.0;             // m; smaller grains do not break
  double relaxation_tolerance = 0.0;     // overlap left, as a fraction of the fragment radius
  std::int64_t relaxation_max_iterations = 0;
  bool operator==(const BreakageConfig&) const = default;
};

// What `gouge analyze` does with the run (tools/analysis/README.md); none of it changes the
// trajectory, so all of it may change on resume.
struct AnalysisConfig {
  bool after_run = true;           // analyse the run when it ends
  bool plots = false;              // and draw the plots (matplotlib)
  double window_start = 0.0;       // s of shearing
  double window_end = 0.0;         // s of shearing
  double threshold = 0.0;          // friction drop a slip must exceed
  double major_threshold = 0.0;    // the second threshold counted (paper Fig. 7b)
  std::int64_t merge_steps = 0;    // drops this close are one slip event
  double reversal = 0.0;           // noise tolerance of the friction extrema
  double microslip_min = 0.0;      // smallest drop counted as a microslip
  double type_onset_window = 0.0;  // s, breakage–slip types 1 and 2
  double type_after_window = 0.0;  // s, breakage–slip type 3
  double psd_fit_min = 0.0;        // m; 0: the smallest diameter present
  double psd_fit_max = 0.0;        // m; 0: sample.diameter_min
  bool operator==(const AnalysisConfig&) const = default;
};

struct Config {
  RunConfig run;
  SampleConfig sample;
  MaterialConfig material;
  PlatesConfig plates;
  LoadingConfig loading;
  IntegrationConfig integration;
  BreakageConfig breakage;
  AnalysisConfig analysis;
  bool operator==(const Config&) const = default;
};

// A configuration that cannot be used: one message per problem, each naming the key, the value
// and what is allowed. The gouge command prints them and exits with config_error_exit_code.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::string message);
  explicit ConfigError(std::vector<std::string> messages);
  const std::vector<std::string>& messages() const noexcept { return messages_; }

 private:
  std::vector<std::string> messages_;
};
inline constexpr int config_error_exit_code = 2;

// ---- presets -----------------------------------------------------------------------------------

// "default": about 2000 grains in a 5.5 mm period, a layer 0.75 mm thick, 0.02 s of shear (a
// few minutes on two cores);
// "paper": Wang et al., Table 1 (7996 grains, 11 × 1.5 × 0.8 mm³, 10 MPa, 12 mm/s, dt 1e-8 s).
std::span<const std::string_view> preset_names();
Config preset_config(std::string_view name);  // throws ConfigError for an unknown name
Config default_config();
Config paper_config();

// ---- loading -----------------------------------------------------------------------------------

// The preset, then the TOML file (if any), then the overrides ("section.key=value", in order);
// then validate(). Relative paths in the file (sample.particle_file) are taken relative to the
// file's directory. Throws ConfigError listing every problem found.
Config load_config(const std::optional<std::filesystem::path>& file,
                   const std::vector<std::string>& overrides = {},
                   std::string_view preset = "default");

// The same from TOML text; `source_name` is used in messages, relative paths are taken relative
// to `base_directory`.
Config parse_config(std::string_view toml, const std::vector<std::string>& overrides = {},
                    std::string_view preset = "default", std::string_view source_name = "config",
                    const std::filesystem::path& base_directory = {});

// Sets one key ("section.key") from a value written as in TOML or on the command line: a number,
// a string with a unit ("10 MPa", quotes optional), true/false, inf. Does not validate the
// result; throws ConfigError for an unknown key or a value of the wrong type or unit.
void set_value(Config& config, std::string_view key, std::string_view value);
// One "section.key=value" override, as set_value.
void apply_override(Config& config, std::string_view assignment);
// A key's value as `gouge config` writes it ("10 MPa", "7996", "true", "\"uniform\"").
std::string value_text(const Config& config, std::string_view key);

// ---- output ------------------------------------------------------------------------------------

// The complete configuration as TOML with a comment per key (meaning, unit, allowed range);
// parse_config(render_config(c)) == c for every c.
std::string render_config(const Config& config);

// ---- validation --------------------------------------------------------------------------------

// Every problem of a configuration, one message each; empty when it is valid.
std::vector<std::string> validation_errors(const Config& config);
// Throws ConfigError with validation_errors(config) unless it is empty.
void validate(const Config& config);

// The time step allowed is at most rayleigh_fraction of the Rayleigh time of the smallest grain
// (integration.time_step, loading.compaction_time_step with its modulus) and, with breakage on,
// integration.time_step_min at most that of the smallest fragment. LIGGGHTS warns above 0.2 too.
inline constexpr double rayleigh_fraction = 0.2;
// Grains may fill at most this fraction of length × width × thickness (random close packing).
inline constexpr double max_packing_fraction = 0.64;

// Rayleigh time of a sphere: T_R = π r √(ρ/G) / (0.1631 ν + 0.8766), G = E / (2 (1 + ν)).
double rayleigh_time(double radius, double youngs_modulus, double poisson_ratio, double density);
// rayleigh_fraction × the Rayleigh time of the smallest grain (sample.diameter_min).
double time_step_limit(const Config& config);
// The smallest fragment breakage can make: a grain of breakage.min_diameter split into four
// fragments of equal mass, min_diameter · 4^(−1/3).
double smallest_fragment_diameter(const Config& config);
// Mean volume of a grain drawn from the diameter distribution, m³.
double mean_grain_volume(const Config& config);

// ---- derived set-up ----------------------------------------------------------------------------

// The plate lattice: count_x = round(length / spacing) spheres along x, spaced length / count_x
// (commensurate with the period), and count_z = floor(width / spacing) rows along z spaced
// `spacing` and centred between the walls: z_k = first_z + k · spacing_z.
struct PlateLattice {
  int count_x = 0, count_z = 0;
  double spacing_x = 0.0, spacing_z = 0.0, first_z = 0.0;  // m
};
PlateLattice plate_lattice(const Config& config);
// plates.top_mass, or when it is 0 the mass of the top plate's spheres at the grain density.
double top_plate_mass(const Config& config);
// normal_stress × length × width: the force on the top plate, N (88 N in the paper).
double normal_force(const Config& config);

// For the run driver: throws ConfigError (naming run.output_directory) when `directory` exists
// and is not an empty directory.
void check_output_directory(const std::filesystem::path& directory);

}  // namespace gouge::config
