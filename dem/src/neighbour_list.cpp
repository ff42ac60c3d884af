#include "neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace pb::dem {
namespace {

/// The most cells the grid may have per element before a sparse cloud gets bigger cells.
constexpr long kCellsPerElement = 64;

/// Sorts a short neighbour row (a few to a few tens of entries) by insertion.
void sort_row(int* first, int* last) {
  if (last - first > 48) {
    std::sort(first, last);
    return;
  }
  for (int* i = first + 1; i < last; ++i)
    for (int* k = i; k > first && k[-1] > k[0]; --k) std::swap(k[-1], k[0]);
}

}  // namespace

void NeighbourList::build(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r,
                          const std::vector<int>& body, double reach, const std::vector<int>& new_to_old, int team) {
  const int n = static_cast<int>(x.size());
  // The previous list moves to `old` (its histories are carried over below); `old` keeps its
  // buffers between builds, so a build allocates (and page-faults) nothing once warm.
  std::swap(old.offset, offset);
  std::swap(old.j, j);
  std::swap(old.history, history);
  std::swap(old.active, active);
  ref_x = x;
  offset.assign(n + 1, 0);
  if (n == 0) {  // no elements: no pairs (j would otherwise keep the list before last)
    j.clear(), history.clear(), active.clear();
    return;
  }
  double rmax = 0.0;
  Eigen::Vector3d lo = x[0], hi = x[0];
  for (int i = 0; i < n; ++i) {
    rmax = std::max(rmax, r[i]);
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
  }
  double cell = 2.0 * rmax + reach;
  std::array<long, 3> dims{};
  for (;;) {
    for (int d = 0; d < 3; ++d) dims[d] = std::max(1L, static_cast<long>((hi[d] - lo[d]) / cell) + 1);
    // A sparse cloud gets bigger cells to keep the grid small, but only when far sparser than
    // a heap under its funnel (a tenth of its bounding box full): cells 1.5× too big triple
    // the candidates each dense element tests, which costs more than counting empty cells.
    if (dims[0] * dims[1] * dims[2] <= kCellsPerElement * n + 64) break;
    cell *= 1.5;
  }
  auto cell_of = [&](const Eigen::Vector3d& p, int d) {
    return std::min(dims[d] - 1, static_cast<long>((p[d] - lo[d]) / cell));
  };
  const long ncell = dims[0] * dims[1] * dims[2];
  auto& cid = cells.id;
  auto& start = cells.start;
  auto& items = cells.items;
  cid.resize(n);
  cells.coord.resize(n);
  start.assign(ncell + 1, 0);
  items.resize(n);
  for (int i = 0; i < n; ++i) {
    const long cx = cell_of(x[i], 0), cy = cell_of(x[i], 1), cz = cell_of(x[i], 2);
    cells.coord[i] = {static_cast<int>(cx), static_cast<int>(cy), static_cast<int>(cz)};
    cid[i] = cx + dims[0] * (cy + dims[1] * cz);
    ++start[cid[i] + 1];
  }
  for (long c = 0; c < ncell; ++c) start[c + 1] += start[c];
  {
    auto& fill = cells.fill;
    fill.assign(start.begin(), start.end() - 1);
    for (int i = 0; i < n; ++i) items[fill[cid[i]]++] = i;  // stable: rows stay ordered
  }
  // Cell-ordered copies of what the candidate test reads, so that each row of three cells
  // along x is one contiguous run of candidates.
  cells.x.resize(n);
  cells.r.resize(n);
  cells.body.resize(n);
  for (int k = 0; k < n; ++k) {
    const int q = items[k];
    cells.x[k] = x[q];
    cells.r[k] = r[q];
    cells.body[k] = body[q];
  }
  // One pass over the cells into per-thread buffers (kept between builds: no allocation
  // once warm), each row sorted as it is made, then copied into the CSR arrays. A row's
  // partners are appended branch-free (written, then kept or overwritten): whether a
  // candidate passes is a coin toss the branch predictor cannot learn. The buffer grows
  // once per element at most (by doubling), not per cell row: `used` is its filled part.
  auto visit = [&](int i, std::vector<int>& buf, std::size_t used) {
    const long cx = cells.coord[i][0], cy = cells.coord[i][1], cz = cells.coord[i][2];
    const long x_lo = std::max(0L, cx - 1), x_hi = std::min(dims[0] - 1, cx + 1);
    int first[9], last[9], rows = 0;
    std::size_t candidates = 0;
    for (long Z = std::max(0L, cz - 1); Z <= std::min(dims[2] - 1, cz + 1); ++Z)
      for (long Y = std::max(0L, cy - 1); Y <= std::min(dims[1] - 1, cy + 1); ++Y) {
        const long row = dims[0] * (Y + dims[1] * Z);
        first[rows] = start[row + x_lo], last[rows] = start[row + x_hi + 1];
        candidates += last[rows] - first[rows];
        ++rows;
      }
    if (buf.size() < used + candidates) buf.resize(std::max(2 * buf.size(), used + candidates));
    int* out = buf.data();
    const Eigen::Vector3d xi = x[i];
    const double ri = r[i];
    const int bi = body[i];
    for (int w = 0; w < rows; ++w)
      for (int k = first[w]; k < last[w]; ++k) {
        const int q = items[k];
        const double lim = ri + cells.r[k] + reach;
        out[used] = q;
        used += (q > i) & (cells.body[k] != bi) & ((cells.x[k] - xi).squaredNorm() < lim * lim);
      }
    return used;
  };
  scratch.resize(std::max(team, 1));
#pragma omp parallel num_threads(std::max(team, 1))
  {
    const int tid = omp_get_thread_num(), nth = omp_get_num_threads();
    const int begin = static_cast<int>(static_cast<long>(n) * tid / nth);
    const int end = static_cast<int>(static_cast<long>(n) * (tid + 1) / nth);
    auto& buf = scratch[tid].v;
    buf.clear();
    std::size_t used = 0;
    for (int i = begin; i < end; ++i) {
      const std::size_t row = used;
      used = visit(i, buf, used);
      sort_row(buf.data() + row, buf.data() + used);
      offset[i + 1] = static_cast<int>(used - row);
    }
    buf.resize(used);
#pragma omp barrier
#pragma omp single
    {
      for (int i = 0; i < n; ++i) offset[i + 1] += offset[i];
      j.resize(offset[n]);
      history.assign(offset[n], ContactHistory{});
      active.assign(offset[n], 0);
    }
    std::copy(buf.begin(), buf.end(), j.begin() + offset[begin]);
  }
#pragma omp parallel for schedule(static) num_threads(std::max(team, 1))
  for (int i = 0; i < n; ++i) {
    const int oi = i < static_cast<int>(new_to_old.size()) ? new_to_old[i] : -1;
    if (oi < 0 || oi + 1 >= static_cast<int>(old.offset.size())) continue;
    const auto row_begin = old.j.begin() + old.offset[oi], row_end = old.j.begin() + old.offset[oi + 1];
    for (int k = offset[i]; k < offset[i + 1]; ++k) {
      const int oj = j[k] < static_cast<int>(new_to_old.size()) ? new_to_old[j[k]] : -1;
      if (oj < 0) continue;
      const auto it = std::lower_bound(row_begin, row_end, oj);
      if (it != row_end && *it == oj) {
        history[k] = old.history[it - old.j.begin()];
        active[k] = old.active[it - old.j.begin()];
      }
    }
  }
}

}  // namespace pb::dem
