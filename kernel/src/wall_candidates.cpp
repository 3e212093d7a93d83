// Which free grains each planar wall's law is evaluated on until the next
// rebuild: those within the skin of the wall at the last build. Rebuilds come
// when a particle has moved half the skin (integrate.cpp) or a wall half the
// skin along its normal (walls_moved), so a grain outside the list cannot close
// its gap to the wall, at most skin/2 + skin/2, before the next rebuild. A wall
// whose normal changes at all calls a rebuild: a slowly turning wall rebuilds
// every step (none of gouge's set-ups turns one).

#include <algorithm>
#include <array>
#include <cmath>

#include "gouge/simulation.hpp"

namespace gouge {

bool Simulation::walls_moved() const {
  if (built_walls_.size() != walls_.size()) return true;
  const double half_skin = 0.5 * settings_.skin;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const PlanarWall& now = walls_[w];
    const PlanarWall& built = built_walls_[w];
    if (now.normal != built.normal) return true;
    if (!(std::abs(now.offset - built.offset) <= half_skin)) return true;
  }
  return false;
}

void Simulation::assign_wall_candidates() {
  const std::size_t blocks = blocks_.size();
  const bool built = built_x_.size() == particles_.size() && built_walls_.size() == walls_.size() &&
                     wall_coefficients_.size() == walls_.size();
  wall_candidates_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    WallCandidates& candidates = wall_candidates_[w];
    candidates.particle.clear();
    for (auto* array :
         {&candidates.stiffness, &candidates.damping, &candidates.tangential_stiffness_ratio,
          &candidates.tangential_damping_ratio, &candidates.friction})
      array->clear();
    candidates.block_begin.assign(blocks + 1, 0);
    candidates.block_real_end.assign(blocks, 0);
    // Before the first build nothing is listed; the rebuild every pass waits for lists them.
    if (!built) continue;
    const PlanarWall& wall = built_walls_[w];
    const std::vector<ContactCoefficients<double>>& coefficients = wall_coefficients_[w];
    const std::array<const double*, 3> springs = {particles_.field(wall_springs_[w][0]).data(),
                                                  particles_.field(wall_springs_[w][1]).data(),
                                                  particles_.field(wall_springs_[w][2]).data()};
    const std::array<const double*, 3> last_force = {
        particles_.field(wall_last_forces_[w][0]).data(),
        particles_.field(wall_last_forces_[w][1]).data(),
        particles_.field(wall_last_forces_[w][2]).data()};
    const auto add = [&](std::size_t q) {
      const ContactCoefficients<double>& c = coefficients[q];
      candidates.particle.push_back(static_cast<std::int32_t>(q));
      candidates.stiffness.push_back(c.stiffness);
      candidates.damping.push_back(c.damping);
      candidates.tangential_stiffness_ratio.push_back(c.tangential_stiffness_ratio);
      candidates.tangential_damping_ratio.push_back(c.tangential_damping_ratio);
      candidates.friction.push_back(c.friction);
    };
    // The gap between the grain's surface and the plane at the build, m: −δ
    // of the wall pass's δ = r − (n·x − offset), with a margin for the
    // rounding of the two expressions.
    const auto near = [&](std::size_t q) {
      const double distance = wall.normal.x() * built_x_[q] + wall.normal.y() * built_y_[q] +
                              wall.normal.z() * built_z_[q] - wall.offset;
      const double radius = particles_.radius[q];
      return distance - radius <= settings_.skin + 1e-12 * (radius + settings_.skin);
    };
    // A grain the wall has just left (it jumped or turned away) keeps its
    // spring or last force until the pass evaluates it once more apart, as
    // the contact's end must be seen.
    const auto remembered = [&](std::size_t q) {
      return springs[0][q] != 0.0 || springs[1][q] != 0.0 || springs[2][q] != 0.0 ||
             last_force[0][q] != 0.0 || last_force[1][q] != 0.0 || last_force[2][q] != 0.0;
    };
    for (std::size_t b = 0; b < blocks; ++b) {
      const Slice& block = blocks_[b];
      candidates.block_begin[b] = candidates.particle.size();
      const std::size_t end = std::min(block.free_end, coefficients.size());
      // The near grains first, then those only remembered: a resume lists
      // these again from the state of then (restore_state), when a pass apart
      // has already forgotten the remembered ones, so they must be a tail
      // whose loss moves no near grain to another place, since the energy
      // flows' partial sums go by place in the list (LaneSums,
      // pair_pass_impl.hpp) and a tail evaluated apart adds only zeros.
      for (std::size_t q = block.free_begin; q < end; ++q)
        if (near(q)) add(q);
      for (std::size_t q = block.free_begin; q < end; ++q)
        if (!near(q) && remembered(q)) add(q);
      candidates.block_real_end[b] = candidates.particle.size();
      // Whole SIMD batches: pad with copies of the block's last candidate.
      if (candidates.block_real_end[b] > candidates.block_begin[b]) {
        const auto last = static_cast<std::size_t>(candidates.particle.back());
        while (candidates.particle.size() % pair_padding != 0)
          add(last);
      }
    }
    candidates.block_begin[blocks] = candidates.particle.size();
  }
}

}  // namespace gouge
