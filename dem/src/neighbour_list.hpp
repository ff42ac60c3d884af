#pragma once
// Linked-cell neighbour list with a Verlet skin: CSR rows (i < j, different bodies), each row
// sorted by j, with the contact history of every pair carried across rebuilds.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "pb/dem/contact_law.hpp"

namespace pb::dem {

struct NeighbourList {
  std::vector<int> offset;               ///< row starts, size n+1
  std::vector<int> j;                    ///< partner element
  std::vector<ContactHistory> history;   ///< per pair
  std::vector<std::uint8_t> active;      ///< per pair: history in use (1 byte to test, not 32)
  std::vector<Eigen::Vector3d> ref_x;    ///< element positions at the last build
  /// Per-thread rows during a build (not state); a cache line each, as every cell visited
  /// resizes them (adjacent vector headers would bounce between the cores).
  struct alignas(64) Rows {
    std::vector<int> v;
  };
  std::vector<Rows> scratch;
  struct alignas(64) Bounds {            ///< a thread's part of the bounding box (not state)
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = Eigen::Vector3d::Constant(-HUGE_VAL);
    double rmax = 0.0;
  };
  std::vector<Bounds> bounds;
  std::vector<long> row_work;            ///< Σ candidates of the rows before each (not state)
  std::vector<int> row_first;            ///< each thread's first row (not state)
  struct Previous {                      ///< the list before the last build (buffers reused, not state)
    std::vector<int> offset, j;
    std::vector<ContactHistory> history;
    std::vector<std::uint8_t> active;
  } old;
  struct Cells {                         ///< the linked-cell grid of the last build (not state)
    std::vector<long> id;
    std::vector<std::array<int, 3>> coord;  ///< cell coordinates of each element
    std::vector<int> start, items, fill;
    std::vector<Eigen::Vector3d> x;     ///< positions, radii and bodies in cell order
    std::vector<double> r;
    std::vector<int> body;
  } cells;

  /// Rebuilds for elements at x with radii r and owners body; pairs closer than
  /// r_i + r_j + reach. `new_to_old[i]` maps to the element index of the previous build
  /// (−1: new element), so histories follow their pairs. `team`: threads to use (the list
  /// does not depend on it).
  void build(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r,
             const std::vector<int>& body, double reach, const std::vector<int>& new_to_old, int team);
  std::size_t pairs() const { return j.size(); }
};

}  // namespace pb::dem
