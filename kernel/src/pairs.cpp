#include "gouge/pairs.hpp"

namespace gouge {

void PairList::resize(std::size_t real_count, std::int32_t padding_particle) {
  count = real_count;
  const std::size_t padded = (real_count + pair_padding - 1) / pair_padding * pair_padding;
  for (auto* array : {&first, &second})
    assign_with_room(*array, padded, 0);
  assign_with_room(material_pair, padded, std::uint8_t{0});
  for (auto* array :
       {&shift_x, &stiffness, &damping, &tangential_stiffness_ratio, &tangential_damping_ratio,
        &friction, &spring_x, &spring_y, &spring_z, &dissipated_normal, &dissipated_tangential,
        &contact_work, &last_force_x, &last_force_y, &last_force_z}) {
    assign_with_room(*array, padded, 0.0);
  }
  assign_with_room(results, padded, PairResult{});
  assign_with_room(radius_sum, padded, 0.0);
  // Padding entries pair a particle with its image 1e100 m away, so
  // d² < (r_i + r_j)² never holds, everything stays finite, and they
  // contribute nothing. The particle is the last one, which belongs to the last
  // block, the one that holds the padding: no other thread rewrites its record
  // while the padding reads it (the gather does the next step's first half
  // into a grain's record during the pass, gather_ahead.hpp).
  for (std::size_t k = real_count; k < padded; ++k) {
    first[k] = second[k] = padding_particle;
    shift_x[k] = padding_shift;
  }
}

}  // namespace gouge
