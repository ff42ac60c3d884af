#include "pb/shapegen/medial_axis.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "pb/shapegen/mass_properties.hpp"
#include "pb/shapegen/solid_grid.hpp"
#include "pb/shapegen/synthetic_grains.hpp"

namespace {
using namespace pb::shapegen;

/// Mean spacing of n random samples on the mesh surface: the resolution of the poles.
double sample_spacing(const TriMesh& m, int n) { return std::sqrt(surface_area(m) / n); }

TEST(MedialAxis, BoxPolesLieOnTheMedialAxis) {
  // A point is on a box's medial axis iff its two smallest face distances are equal; the
  // medial ball radius is that distance.
  const Eigen::Vector3d lo(-0.6, -0.4, -0.25), hi(0.6, 0.4, 0.25);
  const TriMesh box = make_box_mesh(lo, hi);
  MeshQuery q(box);
  const auto balls = medial_axis_balls(box, q, MedialOptions{8000, 3});
  ASSERT_GT(balls.size(), 500u);
  const double tol = sample_spacing(box, 8000);  // 0.022, 4.4 % of the box's thickness
  int off = 0;
  for (const auto& b : balls) {
    std::array<double, 6> d{};
    for (int k = 0; k < 3; ++k) {
      d[2 * k] = b.centre[k] - lo[k];
      d[2 * k + 1] = hi[k] - b.centre[k];
    }
    std::sort(d.begin(), d.end());
    ASSERT_GT(d[0], 0.0) << "pole outside the box";
    if (d[1] - d[0] > tol || std::abs(b.radius - d[0]) > tol) ++off;
  }
  EXPECT_LT(off, static_cast<int>(0.01 * balls.size())) << off << " of " << balls.size() << " off the axis";
  EXPECT_NEAR(balls.front().radius, 0.25, 0.1 * tol);  // the largest ball touches both z faces
}

TEST(MedialAxis, CapsulePolesLieOnItsSegment) {
  // The medial axis of a capsule is its segment; medial balls there have the capsule radius.
  // (Near the hemispherical caps all samples are nearly cospherical and the poles scatter
  // tangentially when sampled off the facets; vertices avoid that.)
  const double R = 0.3, L = 0.5;
  const TriMesh capsule = make_capsule_mesh(R, L, 60000);
  MeshQuery q(capsule);
  const auto balls = medial_axis_balls(capsule, q, MedialOptions{8000, 5});
  ASSERT_GT(balls.size(), 2000u);
  int off = 0;
  double worst_radius = 0.0;
  for (const auto& b : balls) {
    const double x = std::clamp(b.centre.x(), -L, L);
    const double to_segment = (b.centre - Eigen::Vector3d(x, 0, 0)).norm();
    off += std::max(to_segment, std::abs(b.radius - R)) > 0.02 * R;
    worst_radius = std::max(worst_radius, b.radius);
  }
  EXPECT_LT(off, static_cast<int>(0.01 * balls.size())) << off << " of " << balls.size() << " off the segment";
  EXPECT_LT(worst_radius, R * 1.001);  // never larger than the inscribed ball
}

TEST(SolidGrid, VoxelVolumeMatchesTheMesh) {
  for (const char* kind : {"peanut", "bumpy", "ellipsoid"}) {
    const TriMesh g = make_test_grain(kind, 20000);
    MeshQuery q(g);
    const SolidGrid grid = voxelize(q, 96, 0.1, 2);
    EXPECT_NEAR(grid.solid_volume() / mesh_mass_properties(g).volume, 1.0, 0.01) << kind;
  }
}

TEST(MedialAxis, CandidatesAreInsideAndSortedBySize) {
  const TriMesh g = make_test_grain("peanut", 20000);
  MeshQuery q(g);
  const auto balls = medial_axis_balls(g, q, MedialOptions{4000, 1});
  ASSERT_FALSE(balls.empty());
  for (std::size_t i = 0; i < balls.size(); ++i) {
    EXPECT_TRUE(q.inside(balls[i].centre));
    if (i) {
      EXPECT_GE(balls[i - 1].radius, balls[i].radius);
    }
    EXPECT_LT(std::abs(balls[i].radius - q.distance(balls[i].centre)), 0.02 * 0.8);
  }
}

}  // namespace
