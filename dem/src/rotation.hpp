#pragma once
// The rotation of one time step as a unit quaternion (the clump integrator's exp map).
#include <Eigen/Geometry>

namespace pb::dem {

/// exp map: rotation by the vector θ = ω dt, as a unit quaternion (cos ½|θ|, sin ½|θ| θ̂).
/// A step turns a body by far less than 0.01 rad: there the Taylor series of sin and cos to
/// x⁵ and x⁶ (truncation below 10⁻²⁰ relative) replace a libm sincos, the clump drift's
/// largest single cost.
inline Eigen::Quaterniond rotation_quaternion(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle < 1e-300) return Eigen::Quaterniond::Identity();
  const double x = 0.5 * angle;
  if (x > 5e-3) return Eigen::Quaterniond(Eigen::AngleAxisd(angle, theta / angle));
  const double x2 = x * x;
  const double c = 1.0 - x2 * (1.0 / 2 - x2 * (1.0 / 24 - x2 * (1.0 / 720)));
  const double sinc = 1.0 - x2 * (1.0 / 6 - x2 * (1.0 / 120));  // sin(x)/x
  const Eigen::Vector3d v = theta * (0.5 * sinc);                // sin(x) θ̂ = sin(x)/x · θ/2
  return Eigen::Quaterniond(c, v.x(), v.y(), v.z());
}

}  // namespace pb::dem
