#pragma once
/// Closed test grains built in code (dimensions in mm, like a tomography export), so tests
/// and benchmarks need no binary data. Star-shaped surfaces are meshed on a geodesic
/// sphere (icosahedron faces split into k^2 triangles: 20 k^2 triangles).
#include <functional>
#include <string>
#include <vector>

#include "pb/shapegen/sphere.hpp"
#include "pb/shapegen/tri_mesh.hpp"

namespace pb::shapegen {

/// Geodesic sphere with each direction d mapped to surface(d).
TriMesh make_geodesic_surface(int target_triangles,
                              const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& surface);
TriMesh make_box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
TriMesh make_tetrahedron_mesh(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c, const Eigen::Vector3d& d);
TriMesh make_ellipsoid_mesh(const Eigen::Vector3d& semi_axes, int target_triangles);
/// Capsule along x: segment [-half_length, half_length], radius r.
TriMesh make_capsule_mesh(double radius, double half_length, int target_triangles);
/// Union of balls, all centres inside the first ball (so the union is star-shaped about
/// the first centre).
TriMesh make_ball_union_mesh(const std::vector<Sphere>& balls, int target_triangles);

/// The project's named test grains: "ellipsoid", "bumpy", "peanut", "agglomerate" (plus
/// "sphere", "box", "capsule", "tetrahedron"). Throws pb::Error for unknown names.
TriMesh make_test_grain(const std::string& kind, int target_triangles = 60000);
/// The balls the "agglomerate" grain is made of (mm).
std::vector<Sphere> agglomerate_balls();
const std::vector<std::string>& test_grain_names();

}  // namespace pb::shapegen
