#include "pb/dem/wall_geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pb/core/point_cloud_vtp.hpp"

namespace pb::dem {
namespace {

/// The polygon where plane (p, n) cuts the box, fan-triangulated.
TriMesh plane_in_box(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::AlignedBox3d& box) {
  TriMesh m;
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d c[2] = {box.min(), box.max()};
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {  // the 4 edges along `axis`
        Eigen::Vector3d a, b;
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        a[axis] = c[0][axis], b[axis] = c[1][axis];
        a[u] = b[u] = c[i][u];
        a[v] = b[v] = c[j][v];
        const double da = n.dot(a - p), db = n.dot(b - p);
        if ((da < 0) != (db < 0) && da != db) pts.push_back(a + (b - a) * (da / (da - db)));
      }
  if (pts.size() < 3) return m;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& q : pts) centre += q;
  centre /= static_cast<double>(pts.size());
  const Eigen::Vector3d e1 = (pts[0] - centre).normalized(), e2 = n.normalized().cross(e1);
  std::sort(pts.begin(), pts.end(), [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2((a - centre).dot(e2), (a - centre).dot(e1)) < std::atan2((b - centre).dot(e2), (b - centre).dot(e1));
  });
  m.vertices = pts;
  for (int k = 1; k + 1 < static_cast<int>(pts.size()); ++k) m.faces.push_back({0, k, k + 1});
  return m;
}

/// The cylinder's tube over the part of its axis that the box spans.
TriMesh cylinder_in_box(const Wall& w, const Eigen::AlignedBox3d& box) {
  const Eigen::Vector3d a = w.normal.normalized();
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < 8; ++k) {
    const double t = a.dot(box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)) - w.point);
    lo = std::min(lo, t), hi = std::max(hi, t);
  }
  const Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
  constexpr int kSegments = 64;
  TriMesh m;
  for (int s = 0; s < kSegments; ++s) {
    const double phi = 2 * std::numbers::pi * s / kSegments;
    const Eigen::Vector3d r = w.radius * (std::cos(phi) * u + std::sin(phi) * v);
    m.vertices.push_back(w.point + lo * a + r);
    m.vertices.push_back(w.point + hi * a + r);
  }
  for (int s = 0; s < kSegments; ++s) {
    const int i = 2 * s, j = 2 * ((s + 1) % kSegments);
    m.faces.push_back({i, j, i + 1});
    m.faces.push_back({j, j + 1, i + 1});
  }
  return m;
}

TriMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriMesh m;
  const Eigen::Vector3d d = hi - lo;
  append_mesh(m, rectangle_mesh(lo, {d.x(), 0, 0}, {0, d.y(), 0}));
  append_mesh(m, rectangle_mesh({lo.x(), lo.y(), hi.z()}, {d.x(), 0, 0}, {0, d.y(), 0}));
  append_mesh(m, rectangle_mesh(lo, {d.x(), 0, 0}, {0, 0, d.z()}));
  append_mesh(m, rectangle_mesh({lo.x(), hi.y(), lo.z()}, {d.x(), 0, 0}, {0, 0, d.z()}));
  append_mesh(m, rectangle_mesh(lo, {0, d.y(), 0}, {0, 0, d.z()}));
  append_mesh(m, rectangle_mesh({hi.x(), lo.y(), lo.z()}, {0, d.y(), 0}, {0, 0, d.z()}));
  return m;
}

}  // namespace

Eigen::AlignedBox3d scene_extent(const Scenario& s) {
  if (s.domain) return *s.domain;
  Eigen::AlignedBox3d box;
  for (const auto& w : s.walls) {
    if (w.kind == Wall::Kind::box) box.extend(w.min), box.extend(w.max);
    if (w.kind == Wall::Kind::mesh)
      for (const auto& v : w.mesh.vertices) box.extend(v);
  }
  for (const auto& p : s.particles) box.extend(p.position);
  for (const auto& f : s.factories) box.extend(f.region_min), box.extend(f.region_max);
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  const Eigen::Vector3d pad = (box.sizes() * 0.05).cwiseMax(0.5e-3);
  return {box.min() - pad, box.max() + pad};
}

TriMesh wall_surface(const Wall& w, const Eigen::AlignedBox3d& extent) {
  switch (w.kind) {
    case Wall::Kind::plane: return plane_in_box(w.point, w.normal, extent);
    case Wall::Kind::cylinder: return cylinder_in_box(w, extent);
    case Wall::Kind::box: return box_mesh(w.min, w.max);
    case Wall::Kind::mesh: return w.mesh;
  }
  return {};
}

bool walls_move(const Scenario& s) {
  return std::any_of(s.walls.begin(), s.walls.end(), [](const Wall& w) { return w.motion.moves(); });
}

void write_walls_vtp(const std::filesystem::path& path, const Simulation& sim) {
  const Scenario& s = sim.scenario();
  const Eigen::AlignedBox3d extent = scene_extent(s);
  Surface out;
  std::vector<int> index;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < s.walls.size(); ++k) {
    TriMesh m = wall_surface(s.walls[k], extent);
    const Eigen::Isometry3d pose = s.walls[k].motion.pose(sim.time());
    for (auto& v : m.vertices) v = pose * v;
    index.insert(index.end(), m.faces.size(), static_cast<int>(k));
    append_mesh(out.mesh, m);
    names.push_back(s.walls[k].name.empty() ? fmt::format("wall {}", k) : s.walls[k].name);
  }
  out.cell_integers = {{"wall", index}};
  out.field_strings = {{"wall_names", names}};
  write_surface_vtp(path, out);
}

}  // namespace pb::dem
