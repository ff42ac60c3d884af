#pragma once
/// Geometric queries on a closed triangle mesh, backed by a CGAL AABB tree.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "pb/shapegen/tri_mesh.hpp"

namespace pb::shapegen {

class MeshQuery {
 public:
  explicit MeshQuery(const TriMesh& mesh);
  ~MeshQuery();
  MeshQuery(const MeshQuery&) = delete;
  MeshQuery& operator=(const MeshQuery&) = delete;

  /// Unsigned distance [m] from p to the surface.
  double distance(const Eigen::Vector3d& p) const;
  /// Point membership by ray parity (ray along +z).
  bool inside(const Eigen::Vector3d& p) const;
  /// Sorted heights where the vertical line through (x, y) crosses the surface. An even
  /// count is guaranteed: lines through edges/vertices are nudged by a tiny amount.
  std::vector<double> z_crossings(double x, double y) const;

  const Eigen::Vector3d& lo() const { return lo_; }
  const Eigen::Vector3d& hi() const { return hi_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Eigen::Vector3d lo_, hi_;
};

}  // namespace pb::shapegen
