// The segregation analysis on states of known composition: a layered state gives the CoV its
// layout implies, a random one S_n ≈ 1, and on a single layer of spheres the front view's
// pixel bins give the 3D front layer's number CoV.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pb/core/error.hpp"
#include "pb/imaging/segregation.hpp"
#include "support/temp_dir.hpp"

namespace pb::imaging {
namespace {

constexpr double kMm = 1e-3;

/// 1 mm spheres on a 1 mm cubic lattice filling 60 × depth × 16 mm; material(x, y, z) picks
/// each sphere's material (0: BP, 1: TAED) from its centre in mm.
template <class F>
std::pair<SphereTable, ParticleSet> lattice(int depth_mm, F&& material) {
  SphereTable t;
  t.materials = {"BP", "TAED"};
  ParticleSet p;
  p.materials = t.materials;
  p.mass_basis = "particle mass";
  long id = 0;
  for (int iy = 0; iy < depth_mm; ++iy)
    for (int iz = 0; iz < 16; ++iz)
      for (int ix = 0; ix < 60; ++ix) {
        const Eigen::Vector3d c((ix + 0.5) * kMm, (iy + 0.5) * kMm, (iz + 0.5) * kMm);
        const int m = material(ix + 0.5, iy + 0.5, iz + 0.5);
        t.spheres.push_back({id, m, c, 0.5 * kMm});
        p.particles.push_back({id, m, c, m == 0 ? 1e-6 : 2e-6});
        ++id;
      }
  return {t, p};
}

SegregationOptions options(int depth_mm) {
  SegregationOptions o;
  o.region = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(60, depth_mm, 16) * kMm);
  o.colours = {{"BP", Rgb{242, 242, 242}}, {"TAED", Rgb{31, 79, 209}}};
  o.px_per_mm = 10;
  o.bins.bin_mm = 4;   // 15 × 4 bins of 16 spheres in the front view
  o.slab = 0.8 * kMm;  // the front row of spheres only
  o.layer_thickness = 2 * kMm;
  o.layer_bins = {15, 4};
  o.whole_bins = {5, 1, 2};
  o.min_particles = 4;
  o.draws = 400;
  return o;
}

double number_cov(const nlohmann::json& materials, const char* m) { return materials[m]["number"]["cov"].get<double>(); }

TEST(Segregation, LayeredStateGivesTheCovOfItsLayout) {
  // TAED above z = 8 mm, BP below: every bin is pure, half of them TAED, so C ∈ {0, 1} with
  // mean 1/2 and CoV = √((1 − P)/P) = 1 in the front view, in every layer and in the whole.
  const auto [t, p] = lattice(8, [](double, double, double z) { return z > 8 ? 1 : 0; });
  const auto res = analyse_segregation(t, p, options(8));
  const auto& r = res.report;
  ASSERT_EQ(r["front_view"]["bins_used"].get<int>(), 60);
  EXPECT_NEAR(r["front_view"]["materials"]["TAED"]["mean"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(r["front_view"]["materials"]["TAED"]["cov"].get<double>(), 1.0, 1e-9);
  ASSERT_EQ(r["layers"].size(), 4u);
  for (const auto& layer : r["layers"]) {
    EXPECT_NEAR(number_cov(layer["materials"], "TAED"), 1.0, 1e-12);
    EXPECT_NEAR(layer["materials"]["TAED"]["mass"]["cov"].get<double>(), 1.0, 1e-12);
  }
  EXPECT_NEAR(number_cov(r["whole"]["materials"], "BP"), 1.0, 1e-12);
  EXPECT_EQ(r["whole"]["bins_used"].get<int>(), 10);
  // By mass TAED (twice as heavy) is 2/3 of the mixture, but its bins are pure all the same.
  EXPECT_NEAR(r["whole"]["materials"]["TAED"]["mass"]["mean"].get<double>(), 0.5, 1e-12);
}

TEST(Segregation, FrontAndMiddleLayersAreTold) {
  // TAED only in the front 2 mm: the front layer is all TAED, the middle layer has none.
  const auto [t, p] = lattice(8, [](double, double y, double) { return y < 2 ? 1 : 0; });
  const auto r = analyse_segregation(t, p, options(8)).report;
  EXPECT_NEAR(r["front_layer"]["materials"]["TAED"]["number"]["mean"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(r["middle_layer"]["materials"]["TAED"]["number"]["mean"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(r["middle_layer"]["y_min"].get<double>(), 4 * kMm, 1e-12);
  // The camera sees TAED only.
  EXPECT_NEAR(r["front_view"]["materials"]["TAED"]["mean"].get<double>(), 1.0, 1e-12);
}

TEST(Segregation, RandomStateIsARandomMixture) {
  std::mt19937 rng(11);
  std::bernoulli_distribution taed(0.3);
  const auto [t, p] = lattice(8, [&](double, double, double) { return taed(rng) ? 1 : 0; });
  const auto r = analyse_segregation(t, p, options(8)).report;
  // 60 bins of 32 particles per layer, 10 bins of 384 in the whole: S_n = CoV/CoV_r ≈ 1
  // within the sampling spread of a CoV over that many bins (σ ≈ 1/√(2·bins): 0.09 per
  // layer, 0.05 for the mean of four, 0.22 for the whole).
  double mean_sn = 0;
  for (const auto& layer : r["layers"]) {
    const double sn = layer["materials"]["TAED"]["number"]["s_n"].get<double>();
    EXPECT_NEAR(sn, 1.0, 0.4);
    mean_sn += sn / 4;
  }
  EXPECT_NEAR(mean_sn, 1.0, 0.15);
  EXPECT_NEAR(r["whole"]["materials"]["TAED"]["number"]["s_n"].get<double>(), 1.0, 0.6);
  EXPECT_NEAR(r["front_view"]["materials"]["TAED"]["s_n"].get<double>(), 1.0, 0.3);
}

TEST(Segregation, FrontViewPixelsGiveTheFrontLayerCount) {
  // One row of spheres against the wall: the bins of the image and of the one 1 mm layer hold
  // the same 16 spheres, each drawn with the same pixels (the lattice sits on the pixel grid),
  // so the pixel-area CoV is the number CoV.
  std::mt19937 rng(5);
  std::bernoulli_distribution taed(0.35);
  const auto [t, p] = lattice(1, [&](double, double, double) { return taed(rng) ? 1 : 0; });
  auto o = options(1);
  o.layer_thickness = 1 * kMm;
  const auto r = analyse_segregation(t, p, o).report;
  ASSERT_EQ(r["layers"].size(), 1u);
  for (const char* m : {"BP", "TAED"})
    EXPECT_NEAR(r["front_view"]["materials"][m]["cov"].get<double>(), number_cov(r["front_layer"]["materials"], m),
                1e-6)
        << m;
}

TEST(Segregation, APhotoIsAnalysedWithTheRendersBins) {
  // The render itself as the "photo": the same pixels in the same bins give the same CoV.
  std::mt19937 rng(3);
  std::bernoulli_distribution taed(0.4);
  const auto [t, p] = lattice(2, [&](double, double, double) { return taed(rng) ? 1 : 0; });
  auto o = options(2);
  const auto first = analyse_segregation(t, p, o);
  test::TempDir dir;
  write_png(dir / "photo.png", first.front->image);
  o.photo = SegregationPhoto{dir / "photo.png", o.px_per_mm, {}};
  const auto r = analyse_segregation(t, p, o).report;
  ASSERT_TRUE(r.contains("photo"));
  EXPECT_EQ(r["photo"]["bins_used"], r["front_view"]["bins_used"]);
  for (const char* m : {"BP", "TAED"})
    EXPECT_NEAR(r["photo"]["materials"][m]["cov"].get<double>(), r["front_view"]["materials"][m]["cov"].get<double>(), 1e-12);
}

TEST(Segregation, FilesAndAnUnanalysablePartNamed) {
  const auto [t, p] = lattice(8, [](double x, double, double) { return x > 30 ? 1 : 0; });
  const auto res = analyse_segregation(t, p, options(8));
  test::TempDir dir;
  write_segregation(dir.path(), res);
  for (const char* f : {"segregation.json", "front_id.png", "front_id.render.json", "front.json", "front_bins.csv",
                        "front_map_TAED.png", "layers.json", "layers.png", "whole.json", "whole.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  auto o = options(8);
  o.min_particles = 1000;
  try {
    analyse_segregation(t, p, o);
    FAIL() << "no bin holds 1000 particles";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("segregation layers:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pb::imaging
