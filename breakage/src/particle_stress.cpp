#include "gouge/breakage/particle_stress.hpp"

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numbers>

#include "gouge/breakage/octahedral_shear.hpp"
#include "particle_loop.hpp"

namespace gouge::breakage {

void ParticleStress::resize(std::size_t count) {
  for (std::vector<double>* array : {&xx, &yy, &zz, &xy, &xz, &yz, &octahedral_shear})
    array->resize(count);
}

Eigen::Matrix3d ParticleStress::tensor(std::size_t particle) const {
  const std::size_t p = particle;
  Eigen::Matrix3d sigma;
  sigma << xx[p], xy[p], xz[p],  //
      xy[p], yy[p], yz[p],       //
      xz[p], yz[p], zz[p];
  return sigma;
}

void particle_stress(const Simulation& simulation, std::span<const WallContact> wall_contacts,
                     ParticleStress& stress) {
  constexpr const char* caller = "breakage::particle_stress";
  detail::require_current_pairs(simulation, caller);
  const std::span<const PairResult> results = simulation.pair_results(caller);
  detail::require_wall_particles(simulation, wall_contacts, caller);
  const ParticleStore& p = simulation.particles();
  const PairList& pairs = simulation.pairs();
  const std::size_t count = p.size();
  stress.resize(count);
  double* const xx = stress.xx.data();
  double* const yy = stress.yy.data();
  double* const zz = stress.zz.data();
  double* const xy = stress.xy.data();
  double* const xz = stress.xz.data();
  double* const yz = stress.yz.data();

  // 1. Pairs: Σ sym(a ⊗ F) per particle (not yet divided by V), in gather order.
  detail::for_each_particle_range(simulation, count, [&](std::size_t begin, std::size_t end) {
    for (std::size_t q = begin; q < end; ++q) {
      const double radius = p.radius[q];
      double sxx = 0.0, syy = 0.0, szz = 0.0, sxy = 0.0, sxz = 0.0, syz = 0.0;
      for (std::uint32_t m = pairs.gather_begin[q]; m < pairs.gather_begin[q + 1]; ++m) {
        const std::uint32_t entry = pairs.gather_entries[m];
        const std::size_t k = entry >> 1;
        const PairResult& result = results[k];
        if (!(result.half_overlap > 0.0)) continue;  // apart
        const auto i = static_cast<std::size_t>(pairs.first[k]);
        const auto j = static_cast<std::size_t>(pairs.second[k]);
        // Line of centres i → j (minimum image), scaled to the lever r_p − δ/2.
        const double dx = p.position_x[j] - p.position_x[i] + pairs.shift_x[k];
        const double dy = p.position_y[j] - p.position_y[i];
        const double dz = p.position_z[j] - p.position_z[i];
        const double scale =
            (radius - result.half_overlap) / std::sqrt(dx * dx + dy * dy + dz * dz);
        // a = x_c − x_p is +(r_i − δ/2) n for i, which feels +F; for j it is
        // −(r_j − δ/2) n and j feels −F: the product a ⊗ F has the same sign, and
        // (−a)(−F) is a F exactly, so both roles use one expression.
        const double ax = scale * dx, ay = scale * dy, az = scale * dz;
        const double fx = result.force_x, fy = result.force_y, fz = result.force_z;
        sxx += ax * fx;
        syy += ay * fy;
        szz += az * fz;
        sxy += 0.5 * (ax * fy + ay * fx);
        sxz += 0.5 * (ax * fz + az * fx);
        syz += 0.5 * (ay * fz + az * fy);
      }
      xx[q] = sxx;
      yy[q] = syy;
      zz[q] = szz;
      xy[q] = sxy;
      xz[q] = sxz;
      yz[q] = syz;
    }
  });

  // 2. Walls, serially in the given order (few: only grains at the side walls).
  for (const WallContact& contact : wall_contacts) {
    const std::size_t q = contact.particle;
    const Eigen::Vector3d a =
        contact.contact_point - Eigen::Vector3d(p.position_x[q], p.position_y[q], p.position_z[q]);
    const Eigen::Vector3d& f = contact.force;
    xx[q] += a.x() * f.x();
    yy[q] += a.y() * f.y();
    zz[q] += a.z() * f.z();
    xy[q] += 0.5 * (a.x() * f.y() + a.y() * f.x());
    xz[q] += 0.5 * (a.x() * f.z() + a.z() * f.x());
    yz[q] += 0.5 * (a.y() * f.z() + a.z() * f.y());
  }

  // 3. Divide by V = 4/3 π r³; principal stresses and q.
  double* const octahedral = stress.octahedral_shear.data();
  detail::for_each_particle_range(simulation, count, [&](std::size_t begin, std::size_t end) {
    for (std::size_t q = begin; q < end; ++q) {
      const double r = p.radius[q];
      const double inverse_volume = 3.0 / (4.0 * std::numbers::pi * r * r * r);  // 1/m³
      xx[q] *= inverse_volume;
      yy[q] *= inverse_volume;
      zz[q] *= inverse_volume;
      xy[q] *= inverse_volume;
      xz[q] *= inverse_volume;
      yz[q] *= inverse_volume;
      octahedral[q] = octahedral_shear_stress(principal_stresses(stress.tensor(q)));
    }
  });
}

}  // namespace gouge::breakage
