#include <cmath>
#include <numbers>

#include "clump_steps.hpp"

namespace pb::shapegen {
namespace {

/// Points on the union's boundary: Fibonacci-sphere points of each sphere that no other
/// sphere contains. About `per_unit_area` points per d_v².
std::vector<Eigen::Vector3d> union_surface_points(const std::vector<Sphere>& spheres,
                                                  double points_per_area) {
  std::vector<Eigen::Vector3d> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const auto& s = spheres[i];
    const int m = std::max(16, static_cast<int>(4 * std::numbers::pi * s.radius * s.radius * points_per_area));
    for (int k = 0; k < m; ++k) {
      const double z = 1.0 - 2.0 * (k + 0.5) / m, rho = std::sqrt(1.0 - z * z), t = golden * k;
      const Eigen::Vector3d p = s.centre + s.radius * Eigen::Vector3d(rho * std::cos(t), rho * std::sin(t), z);
      bool buried = false;
      for (std::size_t j = 0; j < spheres.size() && !buried; ++j)
        buried = j != i && (p - spheres[j].centre).norm() < spheres[j].radius;
      if (!buried) out.push_back(p);
    }
  }
  return out;
}

}  // namespace

double grid_iou(const std::vector<Sphere>& spheres, const SolidGrid& solid) {
  const auto occ = union_occupancy(spheres, solid);
  std::size_t both = 0, either = 0;
  for (std::size_t c = 0; c < occ.size(); ++c) {
    const bool in_mesh = solid.fill[c] >= 0.5f;
    both += (in_mesh && occ[c]);
    either += (in_mesh || occ[c]);
  }
  return either ? static_cast<double>(both) / either : 0.0;
}

ClumpQuality evaluate_quality(const std::vector<Sphere>& spheres, const MassProperties& clump,
                              const MassProperties& mesh, double d_v, const SolidGrid& solid,
                              const MeshQuery& query, const TriMesh& tri_mesh) {
  ClumpQuality q;
  q.iou = grid_iou(spheres, solid);
  q.volume_ratio = clump.volume / mesh.volume;
  q.centroid_offset = (clump.centroid - mesh.centroid).norm() / d_v;
  const Eigen::Vector3d pm = principal_moments(mesh.inertia), pc = principal_moments(clump.inertia);
  for (int k = 0; k < 3; ++k) q.inertia_error = std::max(q.inertia_error, std::abs(pc[k] / pm[k] - 1.0));

  // Two-sided surface distance: union boundary -> mesh (exact, AABB tree) and mesh vertices
  // -> union boundary (|min_i |p - c_i| - r_i|, exact outside the union).
  const auto pts = union_surface_points(spheres, 4000.0 / (d_v * d_v));
  std::vector<double> d1(pts.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < pts.size(); ++i) d1[i] = query.distance(pts[i]);
  const std::size_t stride = std::max<std::size_t>(1, tri_mesh.vertices.size() / 20000);
  double sum = 0.0, mx = 0.0;
  std::size_t count = 0;
  for (double d : d1) {
    sum += d;
    mx = std::max(mx, d);
    ++count;
  }
  for (std::size_t v = 0; v < tri_mesh.vertices.size(); v += stride) {
    double phi = 1e300;
    for (const auto& s : spheres) phi = std::min(phi, (tri_mesh.vertices[v] - s.centre).norm() - s.radius);
    sum += std::abs(phi);
    mx = std::max(mx, std::abs(phi));
    ++count;
  }
  q.surface_distance_mean = count ? sum / count / d_v : 0.0;
  q.surface_distance_max = mx / d_v;
  return q;
}

}  // namespace pb::shapegen
