#pragma once
// Triangle-mesh walls: a uniform grid of triangles for candidate search, the closest point
// on a triangle with the feature it lies on, and the rule that keeps one contact per
// touched feature (no double contact across shared edges of a flat surface).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "pb/core/tri_mesh.hpp"

namespace pb::dem {

/// Where on a triangle the closest point lies: the face interior, an edge (two mesh vertex
/// indices) or a vertex.
struct ClosestPoint {
  Eigen::Vector3d point;
  enum class Feature : std::uint8_t { face, edge, vertex } feature;
  int v0 = -1, v1 = -1;  ///< mesh vertex indices of the edge (v0 < v1) or vertex (v0)
};

/// Closest point of triangle f of `mesh` to p (Ericson, Real-Time Collision Detection §5.1.5).
ClosestPoint closest_point_on_triangle(const TriMesh& mesh, int f, const Eigen::Vector3d& p);

class TriangleGrid {
 public:
  TriangleGrid() = default;
  TriangleGrid(const TriMesh& mesh, double cell);
  /// Triangles that pass through the grid cells within `reach` of p (a superset of those
  /// within `reach` of p; sorted, each once).
  void query(const Eigen::Vector3d& p, double reach, std::vector<int>& out) const;

 private:
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  double cell_ = 1.0;
  std::array<int, 3> n_{0, 0, 0};
  std::vector<int> start_, items_;
  int clamp_cell(double x, int d) const;
};

/// One candidate contact of a sphere with a mesh, before the feature rule.
struct MeshTouch {
  int triangle;
  ClosestPoint cp;
  double distance;
};

/// One contact per touched surface patch, for a sphere centred at p:
///  - edge/vertex touches are dropped when their feature belongs to a triangle touched on a
///    face (or, for a vertex, to a kept edge); touches of the same edge or vertex merge;
///  - of touches whose normals lie within 25° only the deepest is kept: on a finely faceted
///    concave surface (a cylinder, a funnel) one contact patch overlaps several facets,
///    whose normals differ by up to ~√(2δ/(1/r − 1/R))/r; counting each would stiffen the wall.
/// Order of the result: by triangle index.
void resolve_mesh_touches(const TriMesh& mesh, const Eigen::Vector3d& p, std::vector<MeshTouch>& touches);

}  // namespace pb::dem
