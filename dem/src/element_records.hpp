#pragma once
// The per-step element records the contact loop reads (refreshed by the integrator).
#include <Eigen/Core>

namespace pb::dem {

/// Position and radius of an element sphere: the 32 bytes the neighbour-pair test reads.
struct alignas(32) ElementPos {
  double x, y, z, r;
};

/// What a contact needs of an element besides its position, refreshed every step.
struct alignas(64) ElementKin {
  Eigen::Vector3d v;      ///< velocity of the element centre at the force evaluation time
  Eigen::Vector3d w;      ///< angular velocity of its body
  Eigen::Vector3d w_hat;  ///< ω/|ω| (zero when not spinning): rolling-friction direction
  Eigen::Vector3d arm;    ///< element centre − body centre of mass
  double m;               ///< body mass
  double roll_cap;        ///< |L|/dt: the largest rolling torque that cannot reverse the spin
  int material;
  int has_arm;            ///< 1 for a clump element (the lever needs a square root); int, not bool:
                          ///< a byte store would make the compiler reload every array pointer
};

}  // namespace pb::dem
