// The one table of configuration keys. Each entry: section, key, where it lives in Config, its
// type (quantity with a dimension and the unit `gouge config` writes it in, number, integer,
// boolean, text, choice), the allowed range, its value in the "default" and "paper" presets
// (written as on the command line), and its meaning. Loading, validation, the presets and the
// `gouge config` output are all made from it.

#include "config/schema.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <vector>

#include <fmt/core.h>

namespace gouge::config {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// The member `member` of the section `section` of a Config, as a plain function pointer.
template <auto section, auto member>
auto& field(Config& config) {
  return (config.*section).*member;
}

constexpr Range positive{0.0, inf, true, true};
constexpr Range non_negative{0.0, inf, false, true};
constexpr Range at_least_one{1.0, inf, false, true};
constexpr Range unit_interval{0.0, 1.0, true, true};

Key make(std::string_view section, std::string_view name, Field field) {
  Key key;
  key.section = section;
  key.name = name;
  key.field = field;
  return key;
}

struct Presets {
  std::string_view default_value, paper_value;
};

Key quantity(std::string_view section, std::string_view name, RealField real, Dimension dimension,
             std::string_view unit, Range range, Presets presets, std::string_view meaning) {
  Key key = make(section, name, real);
  key.kind = Kind::quantity;
  key.dimension = dimension;
  key.unit = unit;
  key.range = range;
  key.default_value = presets.default_value;
  key.paper_value = presets.paper_value;
  key.meaning = meaning;
  return key;
}

Key number(std::string_view section, std::string_view name, RealField real, Range range,
           Presets presets, std::string_view meaning) {
  Key key = make(section, name, real);
  key.kind = Kind::number;
  key.range = range;
  key.default_value = presets.default_value;
  key.paper_value = presets.paper_value;
  key.meaning = meaning;
  return key;
}

Key integer(std::string_view section, std::string_view name, IntegerField whole, Range range,
            Presets presets, std::string_view meaning) {
  Key key = make(section, name, whole);
  key.kind = Kind::integer;
  key.range = range;
  key.default_value = presets.default_value;
  key.paper_value = presets.paper_value;
  key.meaning = meaning;
  return key;
}

Key boolean(std::string_view section, std::string_view name, BooleanField flag, Presets presets,
            std::string_view meaning) {
  Key key = make(section, name, flag);
  key.kind = Kind::boolean;
  key.default_value = presets.default_value;
  key.paper_value = presets.paper_value;
  key.meaning = meaning;
  return key;
}

Key text(std::string_view section, std::string_view name, TextField string, bool allow_empty,
         Presets presets, std::string_view meaning) {
  Key key = make(section, name, string);
  key.kind = Kind::text;
  key.allow_empty = allow_empty;
  key.default_value = presets.default_value;
  key.paper_value = presets.paper_value;
  key.meaning = meaning;
  return key;
}

Key choice(std::string_view section, std::string_view name, TextField string,
           std::span<const std::string_view> choices, Presets presets, std::string_view meaning) {
  Key key = make(section, name, string);
  key.kind = Kind::choice;
  key.choices = choices;
  key.default_value = presets.default_value;
  key.paper_value = presets.paper_value;
  key.meaning = meaning;
  return key;
}

constexpr std::array<std::string_view, 1> distributions{"uniform"};
constexpr std::array<std::string_view, 2> servos{"newtonian", "proportional"};

constexpr std::array<Section, 8> section_table{{
    {"run", "How long the run lasts, its seed and threads, and what it writes."},
    {"sample",
     "The grains and the box. Axes: x is the shear direction (periodic), y the layer normal "
     "(the plates move along it), z the width (frictionless side walls)."},
    {"material", "Hertz-Mindlin contact properties of grains, fragments, plates and walls."},
    {"plates",
     "The corrugated rigid plates: one layer of spheres each; the bottom plate moves along x, "
     "the top plate along y under the servo."},
    {"loading",
     "Compaction to the target normal stress, then shear: the bottom plate moves along x while "
     "the top plate holds the stress."},
    {"integration", "Velocity Verlet time stepping and the neighbour list."},
    {"breakage",
     "Grain fragmentation: every check_every steps, grains whose octahedral shear stress has "
     "reached their Weibull strength split into four fragments of equal mass."},
    {"analysis",
     "What `gouge analyze` computes (slip events, breakage-slip types, size and force "
     "distributions); times are seconds of shearing. It never changes the run."},
}};

using C = Config;

const std::vector<Key>& key_table() {
  static const std::vector<Key> table{
      // [run]
      quantity("run", "duration", field<&C::run, &RunConfig::duration>, Dimension::time, "s",
               non_negative, {"0.02 s", "0.75 s"},
               "Simulated time of shearing, counted from the moment the bottom plate starts to "
               "move (after compaction). The run ends there unless run.steps is set."),
      integer("run", "steps", field<&C::run, &RunConfig::steps>, non_negative, {"0", "0"},
              "Number of shear steps to run instead of a duration; 0: run for run.duration. When "
              "> 0 it replaces run.duration."),
      integer("run", "seed", field<&C::run, &RunConfig::seed>, non_negative, {"1", "1"},
              "Seed of every random draw (packing, grain strengths, fragment orientations). The "
              "same configuration and seed give the same results bit for bit, for any number of "
              "threads."),
      integer("run", "threads", field<&C::run, &RunConfig::threads>, Range{0.0, 1024.0}, {"0", "0"},
              "Worker threads; 0: all cores. The results do not depend on it."),
      text("run", "output_directory", field<&C::run, &RunConfig::output_directory>, false,
           {"gouge-run", "gouge-paper"},
           "Directory the run writes its series, snapshots, events and checkpoints into; it must "
           "not exist yet or be empty (unless resuming). Relative to the working directory."),
      integer("run", "series_every", field<&C::run, &RunConfig::series_every>, at_least_one,
              {"1000", "1000"},
              "Steps between two rows of the time series (friction, thickness, normal stress, "
              "energies, coordination, ...)."),
      integer("run", "snapshot_every", field<&C::run, &RunConfig::snapshot_every>, non_negative,
              {"200000", "1000000"},
              "Steps between two snapshots of every particle and contact; 0: none."),
      integer("run", "checkpoint_every", field<&C::run, &RunConfig::checkpoint_every>, non_negative,
              {"1000000", "5000000"},
              "Steps between two checkpoints (the complete state, written atomically); 0: only "
              "when interrupted (SIGINT, SIGTERM)."),

      // [sample]
      integer("sample", "grains", field<&C::sample, &SampleConfig::grains>, at_least_one,
              {"2000", "7996"}, "Number of grains generated between the plates."),
      quantity("sample", "diameter_min", field<&C::sample, &SampleConfig::diameter_min>,
               Dimension::length, "um", positive, {"90 um", "90 um"}, "Smallest grain diameter."),
      quantity("sample", "diameter_max", field<&C::sample, &SampleConfig::diameter_max>,
               Dimension::length, "um", positive, {"150 um", "150 um"},
               "Largest grain diameter; equal to diameter_min for grains of one size."),
      choice("sample", "distribution", field<&C::sample, &SampleConfig::distribution>,
             distributions, {"uniform", "uniform"},
             "How diameters are drawn: \"uniform\", uniform in [diameter_min, diameter_max] (the "
             "paper's)."),
      quantity("sample", "length", field<&C::sample, &SampleConfig::length>, Dimension::length,
               "mm", positive, {"5.5 mm", "11 mm"},
               "Period of the box along x, the shear direction."),
      quantity("sample", "width", field<&C::sample, &SampleConfig::width>, Dimension::length, "mm",
               positive, {"0.8 mm", "0.8 mm"},
               "Distance between the frictionless side walls along z."),
      quantity("sample", "thickness", field<&C::sample, &SampleConfig::thickness>,
               Dimension::length, "mm", positive, {"0.75 mm", "1.5 mm"},
               "Nominal thickness of the layer along y, between the plates (the paper's sample is "
               "11 x 1.5 x 0.8 mm^3). The grains must fit into length x width x thickness at a "
               "solid fraction of at most 0.64. Generated grains are inserted at random into a "
               "region this thick, or taller when random insertion needs it (a solid fraction of "
               "0.30), and the compaction then sets the thickness the normal stress holds."),
      quantity("sample", "density", field<&C::sample, &SampleConfig::density>, Dimension::density,
               "kg/m^3", positive, {"2900 kg/m^3", "2900 kg/m^3"},
               "Density of the grains (and of the plate spheres, for plates.top_mass = 0)."),
      [] {
        Key key =
            text("sample", "particle_file", field<&C::sample, &SampleConfig::particle_file>, true,
                 {"", ""},
                 "CSV packing to start from instead of generating one: a header line naming the "
                 "columns, among them x, y, z and diameter (as bench/data/shear8k.csv: "
                 "id,kind,x,y,z,diameter, SI units). Empty: generate. A relative path in a file is "
                 "relative to that file's directory.");
        key.is_path = true;
        return key;
      }(),

      // [material]
      quantity("material", "youngs_modulus", field<&C::material, &MaterialConfig::youngs_modulus>,
               Dimension::stress, "GPa", positive, {"65 GPa", "65 GPa"},
               "Young's modulus E of grains, fragments and plate spheres."),
      number("material", "poisson_ratio", field<&C::material, &MaterialConfig::poisson_ratio>,
             Range{0.0, 0.5, false, true}, {"0.25", "0.25"}, "Poisson ratio."),
      number("material", "restitution", field<&C::material, &MaterialConfig::restitution>,
             Range{0.0, 1.0, true, false}, {"0.87", "0.87"},
             "Normal coefficient of restitution of a collision; it sets the contact damping."),
      number("material", "grain_friction", field<&C::material, &MaterialConfig::grain_friction>,
             non_negative, {"0.5", "0.5"},
             "Coulomb friction coefficient between two grains (the paper varies it from 0.1 to "
             "0.9)."),
      number("material", "fragment_friction",
             field<&C::material, &MaterialConfig::fragment_friction>, non_negative, {"0.9", "0.9"},
             "Friction coefficient of a contact with a fragment on one or both sides (fragments "
             "are rougher and more angular than the spherical beads)."),
      number("material", "plate_friction", field<&C::material, &MaterialConfig::plate_friction>,
             non_negative, {"0.5", "0.5"},
             "Friction coefficient between a grain or fragment and a plate sphere."),
      number("material", "wall_friction", field<&C::material, &MaterialConfig::wall_friction>,
             non_negative, {"0.0", "0.0"},
             "Friction coefficient at the z side walls (0: frictionless, as in the paper)."),

      // [plates]
      quantity("plates", "sphere_diameter", field<&C::plates, &PlatesConfig::sphere_diameter>,
               Dimension::length, "um", positive, {"150 um", "150 um"},
               "Diameter of the plate spheres."),
      quantity("plates", "spacing", field<&C::plates, &PlatesConfig::spacing>, Dimension::length,
               "um", positive, {"150 um", "150 um"},
               "Nominal spacing of the square lattice of plate spheres. Along x it becomes "
               "length / round(length / spacing), commensurate with the period (11 mm / 73 in the "
               "paper); along z there are floor(width / spacing) rows this far apart, centred "
               "between the walls."),
      quantity("plates", "top_mass", field<&C::plates, &PlatesConfig::top_mass>, Dimension::mass,
               "kg", non_negative, {"0 kg", "0 kg"},
               "Mass of the top plate (the inertia of the newtonian servo); 0: the mass of its "
               "spheres at the grain density (1.87e-6 kg in the paper's box)."),

      // [loading]
      quantity("loading", "normal_stress", field<&C::loading, &LoadingConfig::normal_stress>,
               Dimension::stress, "MPa", positive, {"10 MPa", "10 MPa"},
               "Normal stress held on the top plate: a force of normal_stress x length x width "
               "(88 N in the paper)."),
      quantity("loading", "shear_velocity", field<&C::loading, &LoadingConfig::shear_velocity>,
               Dimension::velocity, "mm/s", non_negative, {"12 mm/s", "12 mm/s"},
               "Velocity of the bottom plate along x while shearing."),
      choice("loading", "servo", field<&C::loading, &LoadingConfig::servo>, servos,
             {"newtonian", "newtonian"},
             "How the top plate holds the normal stress: \"newtonian\", a rigid body of mass "
             "plates.top_mass under the constant force, free along y only; \"proportional\", its "
             "y velocity is servo_gain x (measured - target stress), at most "
             "servo_max_velocity."),
      number("loading", "servo_gain", field<&C::loading, &LoadingConfig::servo_gain>, positive,
             {"1e-8", "1e-8"},
             "Gain of the proportional servo in m/(s Pa): plate velocity per unit of stress "
             "error."),
      quantity("loading", "servo_max_velocity",
               field<&C::loading, &LoadingConfig::servo_max_velocity>, Dimension::velocity, "mm/s",
               positive, {"100 mm/s", "100 mm/s"}, "Largest speed of the proportional servo."),
      boolean("loading", "prepare", field<&C::loading, &LoadingConfig::prepare>, {"true", "true"},
              "Compact the sample to the normal stress and let it settle before shearing; false "
              "shears at once from the sample as given, the top plate under the servo from rest "
              "(for a packing already at the stress, such as bench/data/shear8k.csv)."),
      quantity("loading", "compaction_velocity",
               field<&C::loading, &LoadingConfig::compaction_velocity>, Dimension::velocity, "m/s",
               positive, {"5 m/s", "5 m/s"},
               "Speed of the top plate towards the layer while compacting, until the grains push "
               "back with the target stress."),
      quantity("loading", "compaction_youngs_modulus",
               field<&C::loading, &LoadingConfig::compaction_youngs_modulus>, Dimension::stress,
               "GPa", positive, {"65 GPa", "65 GPa"},
               "Young's modulus while compacting; a softer one with a larger compaction_time_step "
               "compacts faster. Shearing uses material.youngs_modulus."),
      number("loading", "compaction_friction",
             field<&C::loading, &LoadingConfig::compaction_friction>, non_negative, {"0.0", "0.0"},
             "Friction between grains while compacting and settling (plates and walls keep "
             "theirs); shearing uses material.grain_friction. 0 packs the layer densely, near "
             "random close packing, so that it dilates when shear starts, as dense gouge does; "
             "material.grain_friction gives a looser layer that compacts instead."),
      quantity("loading", "compaction_time_step",
               field<&C::loading, &LoadingConfig::compaction_time_step>, Dimension::time, "s",
               positive, {"1e-8 s", "1e-8 s"},
               "Time step while compacting; at most 0.2 of the Rayleigh time of the smallest "
               "grain with compaction_youngs_modulus."),
      integer("loading", "compaction_settle_steps",
              field<&C::loading, &LoadingConfig::compaction_settle_steps>, non_negative,
              {"20000", "20000"},
              "Steps the servo holds the target stress after compaction, before the bottom plate "
              "starts to move."),
      integer("loading", "compaction_max_steps",
              field<&C::loading, &LoadingConfig::compaction_max_steps>, at_least_one,
              {"2000000", "2000000"},
              "Compaction fails with an error if the target stress is not reached within this "
              "many steps."),

      // [integration]
      quantity("integration", "time_step", field<&C::integration, &IntegrationConfig::time_step>,
               Dimension::time, "s", positive, {"1e-8 s", "1e-8 s"},
               "Time step at the start of shearing; at most 0.2 of the Rayleigh time of the "
               "smallest grain."),
      quantity("integration", "time_step_min",
               field<&C::integration, &IntegrationConfig::time_step_min>, Dimension::time, "s",
               positive, {"0.5e-8 s", "0.5e-8 s"},
               "Smallest step the adaptive time step may take as fragments appear; with breakage "
               "on, at most 0.2 of the Rayleigh time of the smallest fragment (see "
               "breakage.min_diameter)."),
      quantity("integration", "time_step_max",
               field<&C::integration, &IntegrationConfig::time_step_max>, Dimension::time, "s",
               positive, {"1.5e-8 s", "1.5e-8 s"},
               "Largest step the adaptive time step may take; it also stays at most 0.2 of the "
               "Rayleigh time of the smallest particle present."),
      quantity("integration", "skin", field<&C::integration, &IntegrationConfig::skin>,
               Dimension::length, "um", positive, {"10 um", "10 um"},
               "Verlet skin: the neighbour list holds the pairs closer than the sum of their radii "
               "plus the skin, rebuilt when a particle has moved more than half of it."),

      // [breakage]
      boolean("breakage", "enabled", field<&C::breakage, &BreakageConfig::enabled>,
              {"false", "false"}, "Break grains, from breakage.start_time on."),
      [] {
        Key key = quantity(
            "breakage", "critical_strength",
            field<&C::breakage, &BreakageConfig::critical_strength>, Dimension::stress, "MPa",
            positive, {"40 MPa", "40 MPa"},
            "q_crit of the Weibull strength law P_s = exp(-(d/d0)^3 (q0/q_crit)^m): the strength "
            "that 37% of the grains of diameter d0 survive; inf: unbreakable. The paper sweeps "
            "it from 25 MPa to inf.");
        key.allow_infinity = true;
        return key;
      }(),
      number("breakage", "weibull_modulus", field<&C::breakage, &BreakageConfig::weibull_modulus>,
             positive, {"2.17", "2.17"},
             "Weibull modulus m of the strength law (larger: less scatter)."),
      quantity("breakage", "characteristic_diameter",
               field<&C::breakage, &BreakageConfig::characteristic_diameter>, Dimension::length,
               "um", positive, {"250 um", "250 um"},
               "Characteristic diameter d0 of the strength law; smaller grains are stronger."),
      integer("breakage", "check_every", field<&C::breakage, &BreakageConfig::check_every>,
              at_least_one, {"5000", "5000"},
              "Steps between two breakage passes (particle stress, strength check, "
              "replacement)."),
      quantity("breakage", "start_time", field<&C::breakage, &BreakageConfig::start_time>,
               Dimension::time, "s", non_negative, {"0.005 s", "0.15 s"},
               "Time after the start of shearing at which breakage switches on (the paper: once "
               "stick-slip has set in)."),
      quantity("breakage", "min_diameter", field<&C::breakage, &BreakageConfig::min_diameter>,
               Dimension::length, "um", positive, {"70 um", "70 um"},
               "Grains smaller than this do not break (comminution limit). It bounds the smallest "
               "fragment, min_diameter x 4^(-1/3), and so the time step: 70 um gives 44 um "
               "fragments, whose limit is 5.04e-9 s with the paper's material."),
      number("breakage", "relaxation_tolerance",
             field<&C::breakage, &BreakageConfig::relaxation_tolerance>, positive, {"1e-3", "1e-3"},
             "The overlap relaxation after a break has converged once the fragment-fragment and "
             "fragment-neighbour overlaps are below this fraction of the fragment radius (and no "
             "other overlap has grown); then, or when it stalls, an energy descent spreads what is "
             "left, and the break is kept only if the neighbourhood holds no more elastic energy "
             "than before."),
      integer("breakage", "relaxation_max_iterations",
              field<&C::breakage, &BreakageConfig::relaxation_max_iterations>, at_least_one,
              {"1000", "1000"},
              "Most iterations of the overlap relaxation after a break (the energy descent after "
              "it gets a third as many)."),

      // [analysis]
      boolean("analysis", "after_run", field<&C::analysis, &AnalysisConfig::after_run>,
              {"true", "true"}, "Analyse the run when it ends, as `gouge analyze RUN_DIR` does."),
      boolean("analysis", "plots", field<&C::analysis, &AnalysisConfig::plots>, {"false", "false"},
              "Draw the analysis plots into RUN_DIR/plots as well (Python with matplotlib)."),
      quantity("analysis", "window_start", field<&C::analysis, &AnalysisConfig::window_start>,
               Dimension::time, "s", non_negative, {"0.005 s", "0.2 s"},
               "Start of the analysis window, seconds of shearing (the paper: 0.2 s, after the "
               "first burst of breakage)."),
      quantity("analysis", "window_end", field<&C::analysis, &AnalysisConfig::window_end>,
               Dimension::time, "s", positive, {"0.02 s", "0.75 s"},
               "End of the analysis window, seconds of shearing; the run must reach it."),
      number("analysis", "threshold", field<&C::analysis, &AnalysisConfig::threshold>,
             unit_interval, {"0.01", "0.01"},
             "A slip is a friction drop larger than this (paper: 0.01)."),
      number("analysis", "major_threshold", field<&C::analysis, &AnalysisConfig::major_threshold>,
             unit_interval, {"0.06", "0.06"},
             "The second, larger threshold counted (paper Fig. 7b: 0.06)."),
      integer("analysis", "merge_steps", field<&C::analysis, &AnalysisConfig::merge_steps>,
              non_negative, {"50000", "50000"},
              "Slip drops closer than this many steps are one slip event, whose drop is the "
              "largest fall inside it (paper: 50 000)."),
      number("analysis", "reversal", field<&C::analysis, &AnalysisConfig::reversal>, non_negative,
             {"0", "0"},
             "Noise tolerance of the friction extrema: a rise of at most this inside a fall does "
             "not end the drop. 0: every falling stretch is a drop (the paper's definition)."),
      number("analysis", "microslip_min", field<&C::analysis, &AnalysisConfig::microslip_min>,
             unit_interval, {"0.002", "0.002"},
             "Smallest friction drop counted as a microslip (breakage-slip type 1)."),
      quantity("analysis", "type_onset_window",
               field<&C::analysis, &AnalysisConfig::type_onset_window>, Dimension::time, "s",
               non_negative, {"1e-4 s", "1e-4 s"},
               "A breakage within this of a slip's start triggers it (type 2), within this of a "
               "microslip's start triggers that (type 1)."),
      quantity("analysis", "type_after_window",
               field<&C::analysis, &AnalysisConfig::type_after_window>, Dimension::time, "s",
               non_negative, {"5e-4 s", "5e-4 s"},
               "A breakage later in a slip or up to this after its end follows it (type 3)."),
      quantity("analysis", "psd_fit_min", field<&C::analysis, &AnalysisConfig::psd_fit_min>,
               Dimension::length, "um", non_negative, {"0 um", "0 um"},
               "Lower end of the fractal-dimension fit; 0: the smallest diameter present."),
      quantity("analysis", "psd_fit_max", field<&C::analysis, &AnalysisConfig::psd_fit_max>,
               Dimension::length, "um", non_negative, {"0 um", "0 um"},
               "Upper end of the fractal-dimension fit; 0: sample.diameter_min (the fragment "
               "range)."),
  };
  return table;
}

std::string format_bound(double value) {
  return fmt::format("{}", value);
}

}  // namespace

bool Range::contains(double value) const {
  const bool above = lower_open ? value > lower : value >= lower;
  const bool below = upper_open ? value < upper : value <= upper;
  return above && below;
}

std::string Range::describe() const {
  const bool bounded_below = std::isfinite(lower), bounded_above = std::isfinite(upper);
  if (bounded_below && bounded_above) {
    return fmt::format("in {}{}, {}{}", lower_open ? "(" : "[", format_bound(lower),
                       format_bound(upper), upper_open ? ")" : "]");
  }
  if (bounded_below) return fmt::format("{} {}", lower_open ? ">" : ">=", format_bound(lower));
  if (bounded_above) return fmt::format("{} {}", upper_open ? "<" : "<=", format_bound(upper));
  return "any number";
}

std::span<const Section> sections() {
  return section_table;
}

std::span<const Key> schema() {
  return key_table();
}

const Key* find_key(std::string_view section, std::string_view name) {
  for (const Key& key : key_table())
    if (key.section == section && key.name == name) return &key;
  return nullptr;
}

const Key* find_key(std::string_view dotted_name) {
  const auto dot = dotted_name.find('.');
  if (dot == std::string_view::npos) return nullptr;
  return find_key(dotted_name.substr(0, dot), dotted_name.substr(dot + 1));
}

const Key& key(std::string_view dotted_name) {
  if (const Key* found = find_key(dotted_name)) return *found;
  throw std::logic_error("no configuration key " + std::string(dotted_name));
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

namespace {

// A suggestion is offered when it differs in at most a third of the characters (and at least 2).
bool close_enough(std::size_t distance, std::string_view typed) {
  return distance <= std::max<std::size_t>(2, typed.size() / 3);
}

}  // namespace

std::string nearest_key(std::string_view dotted_name) {
  const auto dot = dotted_name.find('.');
  const std::string_view bare =
      dot == std::string_view::npos ? dotted_name : dotted_name.substr(dot + 1);
  const Key* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const Key& key : key_table()) {
    // Compare the whole name, and the key alone (a known key in the wrong section is found too).
    const std::size_t distance =
        std::min(edit_distance(dotted_name, key.full_name()), edit_distance(bare, key.name));
    if (distance < best_distance) {
      best = &key;
      best_distance = distance;
    }
  }
  if (best == nullptr || !close_enough(best_distance, bare)) return {};
  return best->full_name();
}

std::string nearest_section(std::string_view section) {
  const Section* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const Section& candidate : section_table) {
    const std::size_t distance = edit_distance(section, candidate.name);
    if (distance < best_distance) {
      best = &candidate;
      best_distance = distance;
    }
  }
  if (best == nullptr || !close_enough(best_distance, section)) return {};
  return std::string(best->name);
}

}  // namespace gouge::config
