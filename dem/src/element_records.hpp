#pragma once
// The per-step element records the contact loop reads (refreshed by the integrator).
#include <Eigen/Core>

namespace pb::dem {

/// Position and radius of an element sphere: the 32 bytes the neighbour-pair test reads.
struct alignas(32) ElementPos {
  double x, y, z, r;
};

/// What a contact needs of an element besides its position, refreshed every step: one
/// cache line (the material and, for clump elements, the arm to the body centre are kept
/// in arrays of their own; the spin direction ω̂ is computed from w where it is used).
struct alignas(64) ElementKin {
  Eigen::Vector3d v;  ///< velocity of the element centre at the force evaluation time
  Eigen::Vector3d w;  ///< angular velocity of its body
  double m;           ///< body mass
  double roll_cap;    ///< |L|/dt: the largest rolling torque that cannot reverse the spin
};
static_assert(sizeof(ElementKin) == 64);

}  // namespace pb::dem
