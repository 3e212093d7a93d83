#include "gouge/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include "gather_ahead.hpp"
#include "gouge/coefficients.hpp"
#include "half_kick.hpp"
#include "kinematics.hpp"
#include "neighbour.hpp"
#include "pair_pass.hpp"
#include "thread_arena.hpp"
#include "wall_pass.hpp"

namespace gouge {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void require_positive(double value, const char* key, const char* unit) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(key) + " = " + std::to_string(value) + " " + unit +
                                " is out of range; allowed: a finite value > 0");
  }
}

// Calls gather(from, to) on the runs of [begin, end) between the indices
// late[first … last) (ascending, inside the range), which are left out.
template <class Gather>
void gather_all_but(std::size_t begin, std::size_t end, const std::vector<std::uint32_t>& late,
                    std::size_t first, std::size_t last, Gather&& gather) {
  for (std::size_t m = first; m < last; ++m) {
    gather(begin, std::size_t{late[m]});
    begin = std::size_t{late[m]} + 1;
  }
  gather(begin, end);
}

// Calls gather(from, to) for each run of consecutive indices in
// indices[first, last) (sorted), so that whole groups of eight go through the
// SIMD gather.
template <class Gather>
void for_each_run(const std::vector<std::uint32_t>& indices, std::size_t first, std::size_t last,
                  Gather&& gather) {
  for (std::size_t e = first; e < last;) {
    std::size_t end = e + 1;
    while (end < last && indices[end] == indices[end - 1] + 1)
      ++end;
    gather(std::size_t{indices[e]}, std::size_t{indices[end - 1]} + 1);
    e = end;
  }
}

}  // namespace

Simulation::Simulation(const SimulationSettings& settings, MaterialTable materials)
    : settings_(settings),
      materials_(std::move(materials)),
      rebuild_scratch_(std::make_unique<detail::RebuildScratch>()),
      material_table_(std::make_unique<detail::MaterialPairTable>()) {
  require_positive(settings_.time_step, "time_step", "s");
  if (!(settings_.skin >= 0.0) || !std::isfinite(settings_.skin)) {
    throw std::invalid_argument("skin = " + std::to_string(settings_.skin) +
                                " m is out of range; allowed: >= 0");
  }
  if (settings_.box.periodic_x) require_positive(settings_.box.length_x, "box.length_x", "m");
  if (materials_.size() == 0)
    throw std::invalid_argument("the material table is empty; add at least one material");
  const int count = materials_.size();
  for (int a = 0; a < count; ++a)
    for (int b = 0; b < count; ++b)
      pair_constants_.push_back(materials_.pair(a, b));
  wall_energy_fields_ = {particles_.add_field("wall_dissipated_normal"),
                         particles_.add_field("wall_dissipated_tangential"),
                         particles_.add_field("wall_contact_work"),
                         particles_.add_field("wall_work")};
  set_threads(settings_.threads);
  set_force_kernel(settings_.force_kernel);
}

Simulation::~Simulation() = default;

void Simulation::require_current_store(const char* reader) const {
  if (!store_current_) {
    throw std::logic_error(std::string("Simulation::") + reader +
                           ": the particle store is not current after a step that skipped "
                           "its results (PairResults::skip); step with PairResults::keep first");
  }
}

void Simulation::set_threads(int threads) {
  require_current_store("set_threads()");
  if (threads < 0)
    throw std::invalid_argument("threads = " + std::to_string(threads) +
                                " is out of range; allowed: >= 0");
  threads_ = threads == 0 ? tbb::info::default_concurrency() : threads;
  grains_ahead_ = false;  // their largest moves are kept per slice
  thread_shares_.clear();
  slice_blocks_.clear();  // an equal cut, measured from the start
  arena_ = std::make_unique<ThreadArena>(threads_);
  assign_slices();
}

void Simulation::set_force_kernel(ForceKernel kernel) {
  const ForceKernel resolved = kernel == ForceKernel::automatic ? best_force_kernel() : kernel;
  if (!force_kernel_available(resolved)) {
    throw std::invalid_argument("force kernel '" + force_kernel_name(resolved) +
                                "' does not run on this processor; best is '" +
                                force_kernel_name(best_force_kernel()) + "'");
  }
  kernel_ = resolved;
}

void Simulation::set_time_step(double time_step) {
  require_current_store("set_time_step()");
  require_positive(time_step, "time_step", "s");
  settings_.time_step = time_step;
  grains_ahead_ = false;  // done ahead with the old one
}

std::int64_t Simulation::add_particle(const ParticleSpec& spec) {
  require_current_store("add_particle()");
  if (spec.material < 0 || spec.material >= materials_.size()) {
    throw std::invalid_argument("particle material = " + std::to_string(spec.material) +
                                " is not a material index (have " +
                                std::to_string(materials_.size()) + ")");
  }
  if (spec.group >= static_cast<int>(groups_.size())) {
    throw std::invalid_argument("particle group = " + std::to_string(spec.group) +
                                " is not a rigid group (have " + std::to_string(groups_.size()) +
                                "); add the group first");
  }
  if (particles_.size() >= detail::largest_particle_count) {
    throw std::invalid_argument(
        "a simulation holds at most " + std::to_string(detail::largest_particle_count) +
        " particles (the force pass finds their 96-byte records by 32-bit offsets)");
  }
  particles_.append(spec, materials_.material(spec.material).density);
  invalidate();
  return particles_.id.back();
}

void Simulation::remove_particles(const std::vector<std::int64_t>& ids) {
  require_current_store("remove_particles()");
  // One pass over the particles, however many are removed (a breakage pass
  // removes many parents at once).
  std::vector<bool> remove(particles_.size(), false);
  std::vector<std::int64_t> wanted(ids.begin(), ids.end());
  std::sort(wanted.begin(), wanted.end());
  std::size_t found = 0;
  for (std::size_t q = 0; q < particles_.size(); ++q) {
    if (std::binary_search(wanted.begin(), wanted.end(), particles_.id[q])) {
      remove[q] = true;
      ++found;
    }
  }
  if (found !=
      static_cast<std::size_t>(std::unique(wanted.begin(), wanted.end()) - wanted.begin())) {
    for (std::int64_t identifier : wanted) {
      if (index_of(identifier) < 0) {
        throw std::invalid_argument("particle id = " + std::to_string(identifier) +
                                    " does not exist");
      }
    }
  }
  // Keep the pair list readable for the history transfer at the next rebuild
  // (which works by id): renumber its particles, drop the removed ones' springs.
  std::vector<std::int64_t> renumbered(remove.size(), -1);
  std::int64_t next = 0;
  for (std::size_t p = 0; p < remove.size(); ++p)
    if (!remove[p]) renumbered[p] = next++;
  for (std::size_t k = 0; k < pairs_.count; ++k) {
    const std::int64_t i = renumbered[static_cast<std::size_t>(pairs_.first[k])];
    const std::int64_t j = renumbered[static_cast<std::size_t>(pairs_.second[k])];
    if (i < 0 || j < 0) {
      // The pair goes with its particle; what it dissipated stays in the budget.
      energy_totals_ += {pairs_.dissipated_normal[k], pairs_.dissipated_tangential[k],
                         pairs_.contact_work[k], 0.0};
      pairs_.dissipated_normal[k] = pairs_.dissipated_tangential[k] = pairs_.contact_work[k] = 0.0;
      pairs_.spring_x[k] = pairs_.spring_y[k] = pairs_.spring_z[k] = 0.0;
      // Nothing left to remember either: the next rebuild's save_history keeps
      // no entry for it (whose particles, renumbered to 0, may be gone).
      pairs_.last_force_x[k] = pairs_.last_force_y[k] = pairs_.last_force_z[k] = 0.0;
      pairs_.first[k] = pairs_.second[k] = 0;
      pairs_.shift_x[k] = padding_shift;  // inert, like padding, until the rebuild drops it
    } else {
      pairs_.first[k] = static_cast<std::int32_t>(i);
      pairs_.second[k] = static_cast<std::int32_t>(j);
    }
  }
  for (std::size_t q = 0; q < remove.size(); ++q) {
    if (!remove[q]) continue;
    energy_totals_ +=
        {particles_.field(wall_energy_fields_[0])[q], particles_.field(wall_energy_fields_[1])[q],
         particles_.field(wall_energy_fields_[2])[q], particles_.field(wall_energy_fields_[3])[q]};
  }
  particles_.remove_if(remove);
  invalidate();
}

int Simulation::add_wall(const PlanarWall& wall) {
  require_current_store("add_wall()");  // before anything is added
  const double length = wall.normal.norm();
  if (!(length > 0.0) || !wall.normal.allFinite())
    throw std::invalid_argument("wall '" + wall.name + "' normal must be a finite non-zero vector");
  if (wall.material < 0 || wall.material >= materials_.size()) {
    throw std::invalid_argument("wall '" + wall.name + "' material = " +
                                std::to_string(wall.material) + " is not a material index");
  }
  if (walls_.size() >= max_walls)
    throw std::invalid_argument("a simulation has at most " + std::to_string(max_walls) + " walls");
  PlanarWall unit = wall;
  unit.normal /= length;
  walls_.push_back(unit);
  const std::string prefix = "wall_spring_" + std::to_string(walls_.size() - 1) + "_";
  wall_springs_.push_back({particles_.add_field(prefix + "x"), particles_.add_field(prefix + "y"),
                           particles_.add_field(prefix + "z")});
  const std::string force = "wall_force_" + std::to_string(walls_.size() - 1) + "_";
  wall_last_forces_.push_back({particles_.add_field(force + "x"), particles_.add_field(force + "y"),
                               particles_.add_field(force + "z")});
  invalidate();
  return static_cast<int>(walls_.size()) - 1;
}

std::array<int, 3> Simulation::wall_spring_fields(int wall) const {
  return wall_springs_.at(static_cast<std::size_t>(wall));
}

int Simulation::add_group(const RigidGroup& group) {
  if (group.motion == RigidGroup::Motion::force_driven)
    require_positive(group.mass, "rigid group mass", "kg");
  groups_.push_back(group);
  return static_cast<int>(groups_.size()) - 1;
}

std::int64_t Simulation::index_of(std::int64_t identifier) const {
  const auto found = std::find(particles_.id.begin(), particles_.id.end(), identifier);
  return found == particles_.id.end() ? -1 : found - particles_.id.begin();
}

void Simulation::invalidate() {
  require_current_store("invalidate()");
  pair_results_current_ = false;
  rebuild_due_ = true;
  forces_due_ = true;
  kinematics_current_ = false;
  grains_ahead_ = false;
}

void Simulation::rebuild() {
  const auto start = std::chrono::steady_clock::now();
  if (kinematics_current_) {
    // Between the two half-kicks: the free grains' half-step velocities are
    // in the records only (kinematics.hpp), and their positions too when the
    // last gather did their first half ahead; the store is about to be
    // reordered and the records packed again from it.
    for (std::size_t q = 0; q < std::min(free_count_, kinematics_.size()); ++q) {
      const detail::Kinematics& record = kinematics_[q];
      detail::store_velocities(particles_, q, detail::record_velocities(record));
      particles_.position_x[q] = record.position_x;
      particles_.position_y[q] = record.position_y;
      particles_.position_z[q] = record.position_z;
    }
  }
  grains_ahead_ = false;  // particles are reordered
  run_in_arena([&] {
    detail::require_unique_ids(particles_);
    detail::SavedHistory& history = rebuild_scratch_->history;
    detail::save_history(pairs_, particles_, history);
    detail::wrap_positions(particles_, settings_.box);
    double largest_radius = 0.0;
    for (double r : particles_.radius)
      largest_radius = std::max(largest_radius, r);
    const detail::CellGrid grid =
        detail::make_grid(particles_, settings_.box, 2.0 * largest_radius + settings_.skin);
    particles_.permute(detail::spatial_order(particles_, grid));
    free_count_ = static_cast<std::size_t>(std::count_if(
        particles_.group.begin(), particles_.group.end(), [](std::int32_t g) { return g < 0; }));
    detail::build_half_list(particles_, settings_.box, grid, settings_.skin, pairs_,
                            rebuild_scratch_->search);
    // Gather entries (2k + role) are 32-bit (the pass's 32-bit byte offsets
    // are checked in add_particle and assign_slices).
    constexpr std::size_t largest_pair_count = (std::size_t{1} << 31) - pair_padding - 1;
    if (pairs_.count > largest_pair_count)
      throw std::runtime_error("the neighbour list holds " + std::to_string(pairs_.count) +
                               " pairs; at most " + std::to_string(largest_pair_count) +
                               " are allowed");
    detail::order_pairs_in_blocks(particles_, block_grain_bounds(), pairs_,
                                  rebuild_scratch_->pair_order);
    energy_totals_ += detail::restore_history(history, pairs_, particles_);
    refresh_coefficients();
  });
  // The wall candidates (assign_slices) are found from the built positions and walls.
  built_x_ = particles_.position_x;
  built_y_ = particles_.position_y;
  built_z_ = particles_.position_z;
  built_walls_ = walls_;
  assign_slices();
  rebuild_due_ = false;
  kinematics_current_ = false;    // particles were reordered
  pair_results_current_ = false;  // and the pair list is new
  ++times_.rebuilds;
  times_.neighbour += seconds_since(start);
}

void Simulation::refresh_coefficients() {
  const int materials = materials_.size();
  const auto& p = particles_;
  // The table of what depends on the materials alone: the same function as
  // each pair's coefficients, so the same bits.
  detail::MaterialPairTable& table = *material_table_;
  table.usable = pair_constants_.size() <= detail::MaterialPairTable::capacity;
  if (table.usable) {
    for (std::size_t m = 0; m < pair_constants_.size(); ++m) {
      const ContactCoefficients<double> c =
          pair_coefficients(pair_constants_[m], 1.0, 1.0, 1.0, 1.0);
      table.tangential_stiffness_ratio[m] = c.tangential_stiffness_ratio;
      table.tangential_damping_ratio[m] = c.tangential_damping_ratio;
      table.friction[m] = c.friction;
    }
  }
  const auto refresh_pairs = [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t k = range.begin(); k < range.end(); ++k) {
      const auto i = static_cast<std::size_t>(pairs_.first[k]),
                 j = static_cast<std::size_t>(pairs_.second[k]);
      const auto material_pair =
          static_cast<std::size_t>(p.material[i] * materials + p.material[j]);
      const ContactCoefficients<double> c =
          pair_coefficients(pair_constants_[material_pair], p.radius[i], p.radius[j],
                            p.inverse_mass[i], p.inverse_mass[j]);
      if (table.usable) pairs_.material_pair[k] = static_cast<std::uint8_t>(material_pair);
      pairs_.radius_sum[k] = p.radius[i] + p.radius[j];
      pairs_.stiffness[k] = c.stiffness;
      pairs_.damping[k] = c.damping;
      pairs_.tangential_stiffness_ratio[k] = c.tangential_stiffness_ratio;
      pairs_.tangential_damping_ratio[k] = c.tangential_damping_ratio;
      pairs_.friction[k] = c.friction;
    }
  };
  // Each pair on its own, so shared out among the simulation's threads (a
  // rebuild calls this inside the arena already, a restore does not).
  run_in_arena([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs_.count, 4096), refresh_pairs);
  });
  wall_coefficients_.assign(walls_.size(), {});
  wall_frictional_.assign(walls_.size(), false);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    auto& coefficients = wall_coefficients_[w];
    coefficients.resize(free_count_);
    for (std::size_t q = 0; q < free_count_; ++q) {
      coefficients[q] = pair_coefficients(
          pair_constants_[static_cast<std::size_t>(p.material[q] * materials + walls_[w].material)],
          p.radius[q], std::numeric_limits<double>::infinity(), p.inverse_mass[q], 0.0);
      wall_frictional_[w] = wall_frictional_[w] || coefficients[q].friction > 0.0;
    }
  }
}

void Simulation::step(PairResults results) {
  if (forces_due_) compute_forces();
  integrate_first_half();
  if (rebuild_due_ || walls_moved()) rebuild();
  forces_and_gather(true, results);
  update_groups_after_forces(true);
  time_ += settings_.time_step;
  ++step_count_;
}

void Simulation::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s)
    step(s + 1 == steps ? PairResults::keep : PairResults::skip);
}

void Simulation::compute_forces() {
  require_current_store("compute_forces()");
  if (rebuild_due_ || walls_moved()) rebuild();
  forces_and_gather(false, PairResults::keep);
  update_groups_after_forces(false);
  forces_due_ = false;
  if (settings_.track_energy && !budget_started_) {
    // The budget counts from here: what the contacts hold now is the start.
    initial_elastic_energy_ = elastic_energy();
    budget_started_ = true;
  }
}

void Simulation::forces_and_gather(bool advance, PairResults results) {
  const auto start = std::chrono::steady_clock::now();
  if (!kinematics_current_) run_in_arena([&] { pack_kinematics(); });
  const detail::PairPassArguments args{&pairs_,
                                       material_table_.get(),
                                       kinematics_.data(),
                                       kinematics_.size(),
                                       advance ? settings_.time_step : 0.0,
                                       advance,
                                       settings_.track_energy,
                                       settings_.time_step,
                                       results == PairResults::keep};
  const detail::PairPassFunction pass = detail::pair_pass_function(kernel_);
  ParticleSum* sums = pairs_.sums.data();
  ParticleStore& p = particles_;
  std::array<detail::WallPassWall, max_walls> walls{};
  const std::size_t wall_count = walls_.size();
  for (std::size_t w = 0; w < wall_count; ++w) {
    const PlanarWall& wall = walls_[w];
    const auto& springs = wall_springs_[w];
    const auto& last = wall_last_forces_[w];
    walls[w] = detail::WallPassWall{wall.normal.x(),
                                    wall.normal.y(),
                                    wall.normal.z(),
                                    wall.offset,
                                    wall.velocity.x(),
                                    wall.velocity.y(),
                                    wall.velocity.z(),
                                    wall_frictional_[w],
                                    &wall_candidates_[w],
                                    p.field(springs[0]).data(),
                                    p.field(springs[1]).data(),
                                    p.field(springs[2]).data(),
                                    p.field(last[0]).data(),
                                    p.field(last[1]).data(),
                                    p.field(last[2]).data()};
  }
  const detail::WallPassFunction wall_pass = detail::wall_pass_function(kernel_);
  // A run of free grains: their forces, and when the step finishes, its end and
  // the next step's first half (gather_ahead.hpp), raising `largest` to their moves.
  // A step that skips its results leaves the store's motion unwritten (PairResults).
  const bool store_motion = !advance || results == PairResults::keep;
  const detail::GatherArguments gather_args = gather_arguments(store_motion);
  const detail::GatherAheadFunction gather_ahead = detail::gather_ahead_function(kernel_);
  const auto gather_grains = [&](std::size_t from, std::size_t to, double& largest) {
    if (advance)
      largest = gather_ahead(gather_args, from, to, largest);
    else
      gather_forces(from, to);
  };
  // A block's sums are zeroed just before its pairs. Zeroing them in the gather
  // instead, where they are in cache, was 2% faster on shear8k and at 4 tiles
  // but much slower at 16 (split probe, one thread, ns per grain-step: 33.9 ->
  // 46.6; 36.2 with the sums also prefetched ahead of i): this sweep is what
  // brings the block's sums back into cache before the pass, which waits on them.
  // The sweep itself costs 0.53, 0.64 and 1.26 ns per grain-step at 1, 4 and
  // 16 tiles (one thread, 2026-12-18); doing without it would need each
  // pair's first add to a slot to start from zero, and a third of the
  // batches the pass skips hold such a first add.
  const auto zero = [&](std::size_t begin, std::size_t end) {
    std::fill(sums + begin, sums + end, ParticleSum{});
  };
  // A run of late particles (late_gather.hpp).
  const auto gather_late = [&](const detail::LateRun& run, double& largest) {
    if (run.members)
      for_each_run(late_members_, run.first, run.last,
                   [&](std::size_t from, std::size_t to) { gather_forces(from, to); });
    else
      for_each_run(late_grains_, run.first, run.last,
                   [&](std::size_t from, std::size_t to) { gather_grains(from, to, largest); });
  };
  detail::LateGather& late = arena_->late;
  const std::uint64_t pass_number = late.start_pass();
  const std::size_t slice_count = slices_.size();
  late_largest_ = 0.0;
  // Each block: its pairs, each wall's force on its grains, then, while their
  // sums are still in cache, the gather of its grains but the late ones
  // (those another thread's block, or a later one, adds to), which follow
  // once their writers are done.
  for_each_slice([&](std::size_t index) {
    const auto slice_start = std::chrono::steady_clock::now();
    const Slice& slice = slices_[index];
    double gather_seconds = 0.0;
    double largest_move = 0.0;  // m², of its grains' next positions
    for (std::size_t b = slice.block_begin; b < slice.block_end; ++b) {
      const Slice& block = blocks_[b];
      zero(block.free_begin, block.free_end);
      zero(block.member_begin, block.member_end);
      zero(block.cross_begin, block.cross_end);
      detail::EnergyFlow flow = pass(args, block.pair_begin, block.pair_end);
      for (std::size_t w = 0; w < wall_count; ++w) {
        const WallCandidates& candidates = wall_candidates_[w];
        flow += wall_pass(args, walls[w], candidates.block_begin[b], candidates.block_begin[b + 1],
                          candidates.block_real_end[b]);
      }
      block_energy_[b] = flow;
      late.block_done(b, pass_number);
      // The block's grains but its late ones.
      const auto gather_start = std::chrono::steady_clock::now();
      gather_all_but(
          block.free_begin, block.free_end, late_grains_, late_begin_[b], late_begin_[b + 1],
          [&](std::size_t from, std::size_t to) { gather_grains(from, to, largest_move); });
      gather_seconds += seconds_since(gather_start);
    }
    // The slice's members but its late ones, now that all its blocks are done
    // (shear8k, medians of 8 at two threads: 26.1 -> 25.8 ns per grain-step,
    // against the members all gathered after the pass, on one thread).
    const auto gather_start = std::chrono::steady_clock::now();
    gather_all_but(slice.member_begin, slice.member_end, late_members_, late_member_begin_[index],
                   late_member_begin_[index + 1],
                   [&](std::size_t from, std::size_t to) { gather_forces(from, to); });
    // Its late particles whose writers are done, then, if it is the last
    // slice to leave, everybody's left over (late_gather.hpp; on shear8k at
    // two threads, 2026-12-18, 260 grains and 46 plate spheres near the other
    // thread's blocks). All of them gathered by one thread after the join
    // instead, the other thread waited, and its records came from this one's
    // cache the next step (split probe, two threads, per-step medians of 8
    // runs alternating: 14.64 -> 14.26 ns per grain-step).
    for (std::size_t r = late.run_begin[index]; r < late.run_begin[index + 1]; ++r) {
      if (!late.ready(late.runs[r], pass_number)) continue;
      late.take(r, pass_number);
      gather_late(late.runs[r], largest_move);
    }
    // Others' leftovers count as gathering but not towards the thread
    // balance, which would otherwise take this slice for a slow one.
    const auto leftover_start = std::chrono::steady_clock::now();
    if (late.leave_is_last(slice_count)) {
      for (std::size_t r = 0; r < late.runs.size(); ++r)
        if (!late.taken(r, pass_number)) gather_late(late.runs[r], late_largest_);
    }
    slice_gather_seconds_[index] = gather_seconds + seconds_since(gather_start);
    slice_largest_[index] = largest_move;
    slice_seconds_[index] += std::chrono::duration<double>(leftover_start - slice_start).count();
  });
  // The energy budget's running totals take the step's flows block by block,
  // in block order, whoever computed them (EnergyFlow, gouge/energy_flow.hpp).
  if (advance && settings_.track_energy) {
    for (const detail::EnergyFlow& flow : block_energy_)
      energy_totals_ += flow;
  }
  kinematics_current_ = false;  // the gather changed velocities
  grains_ahead_ = advance;      // and, after a step, did the grains' next first half
  pair_results_current_ = results == PairResults::keep;
  store_current_ = store_motion;
  // The phase split: the slowest slice's gathering inside the pass counts as gather.
  double gather_in_pass = 0.0;
  for (double seconds : slice_gather_seconds_)
    gather_in_pass = std::max(gather_in_pass, seconds);
  times_.force += seconds_since(start) - gather_in_pass;
  times_.gather += gather_in_pass;
  if (advance) balance_slices();
}

void Simulation::pack_kinematics() {
  const ParticleStore& p = particles_;
  kinematics_.resize(p.size());
  detail::Kinematics* records = kinematics_.data();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p.size(), 2048),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t q = range.begin(); q < range.end(); ++q) {
                        records[q] =
                            detail::Kinematics{p.position_x[q],         p.position_y[q],
                                               p.position_z[q],         p.radius[q],
                                               p.velocity_x[q],         p.velocity_y[q],
                                               p.velocity_z[q],         p.inverse_mass[q],
                                               p.angular_velocity_x[q], p.angular_velocity_y[q],
                                               p.angular_velocity_z[q], p.inverse_inertia[q]};
                      }
                    });
}

void Simulation::update_groups_after_forces(bool finish_step) {
  std::vector<Eigen::Vector3d>& previous = previous_group_forces_;
  previous.resize(groups_.size());
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    previous[g] = groups_[g].contact_force;
    groups_[g].contact_force.setZero();
  }
  for (std::size_t p = free_count_; p < particles_.size(); ++p) {
    RigidGroup& group = groups_[static_cast<std::size_t>(particles_.group[p])];
    group.contact_force +=
        Eigen::Vector3d(particles_.force_x[p], particles_.force_y[p], particles_.force_z[p]);
  }
  if (!finish_step) return;
  const double dt = settings_.time_step;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    RigidGroup& group = groups_[g];
    // Work on the grains over the step: the grains push the group with
    // contact_force, so the group does −F·v; the trapezoid in F and the drift
    // velocity v(t + dt/2) match velocity Verlet's own energy increments.
    group.work -= 0.5 * (previous[g] + group.contact_force).dot(group.velocity) * dt;
    if (group.motion != RigidGroup::Motion::force_driven) continue;
    const Eigen::Vector3d acceleration = (group.contact_force + group.external_force) / group.mass;
    for (int axis = 0; axis < 3; ++axis)
      if (group.free_axes[static_cast<std::size_t>(axis)])
        group.velocity[axis] += 0.5 * dt * acceleration[axis];
  }
}

}  // namespace gouge
