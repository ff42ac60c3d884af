#include "pb/core/tri_mesh.hpp"

#include <Eigen/Geometry>

namespace pb {

void mesh_bounds(const TriMesh& mesh, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = hi = mesh.vertices.front();
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
}

void scale_mesh(TriMesh& mesh, double scale) {
  for (auto& v : mesh.vertices) v *= scale;
}

double surface_area(const TriMesh& mesh) {
  double area = 0.0;
  for (const auto& f : mesh.faces) {
    const auto& a = mesh.vertices[f[0]];
    area += 0.5 * (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).norm();
  }
  return area;
}

}  // namespace pb
