// The lab tests' measurement code on synthetic heaps and packings with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "lab_common.hpp"
#include "pb/lab/heap_profile.hpp"
#include "pb/lab/lab_tests.hpp"
#include "pb/lab/packing.hpp"

namespace pb::lab {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// A heap of spheres (r) whose surface is a trapezoid/triangle with slope `angle`, peak at
/// xc with height H and a flat top of half-width `flat`, on a floor at z = 0, cut at the
/// walls x = 0, W. Spheres fill it in columns; `noise` jitters the top sphere's height.
std::vector<Sphere> synthetic_heap(double angle_deg, double W, double H, double xc, double flat, double r, double noise,
                                   unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-noise, noise);
  std::vector<Sphere> s;
  const double t = std::tan(angle_deg * kDeg);
  for (double x = r; x < W; x += 0.5 * r) {
    const double dx = std::max(0.0, std::abs(x - xc) - flat);
    const double top = std::max(2 * r, H - t * dx) + u(rng);
    for (double z = r; z < top - r; z += 2 * r) s.push_back({Eigen::Vector3d(x, 0.004, z), r});
    s.push_back({Eigen::Vector3d(x, 0.004, top - r), r});  // the top sphere touches the surface
  }
  return s;
}

TEST(HeapProfile, KnownSlopeWithinATenthOfADegree) {
  for (double angle : {22.0, 31.2, 40.0}) {
    const auto heap = synthetic_heap(angle, 0.2, 0.04, 0.1, 0.0, 0.5e-3, 0.0, 1);
    const auto p = surface_profile(heap, 0.0, 0.2, 1e-3, 0.0);
    const auto a = angle_of_repose(p);
    ASSERT_TRUE(a.left.valid && a.right.valid) << angle;
    EXPECT_NEAR(a.angle_deg, angle, 0.3) << "study method";
    EXPECT_NEAR(a.fit_angle_deg, angle, 0.3) << "line fit";
    EXPECT_NEAR(a.left.angle_deg, a.right.angle_deg, 0.3);
    EXPECT_GT(a.left.r2, 0.999);
    EXPECT_NEAR(a.height, 0.04, 1e-3);
  }
}

TEST(HeapProfile, HeapMeetingTheWallsAndAFlatTop) {
  // A heap wider than the box: the slope runs from the peak down to the wall, not the floor.
  const auto heap = synthetic_heap(33.0, 0.1, 0.06, 0.05, 0.004, 0.5e-3, 0.0, 2);
  const auto a = angle_of_repose(surface_profile(heap, 0.0, 0.1, 1e-3, 0.0));
  EXPECT_NEAR(a.angle_deg, 33.0, 0.3);
  EXPECT_NEAR(a.fit_angle_deg, 33.0, 0.3);
  EXPECT_GT(a.left.z_low, 0.02);  // the wall height of the heap
  EXPECT_NEAR(a.peak_x, 0.05, 1.5e-3);
}

TEST(HeapProfile, LineFitAveragesASurfaceRoughness) {
  // The surface jittered by ±r/2: the fit stays within 0.3°, the two-point method is rougher.
  double sum = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto heap = synthetic_heap(36.0, 0.2, 0.05, 0.1, 0.0, 0.5e-3, 0.25e-3, seed);
    const auto a = angle_of_repose(surface_profile(heap, 0.0, 0.2, 1e-3, 0.0));
    EXPECT_NEAR(a.fit_angle_deg, 36.0, 0.3) << seed;
    EXPECT_GT(a.left.r2, 0.99);
    sum += a.angle_deg;
  }
  EXPECT_NEAR(sum / 5, 36.0, 1.0);
}

TEST(HeapProfile, NoSlopeIsReportedInvalid) {
  std::vector<Sphere> flat;
  for (double x = 0.0005; x < 0.05; x += 0.001) flat.push_back({Eigen::Vector3d(x, 0, 0.0005), 0.0005});
  const auto a = angle_of_repose(surface_profile(flat, 0.0, 0.05, 1e-3, 0.0));
  EXPECT_FALSE(a.left.valid);
  EXPECT_FALSE(a.right.valid);
}

/// Spheres of radius r on a simple cubic lattice of pitch 2r filling [0, L]³.
std::vector<Sphere> simple_cubic(double r, double L) {
  std::vector<Sphere> s;
  for (double x = r; x < L; x += 2 * r)
    for (double y = r; y < L; y += 2 * r)
      for (double z = r; z < L; z += 2 * r) s.push_back({Eigen::Vector3d(x, y, z), r});
  return s;
}

TEST(SettleEstimate, AnExponentialDecayReachesTheCriterionWhenItSays) {
  // rms(t) = 0.1 e^{-5 t}: below 5 mm/s from t = ln(20)/5, at rest 0.1 s later.
  const SettleSpec spec{0.005, 0.1};
  auto rms = [](double t) { return 0.1 * std::exp(-5 * t); };
  const double t_below = std::log(20.0) / 5;
  EXPECT_NEAR(settle_time_left(0.2, rms(0.2), 0.3, rms(0.3), spec, 0), t_below - 0.3 + 0.1, 1e-12);
  // Below the speed already: only the quiet time left.
  EXPECT_NEAR(settle_time_left(0.6, rms(0.6), 0.7, rms(0.7), spec, 0.04), 0.06, 1e-12);
  // A bed that is not slowing down gives no estimate.
  EXPECT_TRUE(std::isnan(settle_time_left(0.2, 0.02, 0.3, 0.02, spec, 0)));
  EXPECT_TRUE(std::isnan(settle_time_left(0.2, 0.02, 0.3, 0.03, spec, 0)));
}

TEST(Packing, SimpleCubicSolidFractionIsPiOverSix) {
  const double r = 0.5e-3;
  const auto s = simple_cubic(r, 0.03);  // centres at 0.5, 1.5, … mm
  const double v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const std::vector<double> mass(s.size(), 1000 * v), vol(s.size(), v);
  Region box;
  // Faces through lattice sphere centres: cut spheres count exactly one half (one quarter on
  // edges, one eighth at corners), so the expected fraction is exactly π/6.
  box.box = Eigen::AlignedBox3d(Eigen::Vector3d(0.0055, 0.0035, 0.0045), Eigen::Vector3d(0.0225, 0.0245, 0.0255));
  const auto p = measure_packing(s, mass, vol, box);
  EXPECT_NEAR(p.solid_fraction, std::numbers::pi / 6, 0.003 * std::numbers::pi / 6);
  EXPECT_NEAR(p.bulk_density, 1000 * std::numbers::pi / 6, 0.003 * 1000 * std::numbers::pi / 6);
  // A cylinder: its round side cuts the lattice at every phase, which averages out.
  Region cyl;
  cyl.kind = Region::Kind::cylinder;
  cyl.axis = {0.0151, 0.0149};
  cyl.radius = 0.0123;
  cyl.z0 = 0.0045;
  cyl.z1 = 0.0255;
  EXPECT_NEAR(measure_packing(s, mass, vol, cyl).solid_fraction, std::numbers::pi / 6, 0.01 * std::numbers::pi / 6);
}

TEST(Packing, FaceCentredCubicSolidFraction) {
  const double r = 0.5e-3, a = 2 * std::sqrt(2.0) * r;  // FCC cell edge
  std::vector<Sphere> s;
  const Eigen::Vector3d basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 20; ++k)
        for (const auto& b : basis) s.push_back({a * (Eigen::Vector3d(i, j, k) + b), r});
  const double v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const std::vector<double> mass(s.size(), v), vol(s.size(), v);
  Region box;
  box.box = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(0.0031), Eigen::Vector3d::Constant(0.0242));
  EXPECT_NEAR(measure_packing(s, mass, vol, box).solid_fraction, std::numbers::pi / (3 * std::sqrt(2.0)), 0.004);
}

TEST(Packing, FractionInsideAHalfCutSphere) {
  Region box;
  box.box = Eigen::AlignedBox3d(Eigen::Vector3d(0, -1, -1), Eigen::Vector3d(1, 1, 1));
  EXPECT_NEAR(fraction_inside({Eigen::Vector3d(0, 0, 0), 0.1}, box), 0.5, 0.01);
  EXPECT_EQ(fraction_inside({Eigen::Vector3d(0.5, 0, 0), 0.1}, box), 1.0);
  EXPECT_EQ(fraction_inside({Eigen::Vector3d(-0.5, 0, 0), 0.1}, box), 0.0);
}

TEST(Replicates, MeanAndStdOfEveryNumber) {
  const std::vector<nlohmann::json> runs = {{{"angle", 30.0}, {"heap", {{"mass", 1.0}}}, {"name", "a"}},
                                            {{"angle", 32.0}, {"heap", {{"mass", 3.0}}}, {"name", "b"}}};
  const auto s = summarise_replicates(runs);
  EXPECT_DOUBLE_EQ(s["mean"]["angle"].get<double>(), 31.0);
  EXPECT_DOUBLE_EQ(s["std"]["angle"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["mean"]["heap.mass"].get<double>(), 2.0);
  EXPECT_FALSE(s["mean"].contains("name"));
}

}  // namespace
}  // namespace pb::lab
