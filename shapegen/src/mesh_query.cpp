// CGAL translation unit: AABB tree over the mesh triangles.
#include "pb/shapegen/mesh_query.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <iterator>

namespace pb::shapegen {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Segment = K::Segment_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
}  // namespace

struct MeshQuery::Impl {
  std::vector<Triangle> triangles;
  Tree tree;
  double z_lo = 0, z_hi = 0, nudge = 0;
};

MeshQuery::MeshQuery(const TriMesh& mesh) : impl_(std::make_unique<Impl>()) {
  mesh_bounds(mesh, lo_, hi_);
  auto& t = impl_->triangles;
  t.reserve(mesh.faces.size());
  auto P = [&](int i) {
    const auto& v = mesh.vertices[i];
    return Point(v.x(), v.y(), v.z());
  };
  for (const auto& f : mesh.faces) t.emplace_back(P(f[0]), P(f[1]), P(f[2]));
  impl_->tree.insert(t.begin(), t.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  const double ext = (hi_ - lo_).maxCoeff();
  impl_->z_lo = lo_.z() - 0.01 * ext - 1e-12;
  impl_->z_hi = hi_.z() + 0.01 * ext + 1e-12;
  impl_->nudge = 1e-7 * ext;
}

MeshQuery::~MeshQuery() = default;

double MeshQuery::distance(const Eigen::Vector3d& p) const {
  return std::sqrt(impl_->tree.squared_distance(Point(p.x(), p.y(), p.z())));
}

std::vector<double> MeshQuery::z_crossings(double x, double y) const {
  std::vector<double> z;
  // Golden-ratio offsets: a line through an edge or vertex (double hit) is moved slightly.
  for (int attempt = 0; attempt < 8; ++attempt) {
    const double dx = attempt * 0.618034 * impl_->nudge, dy = attempt * 0.381966 * impl_->nudge;
    const Segment s(Point(x + dx, y + dy, impl_->z_lo), Point(x + dx, y + dy, impl_->z_hi));
    using Hit = Tree::Intersection_and_primitive_id<Segment>::Type;
    std::vector<Hit> hits;
    impl_->tree.all_intersections(s, std::back_inserter(hits));
    z.clear();
    bool clean = true;
    for (const auto& h : hits) {
      if (const Point* p = boost::get<Point>(&h.first)) {
        z.push_back(p->z());
      } else {
        clean = false;  // the line lies in a triangle's plane
        break;
      }
    }
    if (!clean) continue;
    std::sort(z.begin(), z.end());
    // Two hits at (nearly) the same height on a shared edge: nudge and retry.
    bool dup = false;
    for (std::size_t i = 1; i < z.size(); ++i)
      if (z[i] - z[i - 1] < 1e-3 * impl_->nudge) dup = true;
    if (!dup && z.size() % 2 == 0) return z;
  }
  z.clear();
  return z;
}

bool MeshQuery::inside(const Eigen::Vector3d& p) const {
  const auto z = z_crossings(p.x(), p.y());
  const auto above = std::upper_bound(z.begin(), z.end(), p.z());
  return (std::distance(above, z.end()) % 2) == 1;
}

}  // namespace pb::shapegen
