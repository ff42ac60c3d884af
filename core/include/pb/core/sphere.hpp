#pragma once
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

namespace pb {

/// One element sphere of a clump: centre [m] and radius [m].
struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// Removes the spheres that lie inside another one of the same set (a duplicate keeps its
/// first copy); returns how many went. Such a sphere adds nothing to the shape, but in DEM
/// it doubles contacts, and with them the contact stiffness the time step is chosen for.
inline std::size_t remove_buried_spheres(std::vector<Sphere>& spheres) {
  std::vector<Sphere> kept;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    bool buried = false;
    for (std::size_t j = 0; j < spheres.size() && !buried; ++j) {
      if (j == i) continue;
      const double d = (spheres[i].centre - spheres[j].centre).norm();
      const double slack = 1e-9 * spheres[j].radius;
      const bool inside = d + spheres[i].radius <= spheres[j].radius + slack;
      const bool same = d <= slack && std::abs(spheres[i].radius - spheres[j].radius) <= slack;
      buried = inside && (!same || j < i);  // of identical spheres the first stays
    }
    if (!buried) kept.push_back(spheres[i]);
  }
  const std::size_t removed = spheres.size() - kept.size();
  spheres = std::move(kept);
  return removed;
}

}  // namespace pb
