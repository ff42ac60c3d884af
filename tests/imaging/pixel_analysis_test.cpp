// Pixel classification, bins and CoV on synthetic images with known concentrations.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "pb/imaging/image_analysis.hpp"
#include "pb/imaging/mixing_indices.hpp"
#include "pb/core/error.hpp"
#include "support/temp_dir.hpp"

namespace pb::imaging {
namespace {

const Rgb kWhite{242, 242, 242}, kBlue{31, 79, 209}, kBlack{0, 0, 0};

/// 4 × 3 bins of 50 px (5 mm at 10 px/mm); bin k holds `blue[k]` blue 10 × 10 px blocks
/// out of 25, the rest white, so its blue pixel concentration is exactly blue[k]/25.
Image known_bins_image(const std::vector<int>& blue) {
  Image img(200, 150, kBlack);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      const int k = r * 4 + c;
      for (int block = 0; block < 25; ++block) {
        // scatter the blue blocks over the bin by a fixed permutation
        const int pos = (block * 7) % 25;
        const Rgb col = block < blue[k] ? kBlue : kWhite;
        for (int y = 0; y < 10; ++y)
          for (int x = 0; x < 10; ++x) img.set(c * 50 + (pos % 5) * 10 + x, r * 50 + (pos / 5) * 10 + y, col);
      }
    }
  return img;
}

ImageAnalysisOptions binary_options() {
  ImageAnalysisOptions o;
  o.classify.materials = {{"BP", kWhite}, {"TAED", kBlue}};
  o.classify.background = kBlack;
  o.bins.px_per_mm = 10;
  o.bins.bin_mm = 5;
  return o;
}

const std::vector<int> kBlue12 = {3, 5, 8, 10, 12, 13, 15, 17, 20, 22, 6, 1};

double expected_cov(const std::vector<int>& blue) {
  std::vector<double> c;
  for (int b : blue) c.push_back(b / 25.0);
  const double mean = std::accumulate(c.begin(), c.end(), 0.0) / c.size();
  double sq = 0;
  for (double v : c) sq += (v - mean) * (v - mean);
  return std::sqrt(sq / c.size()) / mean;
}

TEST(PixelAnalysis, KnownBinConcentrationsGiveExactCov) {
  const auto res = analyse_image(known_bins_image(kBlue12), binary_options());
  ASSERT_EQ(res.report["bins_used"].get<int>(), 12);
  EXPECT_EQ(res.report["bins_dropped"].get<int>(), 0);
  const auto& taed = res.report["materials"]["TAED"];
  EXPECT_NEAR(taed["cov"].get<double>(), expected_cov(kBlue12), 1e-12);
  for (std::size_t k = 0; k < kBlue12.size(); ++k) EXPECT_DOUBLE_EQ(taed["bins"][k].get<double>(), kBlue12[k] / 25.0);
  // BP's concentrations are the complements.
  EXPECT_NEAR(res.report["materials"]["BP"]["mean"].get<double>() + taed["mean"].get<double>(), 1.0, 1e-12);
}

TEST(PixelAnalysis, Jpeg85GivesCovWithinThreePercent) {
  test::TempDir dir;
  write_jpeg(dir / "bins.jpg", known_bins_image(kBlue12), 85);
  const Image jpeg = read_image(dir / "bins.jpg");
  const auto res = analyse_image(jpeg, binary_options());
  const double cov = res.report["materials"]["TAED"]["cov"].get<double>();
  EXPECT_NEAR(cov, expected_cov(kBlue12), 0.03 * expected_cov(kBlue12));
}

TEST(PixelAnalysis, GridLayoutAndBackgroundBinsDropped) {
  Image img = known_bins_image(kBlue12);
  // Blank out the right-hand 70 % of bin 3 (top right): it falls below --min-fill 0.5.
  for (int y = 0; y < 50; ++y)
    for (int x = 165; x < 200; ++x) img.set(x, y, kBlack);
  auto o = binary_options();
  const auto res = analyse_image(img, o);
  EXPECT_EQ(res.report["bins_used"].get<int>(), 11);
  ASSERT_EQ(res.report["dropped"].size(), 1u);
  EXPECT_EQ(res.report["dropped"][0]["bin"].get<int>(), 3);
  EXPECT_NEAR(res.report["dropped"][0]["fill"].get<double>(), 0.3, 1e-12);
  // A 3 × 4 grid over the powder region reproduces the square bins of the intact image.
  o.bins.grid = std::array<int, 2>{3, 4};
  const auto grid = analyse_image(known_bins_image(kBlue12), o);
  EXPECT_NEAR(grid.report["materials"]["TAED"]["cov"].get<double>(), expected_cov(kBlue12), 1e-12);
}

TEST(PixelAnalysis, RoiPolygonExcludesPixels) {
  auto o = binary_options();
  o.classify.roi = {{0, 0}, {100, 0}, {100, 150}, {0, 150}};  // the left two bin columns
  const auto res = analyse_image(known_bins_image(kBlue12), o);
  EXPECT_EQ(res.report["bins_used"].get<int>(), 6);
  EXPECT_EQ(res.map.outside_pixels, 100 * 150);
}

TEST(PixelAnalysis, ClassificationUsesLabDistanceAndTolerance) {
  Image img(4, 1);
  img.set(0, 0, {250, 250, 250});  // near white
  img.set(1, 0, {20, 70, 220});    // near blue
  img.set(2, 0, {255, 0, 0});      // red: far from every reference
  img.set(3, 0, {5, 5, 5});        // near the background
  ClassifyOptions o;
  o.materials = {{"BP", kWhite}, {"TAED", kBlue}};
  o.tolerance = 20;
  const auto map = classify_pixels(img, o);
  EXPECT_EQ(map.label[0], 0);
  EXPECT_EQ(map.label[1], 1);
  EXPECT_EQ(map.label[2], kUnclassified);
  EXPECT_EQ(map.label[3], kBackground);
  EXPECT_NEAR(delta_e(srgb_to_lab({255, 255, 255}), {100, 0, 0}), 0.0, 0.01);  // white is L* = 100
}

TEST(PixelAnalysis, BadInputsAreClearErrors) {
  auto o = binary_options();
  o.bins.bin_mm = 30;  // 300 px > 200 × 150 px image
  EXPECT_THROW(analyse_image(known_bins_image(kBlue12), o), Error);
  EXPECT_THROW(analyse_image(Image(50, 50, kBlack), binary_options()), Error);  // no powder
  EXPECT_THROW(parse_colour("chartreuse-ish", "--colours"), Error);
  EXPECT_THROW(parse_palette("BP=#f2f2f2,TAED", "--colours"), Error);
  EXPECT_THROW(parse_grid("2by5", "--grid"), Error);
  EXPECT_EQ(parse_colour("#1F4FD1", "x"), kBlue);
  EXPECT_EQ(parse_colour("white", "x"), (Rgb{255, 255, 255}));
}

// fuzz_image: an 8 × 6 PNG with a damaged zlib stream. Decoded by the stb_image that assimp's
// libdraco exports, it allocated 1.2 GB; our own copy refuses it.
TEST(PixelAnalysis, ADamagedPngIsACleanError) {
  const auto p = std::filesystem::path(PB_SOURCE_DIR) / "tests/fuzz/corpus/image/regression_zlib_oom.png";
  try {
    read_image(p);
    FAIL() << "decoded a damaged PNG";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read the image"), std::string::npos) << e.what();
  }
}

// Tiny files whose headers claim gigapixels, and formats stb would decode but we do not read.
TEST(PixelAnalysis, ImageHeadersAreCheckedBeforeDecoding) {
  test::TempDir dir;
  auto error_of = [](const std::filesystem::path& p) {
    try {
      read_image(p);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string bmp = "BM";
  bmp.resize(54, '\0');
  test::write_text(dir / "tiny.bmp", bmp);
  EXPECT_NE(error_of(dir / "tiny.bmp").find("tiny.bmp: not a PNG or JPEG"), std::string::npos);
  test::write_text(dir / "tiny.ppm", "P6\n60000 60000\n255\n");
  EXPECT_NE(error_of(dir / "tiny.ppm").find("not a PNG or JPEG"), std::string::npos);
  // A PNG signature and an IHDR chunk for 12000 × 12000 RGB pixels (432 MB), and nothing else.
  const unsigned char png[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                               0, 0, 0x2E, 0xE0, 0, 0, 0x2E, 0xE0, 8, 2, 0, 0, 0, 0, 0, 0, 0};
  test::write_text(dir / "huge.png", std::string(reinterpret_cast<const char*>(png), sizeof png));
  const std::string e = error_of(dir / "huge.png");
  EXPECT_NE(e.find("12000 × 12000 pixels is more than the 100 megapixels"), std::string::npos) << e;
}

TEST(PixelAnalysis, CliReportsBadInputOnOneLine) {
  test::TempDir dir;
  write_png(dir / "bins.png", known_bins_image(kBlue12));
  write_png(dir / "black.png", Image(60, 60, kBlack));
  test::write_text(dir / "broken.png", "not a png");
  const std::string img = (dir / "bins.png").string(), cols = " --colours BP=#f2f2f2,TAED=#1f4fd1 --px-per-mm 10";
  std::string err;
  EXPECT_EQ(test::run_cli("image analyse " + (dir / "broken.png").string() + cols, &err), 1);
  EXPECT_NE(err.find("broken.png: not a PNG or JPEG file"), std::string::npos) << err;
  EXPECT_EQ(test::run_cli("image analyse " + img + cols + " --bin-mm 1e-9", &err), 1);
  EXPECT_NE(err.find("smaller than one pixel"), std::string::npos) << err;
  EXPECT_EQ(test::run_cli("image analyse " + img + " --colours BP=snow-white --px-per-mm 10", &err), 1);
  EXPECT_NE(err.find("unknown colour 'snow-white'"), std::string::npos) << err;
  EXPECT_EQ(test::run_cli("image analyse " + img + cols + " --bin-mm 40", &err), 1);
  EXPECT_NE(err.find("larger than the image"), std::string::npos) << err;
  EXPECT_EQ(test::run_cli("image analyse " + (dir / "black.png").string() + cols, &err), 1);
  EXPECT_NE(err.find("no powder pixels"), std::string::npos) << err;
  // A good run writes the JSON, the CSV, the indexed image and the heat maps.
  EXPECT_EQ(test::run_cli("image analyse " + img + cols + " --bin-mm 5 -o " + (dir / "res.json").string(), &err), 0) << err;
  for (const char* f : {"res.json", "res_bins.csv", "res_indexed.png", "res_map_BP.png", "res_map_TAED.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  EXPECT_EQ(read_image(dir / "res_indexed.png").rgb, known_bins_image(kBlue12).rgb);
}

TEST(MixingIndices, RandomMixtureCovMatchesAnalytic) {
  std::mt19937_64 rng(3);
  const double p = 0.3, n = 100;
  const std::vector<double> bins(400, n);
  const double cov_r = random_mixture_cov(p, bins, 100, rng);
  EXPECT_NEAR(cov_r, analytic_random_cov(p, n), 0.02 * analytic_random_cov(p, n));
  EXPECT_NEAR(analytic_random_cov(0.5, 25), 0.2, 1e-12);  // √(0.25/25)/0.5
}

TEST(MixingIndices, PermutationReferenceMatchesBinomialForEqualBins) {
  std::mt19937_64 rng(4);
  const int bins = 200, per_bin = 50;
  std::vector<int> bin_of, mat;
  for (int b = 0; b < bins; ++b)
    for (int k = 0; k < per_bin; ++k) bin_of.push_back(b), mat.push_back(k < 10 ? 1 : 0);  // P = 0.2
  const std::vector<double> w(bin_of.size(), 1.0);
  const double cov = permutation_cov(bin_of, mat, w, bins, 1, 100, rng);
  // Sampling without replacement from the whole set: the hypergeometric variance ≈ binomial for N ≪ total.
  EXPECT_NEAR(cov, analytic_random_cov(0.2, per_bin), 0.03 * analytic_random_cov(0.2, per_bin));
}

TEST(MixingIndices, LaceyAshtonPooleLimits) {
  const double p = 0.4, n = 200;
  const auto segregated = mixing_indices(p * (1 - p), p, n);  // σ² = σ0²
  EXPECT_NEAR(segregated.lacey, 0.0, 1e-12);
  EXPECT_NEAR(segregated.ashton, 0.0, 1e-12);
  const auto random = mixing_indices(p * (1 - p) / n, p, n);  // σ² = σR²
  EXPECT_NEAR(random.lacey, 1.0, 1e-12);
  EXPECT_NEAR(random.ashton, 1.0, 1e-12);
  EXPECT_NEAR(random.poole, 1.0, 1e-12);
}

TEST(MixingIndices, GmmiOfAKnownLayout) {
  // Members at x = 3 and 5, all at x = 1, 3, 5, 7 → GMMI_x = 4/4 = 1; y: members above.
  const std::vector<Eigen::Vector3d> pos = {{1, 0, 1}, {3, 2, 1}, {5, 2, 1}, {7, 0, 1}};
  const std::vector<bool> member = {false, true, true, false};
  const auto g = gmmi(pos, member, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(g[0], 1.0);
  EXPECT_DOUBLE_EQ(g[1], 2.0);  // mean y 2 against 1
  EXPECT_DOUBLE_EQ(g[2], 1.0);
  EXPECT_DOUBLE_EQ(g[3], 4.0 / 3.0);
}

}  // namespace
}  // namespace pb::imaging
