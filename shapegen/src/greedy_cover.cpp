#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>

#include "clump_steps.hpp"

namespace pb::shapegen {

std::vector<char> union_occupancy(const std::vector<Sphere>& spheres, const SolidGrid& grid) {
  std::vector<char> occ(grid.size(), 0);
  for (const auto& s : spheres) for_cells_in_ball(grid, s, 0.0, [&](std::size_t c, const auto&) { occ[c] = 1; });
  return occ;
}

std::vector<int> greedy_cover_order(const std::vector<Sphere>& candidates, const SolidGrid& grid,
                                    int n_max) {
  std::vector<char> covered(grid.size(), 0);
  auto gain = [&](int c) {
    double g = 0.0;
    for_cells_in_ball(grid, candidates[c], 0.0, [&](std::size_t i, const auto&) {
      if (!covered[i] && grid.fill[i] >= 0.5f) g += 1.0;
    });
    return g;
  };
  // Lazy greedy: stale gains are upper bounds of the true gains.
  std::priority_queue<std::pair<double, int>> heap;
  const double cell = grid.cell_volume();
  for (int c = 0; c < static_cast<int>(candidates.size()); ++c)
    heap.emplace(4.0 / 3.0 * std::numbers::pi * std::pow(candidates[c].radius, 3) / cell + 8.0, -c);
  std::vector<int> order;
  std::vector<char> used(candidates.size(), 0);
  while (!heap.empty() && static_cast<int>(order.size()) < n_max) {
    auto [bound, neg] = heap.top();
    heap.pop();
    const int c = -neg;
    const double g = gain(c);
    if (g <= 0.0) continue;
    if (!heap.empty() && g < heap.top().first) {
      heap.emplace(g, neg);
      continue;
    }
    order.push_back(c);
    used[c] = 1;
    for_cells_in_ball(grid, candidates[c], 0.0, [&](std::size_t i, const auto&) { covered[i] = 1; });
  }
  // Solid fully covered before n_max: fill up with the largest unused candidates.
  for (int c = 0; c < static_cast<int>(candidates.size()) && static_cast<int>(order.size()) < n_max; ++c)
    if (!used[c]) order.push_back(c);
  return order;
}

}  // namespace pb::shapegen
