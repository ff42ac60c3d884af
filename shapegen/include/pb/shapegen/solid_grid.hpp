#pragma once
/// Regular grid of cell-centred samples with the solid's volume fraction per cell.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "pb/shapegen/mesh_query.hpp"

namespace pb::shapegen {

struct SolidGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< corner of cell (0,0,0)
  double h = 0.0;                                    ///< cell size [m]
  std::array<int, 3> n{0, 0, 0};
  std::vector<float> fill;  ///< solid fraction per cell, x fastest

  std::size_t size() const { return fill.size(); }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + n[0] * (static_cast<std::size_t>(j) + n[1] * k);
  }
  Eigen::Vector3d centre(int i, int j, int k) const {
    return origin + h * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
  double cell_volume() const { return h * h * h; }
  /// Σ fill · h³
  double solid_volume() const;
};

/// Voxelises the solid over the mesh bounds padded by `pad` (fraction of the longest
/// extent) with `cells_longest` cells along the longest axis; each cell's fill is the
/// fraction of supersample^3 sub-points inside (ray-parity columns).
SolidGrid voxelize(const MeshQuery& query, int cells_longest, double pad, int supersample);

}  // namespace pb::shapegen
