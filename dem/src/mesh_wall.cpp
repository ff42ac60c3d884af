#include "mesh_wall.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace pb::dem {

ClosestPoint closest_point_on_triangle(const TriMesh& mesh, int f, const Eigen::Vector3d& p) {
  const auto& t = mesh.faces[f];
  const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
  auto vertex = [&](int k) {
    return ClosestPoint{mesh.vertices[t[k]], ClosestPoint::Feature::vertex, t[k], -1};
  };
  auto edge = [&](int i, int j, const Eigen::Vector3d& q) {
    return ClosestPoint{q, ClosestPoint::Feature::edge, std::min(t[i], t[j]), std::max(t[i], t[j])};
  };
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return vertex(0);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return vertex(1);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return edge(0, 1, a + d1 / (d1 - d3) * ab);
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return vertex(2);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return edge(0, 2, a + d2 / (d2 - d6) * ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return edge(1, 2, b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b));
  const double denom = 1.0 / (va + vb + vc);
  return ClosestPoint{a + ab * (vb * denom) + ac * (vc * denom), ClosestPoint::Feature::face, -1, -1};
}

int TriangleGrid::clamp_cell(double x, int d) const {
  return std::clamp(static_cast<int>(std::floor((x - lo_[d]) / cell_)), 0, n_[d] - 1);
}

TriangleGrid::TriangleGrid(const TriMesh& mesh, double cell) {
  Eigen::Vector3d lo, hi;
  mesh_bounds(mesh, lo, hi);
  const double ext = (hi - lo).maxCoeff();
  cell_ = std::max(cell, ext / 256.0);  // bound the grid size for huge walls
  lo_ = lo - Eigen::Vector3d::Constant(1e-9 + 1e-9 * ext);
  for (int d = 0; d < 3; ++d) n_[d] = std::max(1, static_cast<int>(std::ceil((hi[d] - lo_[d]) / cell_)) + 1);
  const std::size_t cells = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
  std::vector<std::vector<int>> bins(cells);
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    Eigen::Vector3d a = mesh.vertices[mesh.faces[f][0]], b = a;
    for (int k = 1; k < 3; ++k) {
      a = a.cwiseMin(mesh.vertices[mesh.faces[f][k]]);
      b = b.cwiseMax(mesh.vertices[mesh.faces[f][k]]);
    }
    // Only the cells of the bounding box that the triangle comes near (its distance from
    // the cell centre within the half diagonal): a long slanted facet (a funnel's) would
    // otherwise sit in every cell of its box and be tested by every sphere there.
    const double half_diagonal = 0.5 * std::sqrt(3.0) * cell_;
    for (int z = clamp_cell(a.z(), 2); z <= clamp_cell(b.z(), 2); ++z)
      for (int y = clamp_cell(a.y(), 1); y <= clamp_cell(b.y(), 1); ++y)
        for (int x = clamp_cell(a.x(), 0); x <= clamp_cell(b.x(), 0); ++x) {
          const Eigen::Vector3d centre = lo_ + cell_ * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
          if ((closest_point_on_triangle(mesh, f, centre).point - centre).norm() <= half_diagonal * (1 + 1e-9))
            bins[x + n_[0] * (y + static_cast<std::size_t>(n_[1]) * z)].push_back(f);
        }
  }
  start_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] = start_[c] + static_cast<int>(bins[c].size());
  items_.reserve(start_.back());
  for (auto& b : bins) items_.insert(items_.end(), b.begin(), b.end());
}

void TriangleGrid::query(const Eigen::Vector3d& p, double reach, std::vector<int>& out) const {
  out.clear();
  if (n_[0] == 0) return;
  int lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    if (p[d] + reach < lo_[d] || p[d] - reach > lo_[d] + n_[d] * cell_) return;
    lo[d] = clamp_cell(p[d] - reach, d);
    hi[d] = clamp_cell(p[d] + reach, d);
  }
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int x = lo[0]; x <= hi[0]; ++x) {
        const std::size_t c = x + n_[0] * (y + static_cast<std::size_t>(n_[1]) * z);
        out.insert(out.end(), items_.begin() + start_[c], items_.begin() + start_[c + 1]);
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void resolve_mesh_touches(const TriMesh& mesh, const Eigen::Vector3d& p, std::vector<MeshTouch>& touches) {
  using F = ClosestPoint::Feature;
  constexpr double kSamePatch = 0.906;  // cos 25°
  auto has_vertex = [&](int tri, int v) {
    const auto& t = mesh.faces[tri];
    return t[0] == v || t[1] == v || t[2] == v;
  };
  auto normal = [&](const MeshTouch& t) -> Eigen::Vector3d { return (p - t.cp.point) / t.distance; };
  // Deepest first; faces before edges before vertices at equal depth.
  std::sort(touches.begin(), touches.end(), [](const MeshTouch& a, const MeshTouch& b) {
    if (a.distance != b.distance) return a.distance < b.distance;
    if (a.cp.feature != b.cp.feature) return a.cp.feature < b.cp.feature;
    return a.triangle < b.triangle;
  });
  std::vector<int> face_triangles;  // every face-touched triangle
  for (const auto& t : touches)
    if (t.cp.feature == F::face) face_triangles.push_back(t.triangle);
  std::vector<MeshTouch> kept;
  for (const auto& t : touches) {
    bool drop = false;
    if (t.cp.feature == F::edge) {
      for (int tri : face_triangles) drop = drop || (has_vertex(tri, t.cp.v0) && has_vertex(tri, t.cp.v1));
      for (const auto& k : kept) drop = drop || (k.cp.feature == F::edge && k.cp.v0 == t.cp.v0 && k.cp.v1 == t.cp.v1);
    } else if (t.cp.feature == F::vertex) {
      for (int tri : face_triangles) drop = drop || has_vertex(tri, t.cp.v0);
      for (const auto& k : kept)
        drop = drop || (k.cp.feature == F::edge && (k.cp.v0 == t.cp.v0 || k.cp.v1 == t.cp.v0)) ||
               (k.cp.feature == F::vertex && k.cp.v0 == t.cp.v0);
    }
    if (drop) continue;
    const Eigen::Vector3d n = normal(t);
    for (const auto& k : kept) drop = drop || n.dot(normal(k)) > kSamePatch;
    if (!drop) kept.push_back(t);
  }
  std::sort(kept.begin(), kept.end(), [](const MeshTouch& a, const MeshTouch& b) { return a.triangle < b.triangle; });
  touches.swap(kept);
}

}  // namespace pb::dem
