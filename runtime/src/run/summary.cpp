// The end-of-run summary (summary.hpp).

#include "run/summary.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/core.h>

#include "output/run_file.hpp"
#include "run/phase.hpp"

namespace gouge::run {

namespace {

double mean(const std::vector<double>& values, std::size_t begin, std::size_t end) {
  double sum = 0.0;
  for (std::size_t k = begin; k < end; ++k)
    sum += values[k];
  return end > begin ? sum / static_cast<double>(end - begin) : 0.0;
}

}  // namespace

ShearSummary summarise_shear(const std::vector<double>& phase, const std::vector<double>& friction,
                             const std::vector<double>& thickness,
                             const std::vector<double>& normal_stress) {
  std::vector<double> mu, h, stress;
  for (std::size_t k = 0; k < phase.size(); ++k) {
    if (phase[k] != static_cast<double>(static_cast<int>(Phase::shearing)) &&
        phase[k] != static_cast<double>(static_cast<int>(Phase::finished)))
      continue;
    mu.push_back(friction[k]);
    h.push_back(thickness[k]);
    stress.push_back(normal_stress[k]);
  }
  ShearSummary summary;
  summary.rows = mu.size();
  if (mu.empty()) return summary;
  const std::size_t half = mu.size() / 2,
                    last_tenth = mu.size() - std::max<std::size_t>(1, mu.size() / 10);
  summary.steady_friction = mean(mu, half, mu.size());
  double square = 0.0;
  for (std::size_t k = half; k < mu.size(); ++k)
    square += (mu[k] - summary.steady_friction) * (mu[k] - summary.steady_friction);
  summary.friction_deviation = std::sqrt(square / static_cast<double>(mu.size() - half));
  summary.start_thickness = h.front();
  summary.steady_thickness = mean(h, half, h.size());
  summary.peak_thickness = *std::max_element(h.begin(), h.end());
  summary.late_stress = mean(stress, last_tenth, stress.size());
  // Drops: from a running peak, a fall of more than the threshold that ends
  // when μ rises again.
  double peak = mu.front(), trough = mu.front();
  bool falling = false;
  for (std::size_t k = 1; k < mu.size(); ++k) {
    if (mu[k] < mu[k - 1]) {
      if (!falling) peak = mu[k - 1];
      falling = true;
      trough = mu[k];
    } else if (falling) {
      falling = false;
      if (peak - trough > drop_threshold) {
        ++summary.friction_drops;
        summary.largest_drop = std::max(summary.largest_drop, peak - trough);
      }
    }
  }
  if (falling && peak - trough > drop_threshold) {
    ++summary.friction_drops;
    summary.largest_drop = std::max(summary.largest_drop, peak - trough);
  }
  return summary;
}

void print_summary(std::FILE* log, const std::filesystem::path& directory,
                   const config::Config& config, const RunTimes& times) {
  const output::RunFile file = output::RunFile::open(directory, output::Access::read_only);
  const ShearSummary s =
      summarise_shear(file.read_series("phase"), file.read_series("friction"),
                      file.read_series("thickness"), file.read_series("normal_stress"));
  fmt::print(log, "\nsummary of {} ({} series rows while shearing)\n", directory.string(), s.rows);
  if (s.rows > 0) {
    fmt::print(log,
               "  steady friction    {:.3f} +- {:.3f} (mean and deviation over the second half of "
               "the shear)\n",
               s.steady_friction, s.friction_deviation);
    fmt::print(log,
               "  thickness          {:.4f} mm when shear began, {:.4f} mm steady, peak {:.4f} mm "
               "(dilation {:+.1f} um)\n",
               s.start_thickness * 1e3, s.steady_thickness * 1e3, s.peak_thickness * 1e3,
               (s.steady_thickness - s.start_thickness) * 1e6);
    fmt::print(log,
               "  normal stress      {:.4f} MPa over the last 10% (target {:.4f} MPa, {:+.2f}%)\n",
               s.late_stress * 1e-6, config.loading.normal_stress * 1e-6,
               100.0 * (s.late_stress / config.loading.normal_stress - 1.0));
    fmt::print(log, "  stick-slip         {} friction drops larger than {}, the largest {:.3f}\n",
               s.friction_drops, drop_threshold, s.largest_drop);
  }
  const std::vector<double> broken = file.read_series("broken");
  if (config.breakage.enabled && !broken.empty()) {
    const std::vector<double> time_step = file.read_series("time_step");
    fmt::print(
        log,
        "  breakage           {:.0f} grains broken ({} events), time step {:.3g} -> {:.3g} s, "
        "passes took {:.1f}% of the stepping\n",
        broken.back(), file.breakage_events(), time_step.front(), time_step.back(),
        times.kernel_seconds > 0.0 ? 100.0 * times.breakage_seconds / times.kernel_seconds : 0.0);
  }
  if (times.steps > 0 && times.grains > 0) {
    const PhaseTimes& t = times.phases;
    const double per = 1e9 / (static_cast<double>(times.steps) * static_cast<double>(times.grains));
    fmt::print(
        log,
        "  speed              {} steps in {:.1f} s: {:.1f} ns per grain-step in the kernel "
        "(integrate {:.1f}, neighbour {:.1f}, force {:.1f}, gather {:.1f}), output +{:.1f}%\n",
        times.steps, times.kernel_seconds + times.output_seconds, times.kernel_seconds * per,
        t.integrate * per, t.neighbour * per, t.force * per, t.gather * per,
        100.0 * times.output_seconds / times.kernel_seconds);
  }
  fmt::print(log, "  files              {} (series, snapshots), {} (open in ParaView), {}\n",
             file.hdf5_path().string(), file.xdmf_path().string(),
             (directory / "checkpoint.h5").string());
}

}  // namespace gouge::run
