// The neighbour list holds exactly the pairs a brute-force search finds (i < j, different
// bodies, closer than r_i + r_j + reach), rows sorted, whatever the grid's cell size: a heap
// under its funnel (a dense bed, a falling column, a few grains far up) and a cloud so sparse
// that the grid must take bigger cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "neighbour_list.hpp"

namespace pb::dem {
namespace {

struct Cloud {
  std::vector<Eigen::Vector3d> x;
  std::vector<double> r;
  std::vector<int> body;
  void add(const Eigen::Vector3d& p, double radius, int owner) {
    x.push_back(p), r.push_back(radius), body.push_back(owner);
  }
  int next_body() const { return body.empty() ? 0 : body.back() + 1; }
  /// n single-sphere bodies of radius `radius` at uniform random places in the box lo + [0, size].
  void scatter(std::mt19937& rng, int n, const Eigen::Vector3d& lo, const Eigen::Vector3d& size, double radius) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < n; ++k) add(lo + size.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))), radius, next_body());
  }
};

std::vector<std::pair<int, int>> brute_force_pairs(const Cloud& c, double reach) {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < static_cast<int>(c.x.size()); ++i)
    for (int k = i + 1; k < static_cast<int>(c.x.size()); ++k) {
      const double lim = c.r[i] + c.r[k] + reach;
      if (c.body[i] != c.body[k] && (c.x[i] - c.x[k]).squaredNorm() < lim * lim) out.emplace_back(i, k);
    }
  return out;
}

std::vector<std::pair<int, int>> listed_pairs(const NeighbourList& nl) {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i + 1 < static_cast<int>(nl.offset.size()); ++i) {
    EXPECT_TRUE(std::is_sorted(nl.j.begin() + nl.offset[i], nl.j.begin() + nl.offset[i + 1])) << "row " << i;
    for (int k = nl.offset[i]; k < nl.offset[i + 1]; ++k) out.emplace_back(i, nl.j[k]);
  }
  return out;
}

void expect_exact_list(const Cloud& c, double reach, std::size_t at_least) {
  const std::vector<std::pair<int, int>> want = brute_force_pairs(c, reach);
  ASSERT_GE(want.size(), at_least);  // the cloud really has the contacts it is meant to
  for (int team : {1, 2}) {
    NeighbourList nl;
    nl.build(c.x, c.r, c.body, reach, {}, team);
    EXPECT_EQ(listed_pairs(nl), want) << team << " threads";
  }
}

TEST(NeighbourList, AHeapUnderItsFunnelListsExactlyTheNearPairs) {
  std::mt19937 rng(7);
  Cloud c;
  const double r = 0.35e-3;
  // A bed of two-sphere clumps 60 x 8 x 10 mm at about half packing ...
  c.scatter(rng, 3000, {0, 0, 0}, {60e-3, 8e-3, 10e-3}, r);
  for (int n = 0; n < 3000; ++n) c.add(c.x[n] + Eigen::Vector3d(0.4e-3, 0, 0), 0.8 * r, c.body[n]);
  // ... a falling column under the outlet and a few grains in the funnel 0.2 m up.
  c.scatter(rng, 200, {30e-3, 4e-3, 10e-3}, {3e-3, 2e-3, 0.19}, r);
  c.scatter(rng, 20, {30e-3, 4e-3, 0.2}, {5e-3, 2e-3, 2e-3}, r);
  expect_exact_list(c, 0.25 * r, 3000);
}

TEST(NeighbourList, ACloudTooSparseForItsGridListsExactlyTheNearPairs) {
  // A loose cloud in a 0.1 m cube and touching pairs a metre away: cells of 2r + reach would
  // number ~10⁷, so the grid takes cells several times bigger, which the cloud's pairs cross.
  std::mt19937 rng(11);
  Cloud c;
  const double r = 2e-3;
  c.scatter(rng, 2000, {0, 0, 0}, {0.1, 0.1, 0.1}, r);
  for (int n = 0; n < 4; ++n) {
    const Eigen::Vector3d p(1.0, n * 0.3, 1.0 - n * 0.2);
    c.add(p, r, c.next_body());
    c.add(p - Eigen::Vector3d(2 * r, 0, 0), r, c.next_body());
  }
  expect_exact_list(c, 0.25 * r, 300);
}

}  // namespace
}  // namespace pb::dem
