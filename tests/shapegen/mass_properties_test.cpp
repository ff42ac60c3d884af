#include "pb/shapegen/mass_properties.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>

#include "pb/shapegen/synthetic_grains.hpp"

namespace {
using namespace pb::shapegen;
constexpr double kPi = std::numbers::pi;

TEST(MeshMassProperties, BoxIsExact) {
  const Eigen::Vector3d lo(1, 2, 3), hi(3, 3, 6);  // 2 x 1 x 3
  const auto p = mesh_mass_properties(make_box_mesh(lo, hi));
  const double V = 6.0;
  EXPECT_NEAR(p.volume, V, 1e-12);
  EXPECT_LT((p.centroid - Eigen::Vector3d(2, 2.5, 4.5)).norm(), 1e-12);
  EXPECT_NEAR(p.inertia(0, 0), V / 12 * (1 + 9), 1e-11);
  EXPECT_NEAR(p.inertia(1, 1), V / 12 * (4 + 9), 1e-11);
  EXPECT_NEAR(p.inertia(2, 2), V / 12 * (4 + 1), 1e-11);
  EXPECT_NEAR(p.inertia(0, 1), 0.0, 1e-11);
  EXPECT_NEAR(p.inertia(1, 2), 0.0, 1e-11);
}

TEST(MeshMassProperties, RightTetrahedronIsExact) {
  const double a = 1.0, b = 2.0, c = 3.0;
  const auto p = mesh_mass_properties(make_tetrahedron_mesh({0, 0, 0}, {a, 0, 0}, {0, b, 0}, {0, 0, c}));
  const double V = a * b * c / 6.0;
  EXPECT_NEAR(p.volume, V, 1e-12);
  EXPECT_LT((p.centroid - Eigen::Vector3d(a, b, c) / 4).norm(), 1e-12);
  // Central moments: ∫x'² = 3Va²/80, ∫x'y' = −Vab/80.
  EXPECT_NEAR(p.inertia(0, 0), 3 * V * (b * b + c * c) / 80, 1e-12);
  EXPECT_NEAR(p.inertia(2, 2), 3 * V * (a * a + b * b) / 80, 1e-12);
  EXPECT_NEAR(p.inertia(0, 1), V * a * b / 80, 1e-12);
  EXPECT_NEAR(p.inertia(1, 2), V * b * c / 80, 1e-12);
}

TEST(MeshMassProperties, GeodesicSphereConvergesToAnalytic) {
  const double r = 0.5;
  const auto p = mesh_mass_properties(make_ellipsoid_mesh(Eigen::Vector3d::Constant(r), 60000));
  const double V = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(p.volume / V, 1.0, 5e-4);
  EXPECT_LT(p.centroid.norm(), 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.inertia(k, k) / (0.4 * V * r * r), 1.0, 1e-3);
}

TEST(MeshMassProperties, EllipsoidMatchesAnalytic) {
  const Eigen::Vector3d ax(0.6, 0.42, 0.33);
  const auto p = mesh_mass_properties(make_ellipsoid_mesh(ax, 60000));
  const double V = 4.0 / 3.0 * kPi * ax.prod();
  EXPECT_NEAR(p.volume / V, 1.0, 5e-4);
  EXPECT_NEAR(p.inertia(0, 0) / (V / 5 * (ax[1] * ax[1] + ax[2] * ax[2])), 1.0, 1e-3);
  EXPECT_NEAR(p.inertia(1, 1) / (V / 5 * (ax[0] * ax[0] + ax[2] * ax[2])), 1.0, 1e-3);
  EXPECT_NEAR(p.inertia(2, 2) / (V / 5 * (ax[0] * ax[0] + ax[1] * ax[1])), 1.0, 1e-3);
}

TEST(MeshMassProperties, TranslationAndRotationInvariance) {
  TriMesh m = make_test_grain("bumpy", 5000);
  const auto p0 = mesh_mass_properties(m);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(10, -4, 2);
  for (auto& v : m.vertices) v = R * v + t;
  const auto p1 = mesh_mass_properties(m);
  EXPECT_NEAR(p1.volume, p0.volume, 1e-12 * p0.volume * 1e3);
  EXPECT_LT((p1.centroid - (R * p0.centroid + t)).norm(), 1e-9);
  EXPECT_LT((p1.inertia - R * p0.inertia * R.transpose()).norm(), 1e-9 * p0.inertia.norm() * 1e3);
}

TEST(PrincipalFrame, DiagonalisesAndIsRightHanded) {
  TriMesh m = make_ellipsoid_mesh(Eigen::Vector3d(0.6, 0.42, 0.33), 8000);
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
  for (auto& v : m.vertices) v = R0 * v + Eigen::Vector3d(1, 2, 3);
  const auto p = mesh_mass_properties(m);
  const auto f = principal_frame(p);
  EXPECT_NEAR(f.rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT((f.rotation.transpose() * f.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LE(f.moments[0], f.moments[1]);
  EXPECT_LE(f.moments[1], f.moments[2]);
  const auto body = to_frame(p, f);
  EXPECT_LT(body.centroid.norm(), 1e-12);
  const double scale = body.inertia.norm();
  EXPECT_NEAR(body.inertia(0, 1) / scale, 0.0, 1e-12);
  EXPECT_NEAR(body.inertia(0, 2) / scale, 0.0, 1e-12);
  EXPECT_NEAR(body.inertia(1, 2) / scale, 0.0, 1e-12);
  // Smallest moment is about the longest semi-axis, which R0 maps from x.
  EXPECT_NEAR(std::abs(f.rotation.col(0).dot(R0.col(0))), 1.0, 1e-6);
}

}  // namespace
