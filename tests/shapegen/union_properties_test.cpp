#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "pb/shapegen/mass_properties.hpp"

namespace {
using namespace pb::shapegen;
constexpr double kPi = std::numbers::pi;

double ball_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
// Spherical cap of height h on a ball of radius R: volume and centroid distance from centre.
double cap_volume(double R, double h) { return kPi * h * h * (3 * R - h) / 3; }
double cap_centroid(double R, double h) { return 3 * (2 * R - h) * (2 * R - h) / (4 * (3 * R - h)); }

struct Lens {
  double volume, centroid_x;
};
// Intersection of ball(0, R1) and ball((d,0,0), R2).
Lens lens(double R1, double R2, double d) {
  const double a = (d * d + R1 * R1 - R2 * R2) / (2 * d);  // plane x = a
  const double h1 = R1 - a, h2 = R2 - (d - a);
  const double v1 = cap_volume(R1, h1), v2 = cap_volume(R2, h2);
  return {v1 + v2, (v1 * cap_centroid(R1, h1) + v2 * (d - cap_centroid(R2, h2))) / (v1 + v2)};
}

/// Fine voxel reference: midpoint rule on an n³ grid over the bounding box.
MassProperties voxel_reference(const std::vector<Sphere>& s, int n) {
  Eigen::Vector3d lo = s[0].centre, hi = s[0].centre;
  for (const auto& b : s) {
    lo = lo.cwiseMin(b.centre - Eigen::Vector3d::Constant(b.radius));
    hi = hi.cwiseMax(b.centre + Eigen::Vector3d::Constant(b.radius));
  }
  const Eigen::Vector3d h = (hi - lo) / n;
  double V = 0;
  Eigen::Vector3d M1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d M2 = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d x = lo + Eigen::Vector3d((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        bool in = false;
        for (const auto& b : s) in = in || (x - b.centre).squaredNorm() < b.radius * b.radius;
        if (!in) continue;
        V += 1;
        M1 += x;
        M2 += x * x.transpose();
      }
  const double dv = h.prod();
  MassProperties p;
  p.volume = V * dv;
  p.centroid = M1 / V;
  const Eigen::Matrix3d C = M2 * dv - p.volume * p.centroid * p.centroid.transpose();
  p.inertia = C.trace() * Eigen::Matrix3d::Identity() - C;
  return p;
}

TEST(UnionProperties, DisjointSpheresAreExact) {
  std::vector<Sphere> s{{Eigen::Vector3d(0, 0, 0), 1.0}, {Eigen::Vector3d(3, 0, 0), 0.5}};
  const auto p = sphere_union_mass_properties(s);
  EXPECT_NEAR(p.volume, ball_volume(1.0) + ball_volume(0.5), 1e-12);
  EXPECT_NEAR(sphere_volume_sum(s), p.volume, 1e-12);
}

TEST(UnionProperties, TwoSphereLensMatchesAnalytic) {
  for (double d : {0.45, 0.8, 1.2, 1.45}) {  // R1 − R2 < d < R1 + R2
    const double R1 = 1.0, R2 = 0.6;
    std::vector<Sphere> s{{Eigen::Vector3d(0, 0, 0), R1}, {Eigen::Vector3d(d, 0, 0), R2}};
    const auto L = lens(R1, R2, d);
    const double V = ball_volume(R1) + ball_volume(R2) - L.volume;
    const double cx = (ball_volume(R2) * d - L.volume * L.centroid_x) / V;
    const auto p = sphere_union_mass_properties(s);
    EXPECT_NEAR(p.volume / V, 1.0, 1e-3) << "d = " << d;
    EXPECT_NEAR(p.centroid.x(), cx, 1e-3 * (R1 + R2)) << "d = " << d;
    EXPECT_GT(sphere_volume_sum(s), p.volume * (1 + 0.5 * L.volume / V));  // naive sum over-counts
  }
}

TEST(UnionProperties, ContainedSphereAddsNothing) {
  std::vector<Sphere> s{{Eigen::Vector3d(0, 0, 0), 1.0}, {Eigen::Vector3d(0.3, 0.1, 0), 0.6}};
  const auto p = sphere_union_mass_properties(s);
  EXPECT_NEAR(p.volume / ball_volume(1.0), 1.0, 1e-3);
  EXPECT_LT(p.centroid.norm(), 1e-3);
}

TEST(UnionProperties, CoincidentSpheresCountOnce) {
  std::vector<Sphere> s(4, Sphere{Eigen::Vector3d(1, 2, 3), 0.7});
  const auto p = sphere_union_mass_properties(s);
  EXPECT_NEAR(p.volume / ball_volume(0.7), 1.0, 2e-3);
  EXPECT_NEAR(p.inertia(0, 0) / (0.4 * ball_volume(0.7) * 0.49), 1.0, 5e-3);
}

TEST(UnionProperties, RandomClumpMatchesVoxelReference) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5), ur(0.25, 0.5);
  std::vector<Sphere> s;
  for (int i = 0; i < 8; ++i) s.push_back({Eigen::Vector3d(u(rng), 0.6 * u(rng), 0.4 * u(rng)), ur(rng)});
  const auto ref = voxel_reference(s, 220);
  const auto p = sphere_union_mass_properties(s);
  EXPECT_NEAR(p.volume / ref.volume, 1.0, 5e-3);
  EXPECT_LT((p.centroid - ref.centroid).norm(), 5e-3 * equivalent_diameter(ref.volume));
  const double scale = principal_moments(ref.inertia).maxCoeff();
  EXPECT_LT((p.inertia - ref.inertia).cwiseAbs().maxCoeff() / scale, 5e-3);
  const Eigen::Vector3d pm = principal_moments(p.inertia), pr = principal_moments(ref.inertia);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pm[k] / pr[k], 1.0, 5e-3);
}

}  // namespace
