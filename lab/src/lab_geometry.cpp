#include "pb/lab/lab_geometry.hpp"

#include <cmath>
#include <numbers>

namespace pb::lab {
namespace {

/// A ring band between two circles (z0, r0) and (z1, r1) about the axis.
void add_band(TriMesh& m, const Eigen::Vector2d& axis, int n, double z0, double r0, double z1, double r1) {
  const int base = static_cast<int>(m.vertices.size());
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    m.vertices.emplace_back(axis.x() + r0 * std::cos(a), axis.y() + r0 * std::sin(a), z0);
    m.vertices.emplace_back(axis.x() + r1 * std::cos(a), axis.y() + r1 * std::sin(a), z1);
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.faces.push_back({base + 2 * i, base + 2 * j, base + 2 * j + 1});
    m.faces.push_back({base + 2 * i, base + 2 * j + 1, base + 2 * i + 1});
  }
}

}  // namespace

double FunnelSpec::cone_height() const {
  return 0.5 * (top_diameter - outlet_diameter) / std::tan(half_angle_deg * std::numbers::pi / 180.0);
}

double FunnelSpec::radius_at(double z) const {
  const double z_cone = outlet_height + stem_length;
  if (z <= z_cone) return 0.5 * outlet_diameter;
  return 0.5 * outlet_diameter + (z - z_cone) * std::tan(half_angle_deg * std::numbers::pi / 180.0);
}

TriMesh funnel_mesh(const FunnelSpec& f) {
  TriMesh m;
  const double z_cone = f.outlet_height + f.stem_length;
  add_band(m, f.axis, f.segments, f.outlet_height, 0.5 * f.outlet_diameter, z_cone, 0.5 * f.outlet_diameter);
  add_band(m, f.axis, f.segments, z_cone, 0.5 * f.outlet_diameter, f.top_z(), 0.5 * f.top_diameter);
  return m;
}

TriMesh open_box_mesh(const BoxSpec& b) {
  TriMesh m;
  const Eigen::Vector3d X(b.width, 0, 0), Y(0, b.depth, 0), Z(0, 0, b.height), O = Eigen::Vector3d::Zero();
  append_mesh(m, rectangle_mesh(O, Y, X));            // floor, normal +z
  append_mesh(m, rectangle_mesh(O, X, Z));            // front (y = 0)
  append_mesh(m, rectangle_mesh(O + Y, Z, X));        // back (y = d)
  append_mesh(m, rectangle_mesh(O, Z, Y));            // left (x = 0)
  append_mesh(m, rectangle_mesh(O + X, Y, Z));        // right (x = w)
  return m;
}

}  // namespace pb::lab
