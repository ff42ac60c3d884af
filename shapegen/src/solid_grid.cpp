#include "pb/shapegen/solid_grid.hpp"

#include <algorithm>
#include <cmath>

namespace pb::shapegen {

double SolidGrid::solid_volume() const {
  double s = 0.0;
  for (float f : fill) s += f;
  return s * cell_volume();
}

SolidGrid voxelize(const MeshQuery& query, int cells_longest, double pad, int supersample) {
  SolidGrid g;
  const Eigen::Vector3d ext = query.hi() - query.lo();
  const double longest = ext.maxCoeff();
  const Eigen::Vector3d lo = query.lo() - Eigen::Vector3d::Constant(pad * longest);
  const Eigen::Vector3d size = ext + Eigen::Vector3d::Constant(2 * pad * longest);
  g.h = size.maxCoeff() / cells_longest;
  for (int d = 0; d < 3; ++d) g.n[d] = std::max(1, static_cast<int>(std::ceil(size[d] / g.h)));
  // Centre the grid on the padded box.
  g.origin = lo - 0.5 * (Eigen::Vector3d(g.n[0], g.n[1], g.n[2]) * g.h - size);
  g.fill.assign(static_cast<std::size_t>(g.n[0]) * g.n[1] * g.n[2], 0.0f);
  const int s = std::max(1, supersample);
  const double hs = g.h / s;
  const float w = 1.0f / static_cast<float>(s * s * s);
  const int ncols = g.n[0] * s * g.n[1] * s;
#pragma omp parallel for schedule(dynamic, 16)
  for (int col = 0; col < ncols; ++col) {
    const int a = col % (g.n[0] * s), b = col / (g.n[0] * s);
    const double x = g.origin.x() + (a + 0.5) * hs, y = g.origin.y() + (b + 0.5) * hs;
    const auto z = query.z_crossings(x, y);
    const int i = a / s, j = b / s;
    for (std::size_t q = 0; q + 1 < z.size(); q += 2) {
      // Sub-points with centre height in [z[q], z[q+1]) are inside.
      const int c0 = std::max(0, static_cast<int>(std::ceil((z[q] - g.origin.z()) / hs - 0.5)));
      const int c1 = std::min(g.n[2] * s - 1,
                              static_cast<int>(std::ceil((z[q + 1] - g.origin.z()) / hs - 0.5)) - 1);
      for (int c = c0; c <= c1; ++c) {
        // Columns sharing a cell run in the same thread chunk only by chance: atomic add.
        float& cell = g.fill[g.index(i, j, c / s)];
#pragma omp atomic
        cell += w;
      }
    }
  }
  return g;
}

}  // namespace pb::shapegen
