#include "pb/shapegen/mass_properties.hpp"

#include <Eigen/Geometry>

namespace pb::shapegen {

MassProperties mesh_mass_properties(const TriMesh& mesh) {
  // Signed tetrahedra (ref, a, b, c); relative coordinates keep cancellation small.
  const Eigen::Vector3d ref = mesh.vertices.front();
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]] - ref;
    const Eigen::Vector3d b = mesh.vertices[f[1]] - ref;
    const Eigen::Vector3d c = mesh.vertices[f[2]] - ref;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Eigen::Vector3d s = a + b + c;
    volume += v;
    first += v * s / 4.0;
    // ∫_tet x xᵀ dV = v/20 (a aᵀ + b bᵀ + c cᵀ + s sᵀ) for a tetrahedron with a vertex at 0.
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() +
                          s * s.transpose());
  }
  MassProperties p;
  p.volume = volume;
  const Eigen::Vector3d c_rel = first / volume;
  p.centroid = ref + c_rel;
  // Parallel-axis shift of the second moment to the centroid.
  p.inertia = inertia_from_second_moment(second - volume * c_rel * c_rel.transpose());
  return p;
}

}  // namespace pb::shapegen
