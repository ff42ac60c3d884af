// CGAL translation unit: 3D Delaunay triangulation of surface samples; its dual Voronoi
// vertices give the inner poles.
#include "pb/shapegen/medial_axis.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "surface_sampling.hpp"

namespace pb::shapegen {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
using Point = K::Point_3;
constexpr double kMinCellQuality = 1e-3;
}  // namespace

std::vector<Sphere> medial_axis_balls(const TriMesh& mesh, const MeshQuery& query,
                                      const MedialOptions& options) {
  // Vertices where the mesh has enough of them; else top up with points on the faces.
  auto samples = sample_vertices(mesh, options.surface_samples, options.seed);
  if (static_cast<int>(samples.size()) < options.surface_samples) {
    const auto extra = sample_surface(mesh, options.surface_samples - static_cast<int>(samples.size()), options.seed);
    samples.insert(samples.end(), extra.begin(), extra.end());
  }
  std::vector<std::pair<Point, int>> pts;
  pts.reserve(samples.size());
  for (int i = 0; i < static_cast<int>(samples.size()); ++i) {
    const auto& p = samples[i].point;
    pts.emplace_back(Point(p.x(), p.y(), p.z()), i);
  }
  Delaunay dt(pts.begin(), pts.end());

  // Inner pole of sample s: the circumcentre of an incident cell farthest from s on the
  // side opposite the outward normal.
  std::unordered_map<Delaunay::Cell_handle, Eigen::Vector3d> centre_of;
  std::vector<Delaunay::Cell_handle> pole_cells;
  std::vector<int> pole_sample;  // the sample that found the pole: a closest-point hint
  std::unordered_set<Delaunay::Cell_handle> seen;
  std::vector<Delaunay::Cell_handle> cells;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    const auto& smp = samples[v->info()];
    cells.clear();
    dt.incident_cells(v, std::back_inserter(cells));
    double best = -1.0;
    Delaunay::Cell_handle best_cell;
    for (auto c : cells) {
      if (dt.is_infinite(c)) continue;
      auto it = centre_of.find(c);
      if (it == centre_of.end()) {
        const Point& p0 = c->vertex(0)->point();
        const Point& p1 = c->vertex(1)->point();
        const Point& p2 = c->vertex(2)->point();
        const Point& p3 = c->vertex(3)->point();
        // A flat cell (four nearly co-circular samples, e.g. a ring on a cylinder) has no
        // stable circumcentre: anything on the circle's axis solves the equations. Skip
        // cells whose shape quality 6√2·V/L³ (1 for a regular tetrahedron) is tiny.
        double l2 = 0.0;
        const Point* q[4] = {&p0, &p1, &p2, &p3};
        for (int a = 0; a < 4; ++a)
          for (int b = a + 1; b < 4; ++b) l2 = std::max(l2, CGAL::squared_distance(*q[a], *q[b]));
        const double vol = std::abs(CGAL::volume(p0, p1, p2, p3));
        const bool flat = 6.0 * std::sqrt(2.0) * vol < kMinCellQuality * l2 * std::sqrt(l2);
        Eigen::Vector3d centre = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
        if (!flat) {
          const Point cc = CGAL::circumcenter(p0, p1, p2, p3);
          centre = Eigen::Vector3d(cc.x(), cc.y(), cc.z());
        }
        it = centre_of.emplace(c, centre).first;
      }
      if (!it->second.allFinite()) continue;
      const Eigen::Vector3d d = it->second - smp.point;
      if (d.dot(smp.normal) >= 0.0) continue;
      const double dist = d.squaredNorm();
      if (dist > best) {
        best = dist;
        best_cell = c;
      }
    }
    // First-seen order (vertex order) keeps runs deterministic; addresses are not.
    if (best > 0.0 && seen.insert(best_cell).second) {
      pole_cells.push_back(best_cell);
      pole_sample.push_back(v->info());
    }
  }

  const double ext = (query.hi() - query.lo()).maxCoeff();
  std::vector<Sphere> balls(pole_cells.size());
  std::vector<char> keep(pole_cells.size(), 0);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < pole_cells.size(); ++i) {
    const Eigen::Vector3d c = centre_of.at(pole_cells[i]);
    if (!query.inside(c)) continue;
    // The pole's Voronoi ball is empty of samples: its radius is the distance to the nearest
    // sample, which exceeds the distance to the surface by O(spacing²/r) only. (An exact
    // AABB distance from deep inside touches most of the surface and costs ~1 ms each.)
    const double r = (c - samples[pole_sample[i]].point).norm();
    if (r < 1e-3 * ext) continue;
    balls[i] = Sphere{c, r};
    keep[i] = 1;
  }
  std::vector<Sphere> out;
  for (std::size_t i = 0; i < balls.size(); ++i)
    if (keep[i]) out.push_back(balls[i]);
  std::stable_sort(out.begin(), out.end(),
                   [](const Sphere& a, const Sphere& b) { return a.radius > b.radius; });
  return out;
}

}  // namespace pb::shapegen
