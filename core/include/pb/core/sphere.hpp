#pragma once
#include <Eigen/Core>

namespace pb {

/// One element sphere of a clump: centre [m] and radius [m].
struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

}  // namespace pb
