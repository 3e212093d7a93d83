// Per-particle sums of the pair results in a fixed order, the planar walls,
// and the second half of velocity Verlet.

#include <chrono>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "gouge/simulation.hpp"
#include "thread_arena.hpp"

namespace gouge {

// The wall as body j: a flat, infinitely massive plane moving with its velocity.
// Adds the force and torque on the particle; returns δ (≤ 0 when apart).
double Simulation::wall_contact(std::size_t wall_index, std::size_t q, double history_time_step, bool store_history,
                                Eigen::Vector3d& force, Eigen::Vector3d& torque) {
  const PlanarWall& wall = walls_[wall_index];
  ParticleStore& p = particles_;
  const std::array<int, 3>& spring_fields = wall_springs_[wall_index];
  double& spring_x = p.field(spring_fields[0])[q];
  double& spring_y = p.field(spring_fields[1])[q];
  double& spring_z = p.field(spring_fields[2])[q];
  const Eigen::Vector3d position(p.position_x[q], p.position_y[q], p.position_z[q]);
  const double overlap = p.radius[q] - (wall.normal.dot(position) - wall.offset);
  if (overlap <= 0.0) {
    if (store_history) spring_x = spring_y = spring_z = 0.0;
    return overlap;
  }
  const Eigen::Vector3d normal = -wall.normal;  // from the particle to the wall
  const double lever = p.radius[q] - 0.5 * overlap;
  const Eigen::Vector3d spin(p.angular_velocity_x[q], p.angular_velocity_y[q], p.angular_velocity_z[q]);
  const Eigen::Vector3d velocity =
      Eigen::Vector3d(p.velocity_x[q], p.velocity_y[q], p.velocity_z[q]) - wall.velocity + (lever * spin).cross(normal);
  ContactInput<double> in{normal.x(), normal.y(), normal.z(), overlap, velocity.x(), velocity.y(), velocity.z()};
  TangentialSpring<double> spring{spring_x, spring_y, spring_z};
  const ContactOutput<double> out =
      hertz_mindlin(in, wall_coefficients_[wall_index][q], spring, history_time_step, true);
  if (store_history) {
    spring_x = spring.x;
    spring_y = spring.y;
    spring_z = spring.z;
  }
  force += Eigen::Vector3d(out.force_x, out.force_y, out.force_z);
  torque += lever * Eigen::Vector3d(out.torque_x, out.torque_y, out.torque_z);
  return overlap;
}

void Simulation::gather_and_finish(bool finish_step) {
  const auto start = std::chrono::steady_clock::now();
  const double history_time_step = finish_step ? settings_.time_step : 0.0;
  const double half_step = 0.5 * settings_.time_step;
  ParticleStore& p = particles_;
  const PairList& pairs = pairs_;
  run_in_arena([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p.size(), 512), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t q = range.begin(); q < range.end(); ++q) {
        const double radius = p.radius[q];
        double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
        // As first partner i: +force, torque r_i' (n × F_t).
        for (std::uint32_t k = pairs.first_begin[q]; k < pairs.first_begin[q + 1]; ++k) {
          const double lever = radius - pairs.half_overlap[k];
          fx += pairs.force_x[k];
          fy += pairs.force_y[k];
          fz += pairs.force_z[k];
          tx += lever * pairs.torque_x[k];
          ty += lever * pairs.torque_y[k];
          tz += lever * pairs.torque_z[k];
        }
        // As second partner j: −force, torque r_j' (n × F_t) (same sense, DESIGN §2).
        for (std::uint32_t m = pairs.second_begin[q]; m < pairs.second_begin[q + 1]; ++m) {
          const std::uint32_t k = pairs.second_pairs[m];
          const double lever = radius - pairs.half_overlap[k];
          fx -= pairs.force_x[k];
          fy -= pairs.force_y[k];
          fz -= pairs.force_z[k];
          tx += lever * pairs.torque_x[k];
          ty += lever * pairs.torque_y[k];
          tz += lever * pairs.torque_z[k];
        }
        if (q < free_count_ && !walls_.empty()) {
          Eigen::Vector3d force(fx, fy, fz), torque(tx, ty, tz);
          for (std::size_t w = 0; w < walls_.size(); ++w) wall_contact(w, q, history_time_step, finish_step, force, torque);
          fx = force.x(), fy = force.y(), fz = force.z(), tx = torque.x(), ty = torque.y(), tz = torque.z();
        }
        p.force_x[q] = fx;
        p.force_y[q] = fy;
        p.force_z[q] = fz;
        p.torque_x[q] = tx;
        p.torque_y[q] = ty;
        p.torque_z[q] = tz;
        if (finish_step && q < free_count_) {
          p.velocity_x[q] += half_step * fx * p.inverse_mass[q];
          p.velocity_y[q] += half_step * fy * p.inverse_mass[q];
          p.velocity_z[q] += half_step * fz * p.inverse_mass[q];
          p.angular_velocity_x[q] += half_step * tx * p.inverse_inertia[q];
          p.angular_velocity_y[q] += half_step * ty * p.inverse_inertia[q];
          p.angular_velocity_z[q] += half_step * tz * p.inverse_inertia[q];
        }
      }
    });
  });
  times_.gather += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gouge
