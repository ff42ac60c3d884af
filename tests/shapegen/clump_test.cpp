#include "pb/shapegen/clump_builder.hpp"

#include <gtest/gtest.h>

#include "pb/core/sphere.hpp"

#include <Eigen/Geometry>

#include "pb/shapegen/clump_io.hpp"
#include "pb/shapegen/mesh_io.hpp"
#include "pb/shapegen/synthetic_grains.hpp"

namespace {
using namespace pb::shapegen;

TriMesh grain_in_metres(const std::string& kind, int triangles) {
  TriMesh m = make_test_grain(kind, triangles);
  scale_mesh(m, 1e-3);
  MeshReport r;
  validate_mesh(m, kind, MeshLoadOptions{}, r);
  return m;
}

TEST(Clump, AgglomerateOfKSpheresIsRecoveredAtNEqualsK) {
  const auto balls = agglomerate_balls();
  const TriMesh m = grain_in_metres("agglomerate", 40000);
  ClumpBuilder b(m, ClumpOptions{});
  const Clump c = b.build(static_cast<int>(balls.size()));
  EXPECT_GE(c.quality.iou, 0.97);
  // Each true ball has a recovered sphere close to it.
  for (const auto& t : balls) {
    double best = 1e9;
    for (const auto& s : c.spheres)
      best = std::min(best, (s.centre - t.centre * 1e-3).norm() + std::abs(s.radius - t.radius * 1e-3));
    EXPECT_LT(best, 0.05 * b.equivalent_diameter());
  }
}

class TestGrain : public ::testing::TestWithParam<std::string> {};

TEST_P(TestGrain, QualityTargetsAtTenAndThirtySpheres) {
  const TriMesh m = grain_in_metres(GetParam(), 40000);
  ClumpBuilder b(m, ClumpOptions{});
  const auto& mp = b.mesh_properties();
  for (auto [n, iou] : {std::pair{10, 0.90}, std::pair{30, 0.95}}) {
    const Clump c = b.build(n);
    // At most n: a sphere the fit left inside another is dropped (it adds no shape).
    ASSERT_LE(static_cast<int>(c.spheres.size()), n);
    std::vector<pb::Sphere> copy = c.spheres;
    EXPECT_EQ(pb::remove_buried_spheres(copy), 0u);
    EXPECT_GE(c.quality.iou, iou) << GetParam() << " N=" << n;
    EXPECT_NEAR(c.properties.volume / mp.volume, 1.0, 0.01);
    EXPECT_LT((c.properties.centroid - mp.centroid).norm(), 0.01 * b.equivalent_diameter());
    // Beat CLUMP's Euclidean method (loses 10–20 % of inertia): within 5 % here.
    EXPECT_LT(c.quality.inertia_error, 0.05);
    EXPECT_GT(c.sphere_volume_sum, c.properties.volume);  // overlaps are not double counted
    EXPECT_LT(c.quality.surface_distance_mean, 0.02);
  }
}

INSTANTIATE_TEST_SUITE_P(ProjectGrains, TestGrain, ::testing::Values("ellipsoid", "bumpy", "peanut", "agglomerate"));

TEST(Clump, VolumeMatchingOffKeepsRefinedSpheres) {
  const TriMesh m = grain_in_metres("ellipsoid", 20000);
  ClumpOptions o;
  o.match_volume = false;
  ClumpBuilder b(m, o);
  const Clump c = b.build(8);
  EXPECT_GT(c.quality.iou, 0.85);
  EXPECT_GT(std::abs(c.quality.volume_ratio - 1.0), 1e-6);  // not forced to 1
}

TEST(Clump, TargetIouGivesTheFewestSpheres) {
  const TriMesh m = grain_in_metres("ellipsoid", 20000);
  ClumpBuilder b(m, ClumpOptions{});
  const Clump c = b.build_for_iou(0.93, 40);
  const int n = static_cast<int>(c.spheres.size());
  EXPECT_GE(c.quality.iou, 0.93);
  if (n > 1) {
    EXPECT_LT(b.build(n - 1).quality.iou, 0.93);
  }
}

TEST(Clump, DeterministicForASeed) {
  const TriMesh m = grain_in_metres("bumpy", 20000);
  ClumpBuilder a(m, ClumpOptions{}), b(m, ClumpOptions{});
  const Clump ca = a.build(6), cb = b.build(6);
  ASSERT_EQ(ca.spheres.size(), cb.spheres.size());
  for (std::size_t i = 0; i < ca.spheres.size(); ++i) {
    EXPECT_EQ(ca.spheres[i].centre, cb.spheres[i].centre);
    EXPECT_EQ(ca.spheres[i].radius, cb.spheres[i].radius);
  }
}

TEST(Clump, PrincipalAndMeshFramesRoundTrip) {
  TriMesh m = grain_in_metres("peanut", 20000);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  for (auto& v : m.vertices) v = R * v + Eigen::Vector3d(0.01, -0.02, 0.005);
  ClumpBuilder b(m, ClumpOptions{});
  ClumpRecord rec;
  rec.mesh = b.mesh_properties();
  rec.clump = b.build(5);
  rec.frame = OutputFrame::principal;
  const auto body = spheres_in_output_frame(rec);
  const auto j = clump_to_json(rec);
  Eigen::Matrix3d Rb;
  Eigen::Vector3d t;
  for (int r = 0; r < 3; ++r) {
    t[r] = j["transform"]["translation"][r];
    for (int c = 0; c < 3; ++c) Rb(r, c) = j["transform"]["rotation"][r][c];
  }
  for (std::size_t i = 0; i < body.size(); ++i) {
    EXPECT_LT((Rb * body[i].centre + t - rec.clump.spheres[i].centre).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(body[i].radius, rec.clump.spheres[i].radius);
  }
  // In the body frame the mesh centroid is the origin and its inertia diagonal.
  const double s = rec.mesh.inertia.norm();
  EXPECT_LT(std::abs(double(j["mesh"]["centroid"][0])), 1e-12);
  EXPECT_LT(std::abs(double(j["mesh"]["inertia"][0][1])) / s, 1e-10);
  EXPECT_LT(std::abs(double(j["mesh"]["inertia"][1][2])) / s, 1e-10);
  rec.frame = OutputFrame::mesh;
  const auto mesh_frame = spheres_in_output_frame(rec);
  for (std::size_t i = 0; i < body.size(); ++i) EXPECT_EQ(mesh_frame[i].centre, rec.clump.spheres[i].centre);
}

}  // namespace
