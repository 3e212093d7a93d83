#pragma once
// The kernel's one entry point: a DEM system that steps itself.
//
// A step is velocity Verlet for translation and rotation:
//   1. integrate:  v += ½ dt F/m, ω += ½ dt τ/I, x += dt v; rigid groups likewise
//   2. neighbours: rebuilt when any particle, or any wall along its normal, moved more
//                  than skin/2 since the last build
//   3. force:      per-pair Hertz–Mindlin over the half list (scalar or SIMD, threaded);
//                  each pair adds +F to i's sum and −F to j's (cross slots between blocks)
//                  then each planar wall's law on the grains that may touch it, added to
//                  their own sums
//   4. gather:     per particle, its sum plus its cross slots in fixed order,
//                  then v += ½ dt F/m, ω += ½ dt τ/I
// Results are bitwise identical for any thread count: every parallel loop
// writes disjoint outputs and every sum runs in a fixed order.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "gouge/boundaries.hpp"
#include "gouge/contact_law.hpp"
#include "gouge/energy_flow.hpp"
#include "gouge/material.hpp"
#include "gouge/pairs.hpp"
#include "gouge/particles.hpp"
#include "gouge/simd.hpp"
#include "gouge/state.hpp"

namespace gouge {

namespace detail {
struct Kinematics;         // kernel/src/kinematics.hpp
struct RebuildScratch;     // kernel/src/neighbour.hpp
struct GatherArguments;    // kernel/src/gather_ahead.hpp
struct MaterialPairTable;  // kernel/src/pair_pass.hpp
}  // namespace detail

// Planar walls a simulation may have (a small fixed number keeps the per-step
// gather free of allocation).
inline constexpr std::size_t max_walls = 16;

struct SimulationSettings {
  double time_step = 1e-8;  // s
  double skin = 10e-6;      // m, Verlet skin
  Box box;
  int threads = 0;  // 0: every core TBB sees
  ForceKernel force_kernel = ForceKernel::automatic;
  // Accumulate the energy budget (dissipation by damping and friction, work
  // of the boundaries; energy_budget()). Each pair and wall contact keeps its
  // last force, and the pass computes batches apart until it is zero: about
  // 4 ns per grain-step on shear8k. Off by default; every gouge run has it on.
  bool track_energy = false;
};

// Where the energy has gone since the start, J (Simulation::energy_budget).
// With energy tracked, kinetic + elastic + the three dissipations − boundary_work
// stays equal to its initial value up to the integration error.
struct EnergyBudget {
  double kinetic = 0.0;             // translational + rotational, free grains
  double elastic = 0.0;             // stored in pair and wall contacts
  double normal_damping = 0.0;      // dissipated by normal damping
  double tangential_damping = 0.0;  // dissipated by tangential damping
  double friction = 0.0;            // dissipated by frictional sliding
  double boundary_work = 0.0;       // done on the grains by rigid groups and moving walls
};

// Wall-clock seconds spent in each phase since construction (or reset).
struct PhaseTimes {
  double integrate = 0.0, neighbour = 0.0, force = 0.0, gather = 0.0;
  std::int64_t rebuilds = 0;
  double total() const { return integrate + neighbour + force + gather; }
  PhaseTimes& operator+=(const PhaseTimes& other) {
    integrate += other.integrate;
    neighbour += other.neighbour;
    force += other.force;
    gather += other.gather;
    rebuilds += other.rebuilds;
    return *this;
  }
  // The time spent between two readings of one simulation's phase_times().
  friend PhaseTimes operator-(const PhaseTimes& later, const PhaseTimes& earlier) {
    return {later.integrate - earlier.integrate, later.neighbour - earlier.neighbour,
            later.force - earlier.force, later.gather - earlier.gather,
            later.rebuilds - earlier.rebuilds};
  }
};

// One planar wall's contact with a free grain (δ > 0), from Simulation::wall_contacts:
// what a grain's stress and potential energy need of the walls.
struct WallContact {
  std::size_t particle = 0;                                 // index, valid until the next rebuild
  int wall = 0;                                             // index into walls()
  double overlap = 0.0;                                     // δ = r − (n·x − offset), m
  Eigen::Vector3d force = Eigen::Vector3d::Zero();          // N, the wall's force on the grain
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  // m, x − (r − δ/2) n, overlap centre
  double elastic_energy = 0.0;  // J, U = 2/5 k_n δ² + ½ k_t |ξ|², as elastic_energy() counts it
};

class Simulation {
 public:
  Simulation(const SimulationSettings& settings, MaterialTable materials);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Set-up. Adding or removing particles triggers a neighbour rebuild.
  std::int64_t add_particle(const ParticleSpec& spec);  // returns its id
  void remove_particles(const std::vector<std::int64_t>& ids);
  int add_wall(const PlanarWall& wall);
  int add_group(const RigidGroup& group);

  // Advances one step, or n steps. Each pair's own result (pairs().results:
  // force, torque, overlap) is what observers read; writing it costs about a
  // sixth of a step, so a step may skip it (PairResults::skip) when nobody
  // reads the results before the next step. run(n) skips it on all but its
  // last step; compute_forces() always writes it.
  //
  // A step that skips its results also leaves the particle store's motion
  // unwritten: the free grains' positions, velocities, spins, forces and
  // torques, which the trajectory does not read (the pass and the gather work
  // from their own records). They are current again after the next step that
  // keeps its results; until then whatever reads or edits the store (particles(),
  // the observables, save_state(), set-up, compute_forces()) throws
  // std::logic_error. Writing them every step cost shear8k 4% of a step at one
  // thread, 10% at two and 11% at 128k grains (rounds alternating in one process).
  enum class PairResults { keep, skip };
  void step(PairResults results = PairResults::keep);
  void run(std::int64_t steps);
  // Recomputes forces and torques at the current state without advancing
  // contact history (as a run's first step needs; called by step() when due).
  void compute_forces();
  // Whether pairs().results hold the last force pass's contacts (false after
  // a step that skipped them, or once the particles changed).
  bool pair_results_current() const { return pair_results_current_; }
  // Whether the particle store holds the last step's motion (false after a
  // step that skipped its results).
  bool store_current() const { return store_current_; }
  // The last force pass's result of each pair (pairs().count of them), for
  // readers of single contacts; throws std::logic_error naming `reader` when
  // they are not current.
  std::span<const PairResult> pair_results(const char* reader) const;
  // Marks the particle arrays as changed from outside (positions edited, …):
  // forces are recomputed and neighbours rebuilt before the next step.
  void invalidate();

  // The complete state, for checkpoints (gouge/state.hpp). restore_state()
  // takes a state saved by a Simulation built with the same settings and
  // materials; the continuation is then bitwise identical.
  KernelState save_state() const;
  void restore_state(const KernelState& state);

  // State. The writable store is taken as edited: the next step integrates from
  // it rather than from what the last step's gather did ahead (grains_ahead_).
  ParticleStore& particles() {
    require_current_store("particles()");
    grains_ahead_ = false;
    return particles_;
  }
  const ParticleStore& particles() const {
    require_current_store("particles()");
    return particles_;
  }
  const PairList& pairs() const { return pairs_; }
  std::vector<PlanarWall>& walls() { return walls_; }
  const std::vector<PlanarWall>& walls() const { return walls_; }
  RigidGroup& group(int index) { return groups_.at(static_cast<std::size_t>(index)); }
  const std::vector<RigidGroup>& groups() const { return groups_; }
  const MaterialTable& materials() const { return materials_; }
  const SimulationSettings& settings() const { return settings_; }
  double time() const { return time_; }
  std::int64_t step_count() const { return step_count_; }
  void set_time_step(double time_step);
  // Index of the particle with this id, or −1; valid until the next rebuild.
  std::int64_t index_of(std::int64_t id) const;

  // Threads and kernel.
  int threads() const { return threads_; }
  void set_threads(int threads);  // 0: all (and back to measured thread balance)
  // Thread balance. Each thread computes a run of whole blocks (kernel/src/slices.cpp),
  // which never changes the results, only the time. By default the runs are
  // recut as the simulation steps, so that a thread on a slower or busier core
  // gets fewer blocks: every 64 steps, if the threads' times differ by more than 8%,
  // one block moves from the slowest to the fastest on trial (unless time per
  // block says the fastest would then take 5% longer than the slowest does now),
  // kept if the slowest got 2% faster (kernel/src/thread_balance.hpp). Shares fix the runs
  // instead: one non-negative weight per thread, not all zero (blocks go in
  // proportion); empty: measured again.
  void set_thread_shares(const std::vector<double>& shares);
  std::vector<std::size_t> thread_blocks() const;  // the blocks each thread computes now
  ForceKernel force_kernel() const { return kernel_; }
  void set_force_kernel(ForceKernel kernel);

  // Observables (read only; they never change the trajectory).
  double kinetic_energy() const;  // J, translational + rotational of free grains
  double elastic_energy()
      const;  // J, stored in pair and wall contacts, U = 2/5 k_n δ² + ½ k_t |ξ|²
  Eigen::Vector3d momentum() const;          // kg m/s, free grains
  std::int64_t contact_count() const;        // pair contacts (δ > 0), walls excluded
  double pair_overlap(std::size_t k) const;  // δ of pair k at the current positions, m
  EnergyBudget energy_budget() const;        // dissipations and work are zero unless tracked
  // Tells the budget that the stored elastic energy changed by `change` J
  // outside the contact law (a breakage pass replaced and moved particles), so
  // that the change is not taken for frictional dissipation, which the budget
  // finds as the remainder. The caller accounts for it.
  void rebase_elastic_energy(double change) { initial_elastic_energy_ += change; }
  // Every wall contact of the free grains, ordered by particle, then wall, into
  // `contacts` (cleared; its capacity is reused). The force is the wall law at
  // the current positions, velocities and springs, history not advanced
  // (kernel/src/wall_contacts.cpp): after compute_forces() exactly the force the
  // last pass applied; after step() its elastic part is, but its damping terms see
  // the velocities after the step's second half-kick. Only valid after a force pass:
  // throws std::logic_error if the state changed since (call compute_forces()).
  void wall_contacts(std::vector<WallContact>& contacts) const;

  const PhaseTimes& phase_times() const { return times_; }
  void reset_phase_times() { times_ = PhaseTimes{}; }

  // The wall contact springs of particle field indices (x, y, z) for wall w.
  std::array<int, 3> wall_spring_fields(int wall) const;

  // Rebuilds the neighbour list now (wrapping, reordering, history transfer).
  void rebuild_neighbours() {
    require_current_store("rebuild_neighbours()");
    rebuild();
  }

 private:
  void rebuild();
  // Throws std::logic_error naming `reader` unless store_current().
  void require_current_store(const char* reader) const;
  // pair_overlap() for callers that have checked the store once for all pairs.
  double overlap_of(std::size_t k) const;
  void refresh_coefficients();
  ContactEnergy<double> stored_energy() const;  // elastic energy in pair and wall contacts
  void pack_kinematics();
  void integrate_first_half();
  // The force pass (pairs, then walls, block by block) and the gather. A step
  // (advance = true) advances the springs and ends with the second half-kick;
  // a force evaluation (false) does neither.
  void forces_and_gather(bool advance, PairResults results);
  // Whether a wall turned, appeared or moved more than half the skin along its
  // normal since the last build, so that its candidates may miss a grain.
  bool walls_moved() const;
  void assign_wall_candidates();
  // What the gather that finishes a step reads and writes (kernel/src/gather_ahead.hpp),
  // valid for one force pass.
  detail::GatherArguments gather_arguments(bool store_motion);
  // Only the forces and torques of particles [begin, end) (kernel/src/gather.cpp):
  // rigid members, and free grains in a force pass that does not finish a step.
  void gather_forces(std::size_t begin, std::size_t end);
  void update_groups_after_forces(bool finish_step);
  template <class Body>
  void run_in_arena(Body&& body);
  // Runs body(slice) for every thread's slice, slice t always on arena slot t.
  template <class Body>
  void for_each_slice(Body&& body);
  void assign_slices();
  // slices_ and the late particles from blocks_ and slice_blocks_.
  void cut_slices();
  // After a step: the threads' times, and every balance_interval steps a new cut.
  void balance_slices();
  void recut();            // cut_slices, keeping the grains' largest move found ahead
  void restart_balance();  // forgets the balancer's trials and the times measured
  // Where the blocks cut the free grains: block b owns grains [bounds[b], bounds[b + 1]).
  std::vector<std::size_t> block_grain_bounds() const;

  SimulationSettings settings_;
  MaterialTable materials_;
  std::vector<PairMaterialConstants> pair_constants_;  // materials² entries
  ParticleStore particles_;
  PairList pairs_;
  std::vector<PlanarWall> walls_;
  std::vector<std::array<int, 3>> wall_springs_;  // particle fields holding each wall's ξ
  std::vector<PlanarWall> built_walls_;           // the walls at the last build
  // Per wall: the free grains that may touch it until the next rebuild.
  std::vector<WallCandidates> wall_candidates_;
  // Law coefficients of each wall against each particle, refreshed at rebuilds.
  std::vector<std::vector<ContactCoefficients<double>>> wall_coefficients_;
  std::vector<bool>
      wall_frictional_;  // whether a wall's springs can be non-zero (any particle has μ > 0)
  std::vector<RigidGroup> groups_;
  std::size_t free_count_ = 0;  // free grains occupy [0, free_count_), members the rest

  AlignedVector<double> built_x_, built_y_, built_z_;  // positions at the last build
  // What the pair pass reads of each particle, packed every step (kernel/src/kinematics.hpp).
  AlignedVector<detail::Kinematics> kinematics_;
  bool kinematics_current_ = false;  // whether kinematics_ matches the particle arrays
  bool store_current_ = true;        // see PairResults
  // Whether the last step's gather did the free grains' first half of this
  // step ahead: their records hold x(t + dt) and the half-step velocities, and
  // slice_largest_ and late_largest_ their largest move. The store stays as the
  // step left it: the step's end, or, after a step that skipped its results,
  // an older one (store_current_). Anything that may change the grains, the time step or the
  // slices clears it, and the next step integrates from the store (the same bits).
  bool grains_ahead_ = false;
  double late_largest_ = 0.0;  // m², ahead: of the late grains left to the last slice
  bool rebuild_due_ = true;
  bool pair_results_current_ = false;
  bool forces_due_ = true;
  double time_ = 0.0;
  std::int64_t step_count_ = 0;

  int threads_ = 0;
  // What one thread owns in every phase, so data stays in that core's caches:
  // a run of free grains, a run of rigid members from the same stretch of x
  // (both are sorted by cell, x slowest), and the pairs whose first particle is
  // one of its grains (a member is never first: members sort after all grains
  // and never pair with each other).
  // A block is the same kind of run, cut by the particles and their pair
  // counts, never by the thread count: the pair pass adds each block's pairs into its own
  // particles' sums (PairList::first_sum), so the blocks fix the order of
  // every sum. A thread's slice is a run of whole blocks.
  struct Slice {
    std::size_t free_begin = 0, free_end = 0;
    std::size_t member_begin = 0, member_end = 0;
    std::size_t pair_begin = 0, pair_end = 0;
    std::size_t cross_begin = 0, cross_end = 0;  // its pairs' cross slots in PairList::sums
    std::size_t block_begin = 0, block_end = 0;  // a slice's blocks (a block: itself)
  };
  // The free grains that a block of another thread's run, or a later block of
  // their own thread's, adds to: gathered inside the force pass once those
  // blocks are done, by their own slice or the last to finish
  // (kernel/src/late_gather.hpp), every other grain right after its block
  // (Simulation::forces_and_gather).
  // With them, every grain of their aligned groups of eight, whose array entries
  // share cache lines (assign_slices).
  // Block b's, in index order: late_grains_[late_begin_[b], late_begin_[b + 1]).
  std::vector<std::uint32_t> late_grains_;
  std::vector<std::size_t> late_begin_;
  // Likewise the rigid members (plate spheres) that a block of another thread
  // adds to, in groups of eight too; every other member is gathered by its own thread once its
  // blocks are done. Slice s's, in index order: late_members_[late_member_begin_[s],
  // late_member_begin_[s + 1]).
  std::vector<std::uint32_t> late_members_;
  std::vector<std::size_t> late_member_begin_;
  std::vector<double> slice_gather_seconds_;  // per slice, this pass: gathering inside it
  std::vector<Slice> blocks_;
  std::vector<Slice> slices_;
  std::vector<double> slice_largest_;      // per slice: largest squared move since the build, m²
  std::vector<std::size_t> slice_blocks_;  // per thread: how many blocks its slice has
  std::vector<double> thread_shares_;      // set_thread_shares; empty: measured
  std::vector<double> slice_seconds_;      // per slice: its bodies' time since the last cut
  int passes_since_cut_ = 0;
  std::vector<std::uint32_t> cross_slot_block_;  // the block that writes each cross slot
  std::vector<char> late_scratch_;               // cut_slices: which particles are late
  // The energy budget's running totals (gouge/energy_flow.hpp). Each advancing
  // step adds its flows here block by block (block_energy_); what a pair or
  // particle still holds in its own arrays (files written before the totals,
  // which kept the flows per pair and per grain) joins them when it leaves.
  detail::EnergyFlow energy_totals_;
  std::vector<detail::EnergyFlow> block_energy_;  // per block, the last advancing step's flows
  double initial_elastic_energy_ = 0.0;           // J, held by the contacts when the budget started
  bool budget_started_ = false;
  std::vector<std::array<int, 3>> wall_last_forces_;  // particle fields: each wall's last force
  std::array<int, 4> wall_energy_fields_{};  // per particle: wall dissipation (3) and wall work, J
  std::vector<Eigen::Vector3d> previous_group_forces_;  // N, each group's contact force last step
  ForceKernel kernel_ = ForceKernel::scalar;
  struct ThreadArena;  // the TBB arena, kept out of the public header
  std::unique_ptr<ThreadArena> arena_;
  // The buffers a rebuild works in, kept for the next one (neighbour.hpp).
  std::unique_ptr<detail::RebuildScratch> rebuild_scratch_;
  // The coefficients of each material pair that the pair pass reads by
  // PairList::material_pair, refreshed with the pairs' own.
  std::unique_ptr<detail::MaterialPairTable> material_table_;
  PhaseTimes times_;
};

}  // namespace gouge
