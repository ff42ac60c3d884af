#pragma once
// The steps of clump generation, each in its own file; ClumpBuilder chains them.
#include <algorithm>
#include <cmath>
#include <vector>

#include "pb/shapegen/clump_builder.hpp"
#include "pb/shapegen/mesh_query.hpp"
#include "pb/shapegen/solid_grid.hpp"

namespace pb::shapegen {

/// Calls fn(index, cell_centre) for every cell whose centre lies within `s` grown by `grow`.
template <class Fn>
void for_cells_in_ball(const SolidGrid& g, const Sphere& s, double grow, Fn&& fn) {
  const double R = s.radius + grow, R2 = R * R;
  int lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::max(0, static_cast<int>(std::floor((s.centre[d] - R - g.origin[d]) / g.h - 0.5)));
    hi[d] = std::min(g.n[d] - 1, static_cast<int>(std::ceil((s.centre[d] + R - g.origin[d]) / g.h - 0.5)));
  }
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i)
        if (const Eigen::Vector3d p = g.centre(i, j, k); (p - s.centre).squaredNorm() <= R2)
          fn(g.index(i, j, k), p);
}

/// Greedy maximum coverage (greedy_cover.cpp): indices of up to n_max candidates, each the
/// one covering the most solid cells not yet covered (lazy evaluation; coverage is
/// submodular). Candidates that add nothing are appended by decreasing radius.
std::vector<int> greedy_cover_order(const std::vector<Sphere>& candidates, const SolidGrid& grid,
                                    int n_max);

/// NLopt refinement (sphere_refine.cpp) of centres and radii: maximises a smoothed IoU
/// with the solid on `grid`, with penalties on volume and centroid mismatch.
std::vector<Sphere> refine_spheres(const std::vector<Sphere>& initial, const SolidGrid& grid,
                                   const MassProperties& target, double d_v, int max_evaluations);

/// Scales radii and translates so the union's volume and centroid equal the target's
/// (clump_builder.cpp).
void match_volume_and_centroid(std::vector<Sphere>& spheres, const MassProperties& target,
                               int union_cells);

/// Mark, per grid cell, whether its centre lies in the union of spheres.
std::vector<char> union_occupancy(const std::vector<Sphere>& spheres, const SolidGrid& grid);

/// Intersection over union of the spheres' union and the solid, counted at cell centres.
double grid_iou(const std::vector<Sphere>& spheres, const SolidGrid& solid);

/// Quality of a clump against the mesh (clump_quality.cpp). `solid` is a supersample-1 grid
/// (fill 0/1 at cell centres).
ClumpQuality evaluate_quality(const std::vector<Sphere>& spheres, const MassProperties& clump,
                              const MassProperties& mesh, double d_v, const SolidGrid& solid,
                              const MeshQuery& query, const TriMesh& tri_mesh);

}  // namespace pb::shapegen
