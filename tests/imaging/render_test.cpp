// Off-screen rendering: exact ID colours, projected areas, occlusion, slabs, view mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <fmt/format.h>

#include <numbers>

#include "pb/core/error.hpp"
#include "pb/imaging/image_analysis.hpp"
#include "pb/imaging/render.hpp"
#include "support/temp_dir.hpp"

namespace pb::imaging {
namespace {

const Rgb kWhite{242, 242, 242}, kBlue{31, 79, 209}, kRed{214, 39, 40}, kBlack{0, 0, 0};

std::map<std::uint32_t, long> colour_counts(const Image& img) {
  std::map<std::uint32_t, long> n;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgb c = img.at(x, y);
      ++n[(std::uint32_t(c.r) << 16) | (std::uint32_t(c.g) << 8) | c.b];
    }
  return n;
}
std::uint32_t key(Rgb c) { return (std::uint32_t(c.r) << 16) | (std::uint32_t(c.g) << 8) | c.b; }

RenderOptions id_options(double px_per_mm) {
  RenderOptions o;
  o.px_per_m = px_per_mm * 1e3;
  o.colours = {{"BP", kWhite}, {"TAED", kBlue}, {"EP", kRed}};
  o.background = kBlack;
  return o;
}

TEST(Render, ExtentsAndDescriptionsThatCannotBeRenderedAreErrors) {
  SphereTable t;
  t.materials = {"BP"};
  t.spheres.push_back({0, 0, Eigen::Vector3d(0, 0, 0), 1e-3});
  t.spheres.push_back({1, 0, Eigen::Vector3d(1e300, 0, 1e300), 1e-3});
  try {
    render_spheres(t, id_options(10));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("outside 1–16384 px per side"), std::string::npos) << e.what();
  }
  test::TempDir dir;
  test::write_text(dir / "a.render.json", R"({"colours": {"BP": 7}})");
  try {
    read_render_info(dir / "a.render.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.render.json: colours: wrong type"), std::string::npos) << e.what();
  }
}

TEST(Render, LatticeIdImageHasExactColoursAndProjectedAreas) {
  // 12 × 10 spheres of r = 1.3 mm on a 3 mm lattice (non-overlapping, off the pixel grid).
  SphereTable t;
  t.materials = {"BP", "TAED"};
  const double r = 1.3e-3;
  long id = 0;
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 10; ++k)
      t.spheres.push_back({id++, (i + k) % 3 == 0 ? 1 : 0, Eigen::Vector3d(3e-3 * i + 0.137e-3 * k, 5e-3, 3e-3 * k + 0.071e-3 * i), r});
  const auto res = render_spheres(t, id_options(10));
  const auto n = colour_counts(res.image);
  EXPECT_EQ(n.size(), 3u) << "only BP, TAED and background colours may appear";
  long taed = 0;
  for (const auto& s : t.spheres) taed += s.material;
  const double area = std::numbers::pi * (r * 1e4) * (r * 1e4);  // px²
  EXPECT_NEAR(n.at(key(kBlue)), taed * area, 0.01 * taed * area);
  EXPECT_NEAR(n.at(key(kWhite)), (120 - taed) * area, 0.01 * (120 - taed) * area);
}

TEST(Render, SphereBehindAnotherIsHidden) {
  SphereTable t;
  t.materials = {"TAED", "EP"};
  t.spheres = {{0, 0, Eigen::Vector3d(5e-3, 4e-3, 5e-3), 2e-3}, {1, 1, Eigen::Vector3d(5.3e-3, 9e-3, 5.2e-3), 1e-3}};
  auto o = id_options(20);
  o.region = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(10e-3, 12e-3, 10e-3));
  auto n = colour_counts(render_spheres(t, o).image);
  EXPECT_EQ(n.count(key(kRed)), 0u) << "the EP sphere behind the TAED sphere must be invisible";
  // Seen from the back the small sphere is in front and fully visible.
  o.view = "back";
  n = colour_counts(render_spheres(t, o).image);
  const double area = std::numbers::pi * 20 * 20;
  EXPECT_NEAR(n.at(key(kRed)), area, 0.02 * area);
}

TEST(Render, IntersectingSpheresShowTheNearerSurface) {
  // Two overlapping spheres of equal radius; the one nearer the camera owns the overlap disc.
  SphereTable t;
  t.materials = {"BP", "TAED"};
  t.spheres = {{0, 0, Eigen::Vector3d(4e-3, 3e-3, 4e-3), 2e-3}, {1, 1, Eigen::Vector3d(5e-3, 4e-3, 4e-3), 2e-3}};
  auto o = id_options(20);
  const auto res = render_spheres(t, o);
  const Eigen::Vector2d c0 = res.mapping.to_pixel(t.spheres[0].centre), c1 = res.mapping.to_pixel(t.spheres[1].centre);
  const Eigen::Vector2d mid = 0.5 * (c0 + c1);
  EXPECT_EQ(res.image.at(int(mid.x()), int(mid.y())), kWhite);  // BP (y = 3 mm) is in front
  EXPECT_EQ(res.image.at(int(c1.x() + 25), int(c1.y())), kBlue);
}

TEST(Render, SlabKeepsOnlySpheresIntersectingIt) {
  SphereTable t;
  t.materials = {"BP", "TAED", "EP"};
  long id = 0;
  for (int i = 0; i < 5; ++i) {  // three depth layers at y = 1, 8, 15 mm, side by side in x
    t.spheres.push_back({id++, 0, Eigen::Vector3d(2e-3 + 4e-3 * i, 1e-3, 5e-3), 0.8e-3});
    t.spheres.push_back({id++, 1, Eigen::Vector3d(3e-3 + 4e-3 * i, 8e-3, 5e-3), 0.8e-3});
    t.spheres.push_back({id++, 2, Eigen::Vector3d(4e-3 + 4e-3 * i, 15e-3, 5e-3), 0.8e-3});
  }
  auto o = id_options(10);
  o.region = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(24e-3, 16e-3, 10e-3));
  o.slab = std::array<double, 2>{0.0, 2e-3};
  auto r = render_spheres(t, o);
  EXPECT_EQ(r.spheres_drawn, 5);
  auto n = colour_counts(r.image);
  EXPECT_GT(n[key(kWhite)], 0);
  EXPECT_EQ(n.count(key(kBlue)) + n.count(key(kRed)), 0u);
  o.view = "back";  // the slab is measured from the viewed wall: y ∈ [14, 16] mm
  n = colour_counts(render_spheres(t, o).image);
  EXPECT_GT(n[key(kRed)], 0);
  EXPECT_EQ(n.count(key(kBlue)) + n.count(key(kWhite)), 0u);
  o.slab = std::array<double, 2>{7.5e-3, 8.5e-3};  // the middle layer only (y ∈ [7.5, 8.5] mm)
  n = colour_counts(render_spheres(t, o).image);
  EXPECT_GT(n[key(kBlue)], 0);
  EXPECT_EQ(n.count(key(kRed)) + n.count(key(kWhite)), 0u);
}

TEST(Render, FrontAndBackViewsMirrorTheImage) {
  SphereTable t;
  t.materials = {"BP"};
  t.spheres = {{0, 0, Eigen::Vector3d(2e-3, 5e-3, 8e-3), 1e-3}};
  auto o = id_options(10);
  o.region = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(20e-3, 16e-3, 10e-3));
  auto front = render_spheres(t, o);
  ASSERT_EQ(front.image.width, 200);
  ASSERT_EQ(front.image.height, 100);
  EXPECT_EQ(front.image.at(20, 20), kWhite);  // x = 2 mm → column 20; z = 8 mm → row 20 from the top
  o.view = "back";
  auto back = render_spheres(t, o);
  EXPECT_EQ(back.image.at(180, 20), kWhite);  // right = −x
  EXPECT_EQ(back.image.at(20, 20), kBlack);
}

TEST(Render, CliRenderThenAnalyseCountsParticlesPerBin) {
  test::TempDir dir;
  // 20 × 10 spheres of d = 1 mm on a 1 mm lattice in the front layer, 10 mm bins at 10 px/mm:
  // each bin of the 2 × 2 grid holds exactly 10 × 5 = 50 particles.
  std::string csv = "particle,material,x,y,z,r\n";
  for (int i = 0; i < 20; ++i)
    for (int k = 0; k < 10; ++k)
      csv += fmt::format("{},{},{},{},{},{}\n", i * 10 + k, (i + k) % 2 ? "TAED" : "BP", (i + 0.5) * 1e-3, 0.5e-3,
                         (k + 0.5) * 1e-3, 0.5e-3);
  test::write_text(dir / "s.csv", csv);
  const std::string s = (dir / "s.csv").string(), png = (dir / "front.png").string();
  std::string err;
  ASSERT_EQ(test::run_cli("render " + s + " --px-per-mm 10 --region 0,0,0,20,16,10 --slab 0:2mm --colours "
                          "BP=#f2f2f2,TAED=blue -o " + png, &err), 0) << err;
  ASSERT_TRUE(std::filesystem::exists(dir / "front.render.json"));
  ASSERT_EQ(test::run_cli("image analyse " + png + " --bin-mm 10 --spheres " + s + " -o " + (dir / "a.json").string(), &err),
            0) << err;
  const auto j = nlohmann::json::parse(test::read_text(dir / "a.json"));
  EXPECT_EQ(j["bins_used"].get<int>(), 2);  // 20 × 10 mm image: one row of two bins
  EXPECT_NEAR(j["materials"]["TAED"]["mean"].get<double>(), 0.5, 0.01);
  const std::string bins = test::read_text(dir / "a_bins.csv");
  EXPECT_NE(bins.find(",1,100.0,"), std::string::npos) << bins;  // used, 100 particles per 10 × 10 mm bin
  EXPECT_EQ(test::run_cli("render " + (dir / "missing.csv").string() + " --px-per-mm 10 -o " + png, &err), 1);
  EXPECT_NE(err.find("missing.csv: cannot open file"), std::string::npos) << err;
}

}  // namespace
}  // namespace pb::imaging
