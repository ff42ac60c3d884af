#pragma once
/// A uniformly random orientation: the normalised quaternion of four standard normal
/// numbers (uniform on the unit 3-sphere, so uniform over rotations).
#include <Eigen/Geometry>
#include <random>

namespace pb::dem {

inline Eigen::Quaterniond random_orientation(std::mt19937_64& g) {
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::Quaterniond q(nd(g), nd(g), nd(g), nd(g));
  return q.normalized();
}

}  // namespace pb::dem
