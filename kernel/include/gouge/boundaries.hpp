#pragma once
// Boundaries of the domain: the periodic axis, planar walls and rigid groups.

#include <array>
#include <string>

#include <Eigen/Core>

namespace gouge {

// x may be periodic with period length_x; y and z are open (held by walls or plates).
struct Box {
  bool periodic_x = false;
  double length_x = 0.0;  // m, the period; positions are wrapped into [0, length_x) at rebuilds
};

// An infinite plane n·x = offset acting on free grains on the side n points to.
// The contact is the Hertz–Mindlin law against a flat, infinitely massive body
// (R* = r, m* = m); its friction and restitution come from the material table,
// so μ = 0 gives a frictionless wall and μ > 0 a frictional one with history.
struct PlanarWall {
  std::string name;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit, pointing into the domain
  double offset = 0.0;                                 // m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, in-plane motion of the surface
  int material = 0;
};

// A set of spheres moving together as one rigid body, translation only (the
// corrugated plates). Either its velocity is prescribed, or it obeys
// M dv/dt = F_contacts + F_external along the axes marked free (the hook a
// servo uses: it sets external_force or velocity between steps).
struct RigidGroup {
  enum class Motion { prescribed, force_driven };
  std::string name;
  Motion motion = Motion::prescribed;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();        // m/s
  double mass = 0.0;                                         // kg, for force_driven
  Eigen::Vector3d external_force = Eigen::Vector3d::Zero();  // N, for force_driven
  std::array<bool, 3> free_axes = {false, false, false};     // for force_driven

  // Outputs, updated every step.
  Eigen::Vector3d contact_force =
      Eigen::Vector3d::Zero();  // N, sum of the grains' forces on the members
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  // m, since the group was added
  double work = 0.0;  // J, done on the grains since the group was added
};

}  // namespace gouge
