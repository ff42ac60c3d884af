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

TriMesh rectangle_mesh(const Eigen::Vector3d& c, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  TriMesh m;
  m.vertices = {c, c + e1, c + e1 + e2, c + e2};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

void append_mesh(TriMesh& to, const TriMesh& from) {
  const int base = static_cast<int>(to.vertices.size());
  to.vertices.insert(to.vertices.end(), from.vertices.begin(), from.vertices.end());
  for (const auto& f : from.faces) to.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

}  // namespace pb
