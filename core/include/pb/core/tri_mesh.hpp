#pragma once
/// Indexed triangle mesh, SI metres once loaded. Faces are counter-clockwise seen from
/// outside (outward normals) after validation.
#include <Eigen/Core>
#include <array>
#include <vector>

namespace pb {

struct TriMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
};

/// Axis-aligned bounds of the vertices (mesh must be non-empty).
void mesh_bounds(const TriMesh& mesh, Eigen::Vector3d& lo, Eigen::Vector3d& hi);

/// Applies x -> scale * x to every vertex.
void scale_mesh(TriMesh& mesh, double scale);

/// Total surface area [m^2].
double surface_area(const TriMesh& mesh);

/// A planar parallelogram (two triangles) from a corner and two edge vectors; the normal
/// is e1 × e2.
TriMesh rectangle_mesh(const Eigen::Vector3d& corner, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2);

/// Appends `from`'s vertices and faces to `to` (indices shifted).
void append_mesh(TriMesh& to, const TriMesh& from);

}  // namespace pb
