#include "neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace pb::dem {
namespace {

/// The most cells the grid may have per element before a sparse cloud gets bigger cells.
constexpr long kCellsPerElement = 64;
/// A row's fixed cost (its cells, sort and copy) in candidate tests, for the rows' shares.
constexpr long kRowWork = 8;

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
  ref_x.resize(n);
  offset.resize(n + 1);
  offset[0] = 0;
  if (n == 0) {  // no elements: no pairs (j would otherwise keep the list before last)
    j.clear(), history.clear(), active.clear();
    return;
  }
  team = std::max(team, 1);
  // One parallel region, its serial steps in `single`s: a region per step would wake the
  // other thread from its sleep each time (about 10 µs on a 2-vCPU virtual machine).
  bounds.assign(team, Bounds{});
  double cell = 0.0;
  std::array<long, 3> dims{};
  Eigen::Vector3d lo;
  auto cell_of = [&](const Eigen::Vector3d& p, int d) {
    return std::min(dims[d] - 1, static_cast<long>((p[d] - lo[d]) / cell));
  };
  auto& cid = cells.id;
  auto& start = cells.start;
  auto& items = cells.items;
  // The candidate runs of element i: the rows of three cells along x around its cell, as
  // [first[w], last[w]) in cell order; returns the number of rows.
  auto runs = [&](int i, int* first, int* last) {
    const long cx = cells.coord[i][0], cy = cells.coord[i][1], cz = cells.coord[i][2];
    const long x_lo = std::max(0L, cx - 1), x_hi = std::min(dims[0] - 1, cx + 1);
    int rows = 0;
    for (long Z = std::max(0L, cz - 1); Z <= std::min(dims[2] - 1, cz + 1); ++Z)
      for (long Y = std::max(0L, cy - 1); Y <= std::min(dims[1] - 1, cy + 1); ++Y) {
        const long row = dims[0] * (Y + dims[1] * Z);
        first[rows] = start[row + x_lo], last[rows] = start[row + x_hi + 1];
        ++rows;
      }
    return rows;
  };
  // A row's partners are appended branch-free (written, then kept or overwritten): whether a
  // candidate passes is a coin toss the branch predictor cannot learn. The buffer grows
  // once per element at most (by doubling), not per cell row: `used` is its filled part.
  auto visit = [&](int i, std::vector<int>& buf, std::size_t used) {
    int first[9], last[9];
    const int rows = runs(i, first, last);
    std::size_t candidates = 0;
    for (int w = 0; w < rows; ++w) candidates += last[w] - first[w];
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
        used += int{q > i} & int{cells.body[k] != bi} & int{(cells.x[k] - xi).squaredNorm() < lim * lim};
      }
    return used;
  };
  scratch.resize(team);
  row_work.resize(n + 1);
  row_first.assign(team + 1, n);
#pragma omp parallel num_threads(team)
  {
    const int tid = omp_get_thread_num(), nth = omp_get_num_threads();
    {  // the reference positions and the bounding box
      Bounds mine;
      const int begin = static_cast<int>(static_cast<long>(n) * tid / nth);
      const int end = static_cast<int>(static_cast<long>(n) * (tid + 1) / nth);
      for (int i = begin; i < end; ++i) {
        ref_x[i] = x[i];
        mine.rmax = std::max(mine.rmax, r[i]);
        mine.lo = mine.lo.cwiseMin(x[i]);
        mine.hi = mine.hi.cwiseMax(x[i]);
      }
      bounds[tid] = mine;
    }
#pragma omp barrier
#pragma omp single
    {
      Bounds all;
      for (const Bounds& m : bounds)
        all.rmax = std::max(all.rmax, m.rmax), all.lo = all.lo.cwiseMin(m.lo), all.hi = all.hi.cwiseMax(m.hi);
      lo = all.lo;
      cell = 2.0 * all.rmax + reach;
      for (;;) {
        for (int d = 0; d < 3; ++d) dims[d] = std::max(1L, static_cast<long>((all.hi[d] - lo[d]) / cell) + 1);
        // A sparse cloud gets bigger cells to keep the grid small, but only when far sparser
        // than a heap under its funnel (a tenth of its bounding box full): cells 1.5× too big
        // triple the candidates each dense element tests, which costs more than counting
        // empty cells.
        if (dims[0] * dims[1] * dims[2] <= kCellsPerElement * n + 64) break;
        cell *= 1.5;
      }
      cid.resize(n);
      cells.coord.resize(n);
      items.resize(n);
      cells.x.resize(n);
      cells.r.resize(n);
      cells.body.resize(n);
    }
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      const long cx = cell_of(x[i], 0), cy = cell_of(x[i], 1), cz = cell_of(x[i], 2);
      cells.coord[i] = {static_cast<int>(cx), static_cast<int>(cy), static_cast<int>(cz)};
      cid[i] = cx + dims[0] * (cy + dims[1] * cz);
    }
#pragma omp single
    {
      const long ncell = dims[0] * dims[1] * dims[2];
      start.assign(ncell + 1, 0);
      for (int i = 0; i < n; ++i) ++start[cid[i] + 1];
      for (long c = 0; c < ncell; ++c) start[c + 1] += start[c];
      auto& fill = cells.fill;
      fill.assign(start.begin(), start.end() - 1);
      for (int i = 0; i < n; ++i) items[fill[cid[i]]++] = i;  // stable: rows stay ordered
    }
    // Cell-ordered copies of what the candidate test reads, so that each row of three cells
    // along x is one contiguous run of candidates; and each element's candidates, for rows
    // of equal work per thread (a share of equal counts gives one thread the dense bed).
#pragma omp for schedule(static) nowait
    for (int k = 0; k < n; ++k) {
      const int q = items[k];
      cells.x[k] = x[q];
      cells.r[k] = r[q];
      cells.body[k] = body[q];
    }
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      int first[9], last[9];
      long candidates = kRowWork;
      for (int w = 0, rows = runs(i, first, last); w < rows; ++w) candidates += last[w] - first[w];
      row_work[i + 1] = candidates;
    }
#pragma omp single
    {
      row_work[0] = 0;
      for (int i = 0; i < n; ++i) row_work[i + 1] += row_work[i];
      row_first[0] = 0;
      for (int t = 1; t < nth; ++t)
        row_first[t] = static_cast<int>(std::lower_bound(row_work.begin(), row_work.end(), row_work[n] * t / nth) -
                                        row_work.begin());
      row_first[nth] = n;
    }
    // The rows into per-thread buffers (kept between builds: no allocation once warm), each
    // sorted as it is made, then copied into the CSR arrays.
    const int begin = row_first[tid], end = row_first[tid + 1];
    auto& buf = scratch[tid].v;
    std::size_t used = 0;
    for (int i = begin; i < end; ++i) {
      const std::size_t row = used;
      used = visit(i, buf, used);
      sort_row(buf.data() + row, buf.data() + used);
      offset[i + 1] = static_cast<int>(used - row);
    }
#pragma omp barrier
#pragma omp single
    {
      for (int i = 0; i < n; ++i) offset[i + 1] += offset[i];
      j.resize(offset[n]);
      history.resize(offset[n]);  // every entry is written below
      active.resize(offset[n]);
    }
    std::copy(buf.begin(), buf.begin() + used, j.begin() + offset[begin]);
    // The histories of pairs listed before, by the thread that made their rows.
    for (int i = begin; i < end; ++i) {
      const int oi = i < static_cast<int>(new_to_old.size()) ? new_to_old[i] : -1;
      const bool listed = oi >= 0 && oi + 1 < static_cast<int>(old.offset.size());
      const auto row_begin = listed ? old.j.begin() + old.offset[oi] : old.j.end();
      const auto row_end = listed ? old.j.begin() + old.offset[oi + 1] : old.j.end();
      for (int k = offset[i]; k < offset[i + 1]; ++k) {
        history[k] = ContactHistory{};
        active[k] = 0;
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
}

}  // namespace pb::dem
