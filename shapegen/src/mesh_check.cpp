// CGAL translation unit: mesh validation and repair (Polygon Mesh Processing).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <fmt/format.h>

#include <map>
#include <set>

#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/shapegen/mass_properties.hpp"
#include "pb/shapegen/mesh_io.hpp"

namespace pb::shapegen {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;
using Polygon = std::vector<std::size_t>;

bool same_cycle(const Polygon& a, const std::array<int, 3>& b) {
  for (int s = 0; s < 3; ++s)
    if (a[0] == static_cast<std::size_t>(b[s]) && a[1] == static_cast<std::size_t>(b[(s + 1) % 3]) &&
        a[2] == static_cast<std::size_t>(b[(s + 2) % 3]))
      return true;
  return false;
}

struct EdgeCounts {
  int border = 0;
  int non_manifold = 0;
};

EdgeCounts count_edges(const std::vector<Polygon>& polys) {
  std::map<std::pair<std::size_t, std::size_t>, int> uses;
  for (const auto& p : polys)
    for (int k = 0; k < 3; ++k) {
      auto a = p[k], b = p[(k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  EdgeCounts c;
  for (const auto& [e, n] : uses) {
    if (n == 1) ++c.border;
    if (n > 2) ++c.non_manifold;
  }
  return c;
}

}  // namespace

void validate_mesh(TriMesh& mesh, const std::string& name, const MeshLoadOptions& options,
                   MeshReport& report) {
  std::vector<Point> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<Polygon> polys;
  polys.reserve(mesh.faces.size());
  int degenerate = 0;
  for (const auto& f : mesh.faces) {
    const bool repeated = f[0] == f[1] || f[1] == f[2] || f[0] == f[2];
    if (repeated || CGAL::collinear(points[f[0]], points[f[1]], points[f[2]])) {
      ++degenerate;
      if (repeated) continue;  // no geometry at all: drop outright
    }
    polys.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  }
  if (degenerate > 0 && !options.repair)
    throw Error(fmt::format("shape: '{}' has {} degenerate (zero-area) faces; use --repair to "
                            "remove them",
                            name, degenerate));
  const EdgeCounts edges = count_edges(polys);
  if (edges.non_manifold > 0)
    throw Error(fmt::format("shape: '{}' is not manifold ({} edges shared by more than two "
                            "faces); fix the mesh in the scanning software",
                            name, edges.non_manifold));
  if (edges.border > 0 && !options.repair)
    throw Error(fmt::format("shape: '{}' is not closed ({} border edges); use --repair to fill "
                            "holes",
                            name, edges.border));

  if (!PMP::orient_polygon_soup(points, polys))
    report.warnings.push_back("non-manifold vertices were split while orienting the faces");
  Mesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polys, sm);

  if (options.repair) {
    const auto before = sm.number_of_faces();
    PMP::remove_degenerate_faces(sm);
    sm.collect_garbage();
    report.removed_degenerate_faces =
        degenerate + static_cast<int>(before) - static_cast<int>(sm.number_of_faces());
    std::vector<Mesh::Halfedge_index> borders;
    for (auto h : sm.halfedges())
      if (sm.is_border(h)) borders.push_back(h);
    std::set<Mesh::Halfedge_index> done;
    for (auto h : borders) {
      if (done.count(h) || !sm.is_border(h)) continue;
      for (auto g : CGAL::halfedges_around_face(h, sm)) done.insert(g);
      std::vector<Mesh::Face_index> patch;
      PMP::triangulate_hole(sm, h, std::back_inserter(patch));
      ++report.filled_holes;
    }
    if (!CGAL::is_closed(sm))
      throw Error(fmt::format("shape: '{}' could not be closed by hole filling", name));
    if (report.filled_holes > 0 || report.removed_degenerate_faces > 0)
      report.warnings.push_back(fmt::format("repaired: filled {} holes, removed {} degenerate faces",
                                            report.filled_holes, report.removed_degenerate_faces));
  }

  const bool was_outward = PMP::is_outward_oriented(sm);
  PMP::orient_to_bound_a_volume(sm);
  sm.collect_garbage();

  TriMesh out;
  out.vertices.reserve(sm.number_of_vertices());
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++ % 3] = static_cast<int>(v);
    out.faces.push_back(t);
  }
  if (!options.repair) {
    int flipped = 0;
    for (std::size_t f = 0; f < out.faces.size() && f < mesh.faces.size(); ++f) {
      const Polygon in{std::size_t(mesh.faces[f][0]), std::size_t(mesh.faces[f][1]),
                       std::size_t(mesh.faces[f][2])};
      if (!same_cycle(in, out.faces[f])) ++flipped;
    }
    report.reoriented_faces = flipped;
  } else if (!was_outward) {
    report.reoriented_faces = static_cast<int>(out.faces.size());
  }
  if (report.reoriented_faces > 0)
    report.warnings.push_back(
        fmt::format("re-oriented {} faces to a consistent outward orientation", report.reoriented_faces));

  if (options.check_self_intersection && PMP::does_self_intersect(sm)) {
    report.self_intersecting = true;
    report.warnings.push_back("the surface intersects itself; volumes may be inaccurate");
  }

  Eigen::Vector3d lo, hi;
  mesh_bounds(out, lo, hi);
  const double diag = (hi - lo).norm();
  const double volume = mesh_mass_properties(out).volume;
  if (!(volume > 1e-9 * diag * diag * diag))
    throw Error(fmt::format("shape: '{}' encloses zero volume (flat or empty surface)", name));
  mesh = std::move(out);
  for (const auto& w : report.warnings) log::warn("'{}': {}", name, w);
}

TriMesh load_mesh(const std::filesystem::path& path, const MeshLoadOptions& options,
                  MeshReport* report) {
  MeshReport local;
  MeshReport& r = report ? *report : local;
  TriMesh mesh = read_mesh_file(path, options.metres_per_unit, "shape");
  r.input_vertices = static_cast<int>(mesh.vertices.size());
  r.input_faces = static_cast<int>(mesh.faces.size());
  validate_mesh(mesh, path.string(), options, r);
  return mesh;
}

}  // namespace pb::shapegen
