// Camera-like photos: grains of 6–10 px, 1 px optical blur, sensor noise, JPEG q75–85 with
// 4:2:0 chroma subsampling. The CoV per material from pixel bins against the exact areas.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "pb/imaging/image_analysis.hpp"
#include "pb/imaging/mixing_indices.hpp"
#include "pb/imaging/unmixing.hpp"
#include "support/camera_photo.hpp"
#include "support/temp_dir.hpp"

namespace pb::imaging {
namespace {

const Rgb kBP{232, 228, 214}, kTAED{70, 160, 84}, kEP{196, 58, 62};
const double kStored = ClassifyOptions{}.mix_gamma;  // the default: 1
constexpr double kCamera = 2.0;                      // --mix-gamma 2, for a camera's photos

TEST(Unmixing, ABoundaryPixelSplitsIntoItsTwoColours) {
  const double g = 2.0;
  const Unmixer u({Rgb{0, 0, 0}, kBP, kTAED}, g);
  // Pure colours are pure.
  EXPECT_DOUBLE_EQ(u.unmix(kTAED).fraction[2], 1.0);
  EXPECT_DOUBLE_EQ(u.unmix(kBP).fraction[1], 1.0);
  // 30 % BP and 70 % TAED, mixed in the unmixer's space.
  auto mixed = [&](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(255 * std::pow(0.3 * std::pow(a / 255.0, g) + 0.7 * std::pow(b / 255.0, g), 1 / g)));
  };
  const Rgb mix{mixed(kBP.r, kTAED.r), mixed(kBP.g, kTAED.g), mixed(kBP.b, kTAED.b)};
  const Unmixed m = u.unmix(mix);
  EXPECT_NEAR(m.fraction[1], 0.3, 0.01);
  EXPECT_NEAR(m.fraction[2], 0.7, 0.01);
  EXPECT_NEAR(m.fraction[0], 0.0, 0.01);
  EXPECT_LT(m.delta_e, 1.0);
  // A colour that is no mix of them is far from its best fit.
  EXPECT_GT(u.unmix(Rgb{255, 0, 255}).delta_e, 25);
}

struct CovCheck {
  std::vector<double> truth, unmix, nearest;
  double gamma = 0;  ///< the mixing gamma used
};

/// CoV per material: exact (from the drawn areas), and from the JPEG by both classifications.
CovCheck check_photo(const test::CameraPhotoSpec& spec, int quality, double mix_gamma) {
  const auto photo = test::camera_photo(spec);
  test::TempDir dir;
  write_jpeg(dir / "heap.jpg", photo.image, quality);
  const Image jpeg = read_image(dir / "heap.jpg");
  CovCheck out;
  const std::vector<std::string> names = {"BP", "TAED", "EP"};
  for (std::size_t k = 0; k < spec.colours.size(); ++k) {
    std::vector<double> c;
    for (const auto& bin : photo.bin_area) {
      double sum = 0;
      for (double a : bin) sum += a;
      c.push_back(bin[k] / sum);
    }
    out.truth.push_back(spread(c).cov);
  }
  for (Classification method : {Classification::unmix, Classification::nearest}) {
    ImageAnalysisOptions o;
    for (std::size_t k = 0; k < spec.colours.size(); ++k) o.classify.materials.push_back({names[k], spec.colours[k]});
    o.classify.background = spec.background;
    o.classify.method = method;
    o.classify.mix_gamma = mix_gamma;
    o.bins.px_per_mm = 10;
    o.bins.bin_mm = spec.bin_px / 10.0;
    const auto res = analyse_image(jpeg, o);
    EXPECT_EQ(res.report["bins_used"].get<std::size_t>(), photo.bin_area.size());
    if (method == Classification::unmix) out.gamma = res.map.mix_gamma;
    for (std::size_t k = 0; k < spec.colours.size(); ++k)
      (method == Classification::unmix ? out.unmix : out.nearest)
          .push_back(res.report["materials"][names[k]]["cov"].get<double>());
  }
  return out;
}

void expect_within(const CovCheck& r, double tolerance, const std::string& what) {
  for (std::size_t k = 0; k < r.truth.size(); ++k) {
    const double eu = r.unmix[k] / r.truth[k] - 1, en = r.nearest[k] / r.truth[k] - 1;
    std::printf("%s material %zu: CoV exact %.4f | unmix (gamma %.1f) %.4f (%+.1f %%) | nearest %.4f (%+.1f %%)\n",
                what.c_str(), k, r.truth[k], r.gamma, r.unmix[k], 100 * eu, r.nearest[k], 100 * en);
    EXPECT_LT(std::abs(eu), tolerance) << what << " material " << k;
  }
}

// A camera's photo: the lens blurs linear light, the camera codes JPEG: --mix-gamma 2.
TEST(PhotoRobustness, BinaryHeapPhotoCovWithinFivePercent) {
  for (int quality : {75, 85})
    for (double grain : {6.0, 8.0}) {
      test::CameraPhotoSpec spec;
      spec.colours = {kBP, kTAED};
      spec.share = {0.65, 0.35};
      spec.grain_min_px = grain;
      spec.grain_max_px = grain + 2;
      spec.seed = static_cast<unsigned>(quality + grain);
      expect_within(check_photo(spec, quality, kCamera), 0.05,
                    "binary q" + std::to_string(quality) + " grains " + std::to_string(int(grain)) + "-" +
                        std::to_string(int(grain) + 2) + " px");
    }
}

TEST(PhotoRobustness, TernaryHeapPhotoCovWithinFivePercent) {
  for (int quality : {75, 85}) {
    test::CameraPhotoSpec spec;
    spec.colours = {kBP, kTAED, kEP};
    spec.share = {0.6, 0.3, 0.1};
    spec.seed = static_cast<unsigned>(7 + quality);
    expect_within(check_photo(spec, quality, kCamera), 0.05, "ternary q" + std::to_string(quality) + " grains 6-10 px");
  }
}


// An image editor's Gaussian blur acts on the stored sRGB values, not on light: the default
// --mix-gamma 1 holds the same 5 % (the shading is still the light's).
TEST(PhotoRobustness, EditorBlurredPhotoWithMixGammaOne) {
  for (int quality : {75, 85}) {
    test::CameraPhotoSpec spec;
    spec.colours = {kBP, kTAED};
    spec.share = {0.65, 0.35};
    spec.grain_min_px = 6, spec.grain_max_px = 8;
    spec.blur_in_linear_light = false;
    spec.seed = static_cast<unsigned>(3 + quality);
    expect_within(check_photo(spec, quality, kStored), 0.05, "editor blur, mix gamma 1, q" + std::to_string(quality));
  }
}

// The likely synthetic photo: a flat-colour ID render (hard pixel edges, no shading) blurred
// and JPEG-coded by an image library, all in stored sRGB values: the default --mix-gamma 1.
TEST(PhotoRobustness, BlurredRenderCovWithinFivePercent) {
  // Our test colours, and the README's render palette on render's black background.
  const std::vector<std::vector<Rgb>> palettes = {{kBP, kTAED}, {Rgb{242, 242, 242}, Rgb{31, 79, 209}}, {kBP, kTAED, kEP}};
  for (std::size_t p = 0; p < palettes.size(); ++p)
    for (int quality : {75, 85})
      for (double grain : {6.0, 8.0}) {
        test::CameraPhotoSpec spec;
        spec.colours = palettes[p];
        spec.share = palettes[p].size() == 2 ? std::vector<double>{0.65, 0.35} : std::vector<double>{0.6, 0.3, 0.1};
        if (p == 1) spec.background = Rgb{0, 0, 0};
        spec.grain_min_px = grain, spec.grain_max_px = grain + 2;
        spec.blur_in_linear_light = false;
        spec.shading = false;
        spec.supersample = 1;
        spec.noise = 0;
        spec.seed = static_cast<unsigned>(11 + quality + grain + 100 * p);
        expect_within(check_photo(spec, quality, kStored), 0.05,
                      fmt::format("blurred render, palette {}, q{}, grains {}-{} px", p, quality, grain, grain + 2));
      }
}

}  // namespace
}  // namespace pb::imaging
