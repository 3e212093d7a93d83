#pragma once
// The energy budget's four flows, J: dissipated by normal and by tangential
// damping, the work the contacts took from the relative motion
// (−½ (F_last + F)·u dt), and the work moving walls did on the grains. What an
// advancing force pass returns for its entries, what each block keeps of the
// last step, and the Simulation's running totals. A header of its own, with
// no containers, so that the passes compiled per instruction set can return it.

namespace gouge::detail {

struct EnergyFlow {
  double normal = 0.0, tangential = 0.0, work = 0.0, wall_work = 0.0;
  EnergyFlow& operator+=(const EnergyFlow& other) {
    normal += other.normal;
    tangential += other.tangential;
    work += other.work;
    wall_work += other.wall_work;
    return *this;
  }
};

}  // namespace gouge::detail
