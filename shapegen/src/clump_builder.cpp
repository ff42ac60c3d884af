#include "pb/shapegen/clump_builder.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "clump_steps.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/sphere.hpp"
#include "pb/shapegen/medial_axis.hpp"

namespace pb::shapegen {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void ClumpOptions::check() const {
  require(surface_samples >= 100, fmt::format("shape: surface samples must be >= 100 (got {})", surface_samples));
  require(grid_cells >= 16 && grid_cells <= 512,
          fmt::format("shape: optimisation grid must have 16..512 cells (got {})", grid_cells));
  require(quality_cells >= 16 && quality_cells <= 1024,
          fmt::format("shape: quality grid must have 16..1024 cells (got {})", quality_cells));
  require(max_evaluations >= 0, "shape: max evaluations must be >= 0");
  require(union_cells >= 8 && union_cells <= 400,
          fmt::format("shape: union quadrature must have 8..400 cells per diameter (got {})", union_cells));
}

void match_volume_and_centroid(std::vector<Sphere>& spheres, const MassProperties& target,
                               int union_cells) {
  // Radii scale k: V(k) ≈ k³ V(1); a few fixed-point steps converge to 1e-6.
  for (int it = 0; it < 8; ++it) {
    const double v = sphere_union_mass_properties(spheres, union_cells).volume;
    const double k = std::cbrt(target.volume / v);
    for (auto& s : spheres) s.radius *= k;
    if (std::abs(k - 1.0) < 1e-6) break;
  }
  const Eigen::Vector3d shift = target.centroid - sphere_union_mass_properties(spheres, union_cells).centroid;
  for (auto& s : spheres) s.centre += shift;
}

struct ClumpBuilder::Impl {
  TriMesh mesh;
  ClumpOptions options;
  MassProperties props;
  double d_v = 0.0;
  std::unique_ptr<MeshQuery> query;
  SolidGrid opt_grid, quality_grid;
  std::vector<Sphere> candidates;
  std::vector<int> order;
  double setup_seconds = 0.0;
  std::map<int, Clump> cache;

  const std::vector<int>& order_for(int n) {
    if (static_cast<int>(order.size()) < n) order = greedy_cover_order(candidates, opt_grid, n);
    return order;
  }
};

ClumpBuilder::ClumpBuilder(const TriMesh& mesh, const ClumpOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.check();
  const auto t0 = std::chrono::steady_clock::now();
  auto& m = *impl_;
  m.mesh = mesh;
  m.options = options;
  m.props = mesh_mass_properties(mesh);
  m.d_v = shapegen::equivalent_diameter(m.props.volume);
  m.query = std::make_unique<MeshQuery>(mesh);
  log::debug("shape: AABB tree {:.2f} s", seconds_since(t0));
  m.opt_grid = voxelize(*m.query, options.grid_cells, 0.12, 2);
  m.quality_grid = voxelize(*m.query, options.quality_cells, 0.12, 1);
  log::debug("shape: voxel grids {:.2f} s", seconds_since(t0));
  m.candidates = medial_axis_balls(mesh, *m.query, MedialOptions{options.surface_samples, options.seed});
  log::debug("shape: medial axis {:.2f} s", seconds_since(t0));
  if (m.candidates.empty())
    throw Error("shape: no interior medial balls found (is the mesh closed and outward-oriented?)");
  m.setup_seconds = seconds_since(t0);
  log::debug("shape: {} medial candidates, set-up {:.2f} s", m.candidates.size(), m.setup_seconds);
}

ClumpBuilder::~ClumpBuilder() = default;

const MassProperties& ClumpBuilder::mesh_properties() const { return impl_->props; }
double ClumpBuilder::equivalent_diameter() const { return impl_->d_v; }
std::size_t ClumpBuilder::candidate_count() const { return impl_->candidates.size(); }
double ClumpBuilder::setup_seconds() const { return impl_->setup_seconds; }

Clump ClumpBuilder::build(int n) {
  require(n >= 1, fmt::format("shape: --spheres must be at least 1 (got {})", n));
  auto& m = *impl_;
  if (auto it = m.cache.find(n); it != m.cache.end()) return it->second;
  const auto t0 = std::chrono::steady_clock::now();
  const auto& order = m.order_for(n);
  std::vector<Sphere> spheres;
  for (int i = 0; i < n && i < static_cast<int>(order.size()); ++i) spheres.push_back(m.candidates[order[i]]);
  // Fewer distinct candidates than n: split the largest sphere's role with shrunken copies.
  for (int i = 0; static_cast<int>(spheres.size()) < n; ++i) {
    Sphere s = spheres[i % spheres.size()];
    s.radius *= 0.7;
    s.centre += 0.1 * s.radius * Eigen::Vector3d(std::cos(i), std::sin(i), 0.5);
    spheres.push_back(s);
  }
  auto finish = [&](std::vector<Sphere> s) {
    if (m.options.match_volume) match_volume_and_centroid(s, m.props, m.options.union_cells);
    return s;
  };
  if (m.options.refine) {
    // The smoothed objective can disagree with the true IoU near its optimum; keep the
    // refinement only where it beats the greedy start on the quality grid.
    auto refined = finish(refine_spheres(spheres, m.opt_grid, m.props, m.d_v, m.options.max_evaluations));
    spheres = finish(std::move(spheres));
    if (grid_iou(refined, m.quality_grid) > grid_iou(spheres, m.quality_grid)) spheres = std::move(refined);
  } else {
    spheres = finish(std::move(spheres));
  }
  // The padding copies and the refinement can leave a sphere inside another: no shape, and
  // in DEM doubled contacts (the reader drops them too).
  if (const std::size_t buried = remove_buried_spheres(spheres))
    log::warn("shape: N={}: {} spheres ended inside others and are left out ({} distinct)", n, buried, spheres.size());
  Clump c;
  c.spheres = std::move(spheres);
  c.properties = sphere_union_mass_properties(c.spheres, m.options.union_cells);
  c.sphere_volume_sum = sphere_volume_sum(c.spheres);
  c.quality = evaluate_quality(c.spheres, c.properties, m.props, m.d_v, m.quality_grid, *m.query, m.mesh);
  c.seconds = seconds_since(t0);
  log::debug("shape: N={} IoU={:.4f} ({:.2f} s)", n, c.quality.iou, c.seconds);
  m.cache.emplace(n, c);
  return c;
}

Clump ClumpBuilder::build_for_iou(double target, int max_n) {
  require(target > 0.0 && target < 1.0, fmt::format("shape: --target-iou must be in (0, 1) (got {})", target));
  require(max_n >= 1, "shape: --max-spheres must be at least 1");
  // Doubling, then bisection between the last miss and the first hit; one progress line per try.
  int lo = 0, hi = -1;
  auto reaches = [&](int n) {
    const Clump c = build(n);
    log::info("shape: target IoU {}: N = {} gives {:.4f} in {:.2f} s ({})", target, n, c.quality.iou, c.seconds,
              hi < 0 ? fmt::format("doubling, up to {}", max_n) : fmt::format("bisecting {}..{}", lo, hi));
    return c.quality.iou >= target;
  };
  for (int n = 1;; n = std::min(2 * n, max_n)) {
    if (reaches(n)) {
      hi = n;
      break;
    }
    lo = n;
    if (n >= max_n) break;
  }
  if (hi < 0) {
    log::warn("shape: IoU {} not reached with up to {} spheres", target, max_n);
    int best = 1;
    for (const auto& [n, c] : impl_->cache) if (c.quality.iou > impl_->cache.at(best).quality.iou) best = n;
    return impl_->cache.at(best);
  }
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (reaches(mid)) hi = mid; else lo = mid;
  }
  return build(hi);
}

}  // namespace pb::shapegen
