#pragma once
// A synthetic photo of a heap's front wall as a camera takes it, with the exact answer:
// grains of 6–10 px drawn at 4× resolution (the exact areas), integrated over each sensor
// pixel in linear light, blurred by the optics (Gaussian, σ in px), shaded grain by grain,
// with sensor noise, then stored as JPEG by the caller. The composition varies smoothly over
// the image so the bins' concentrations spread as in a segregated heap.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "pb/imaging/colour.hpp"
#include "pb/imaging/image.hpp"

namespace pb::test {

struct CameraPhotoSpec {
  int width = 600, height = 420;               ///< sensor pixels
  double grain_min_px = 6, grain_max_px = 10;  ///< grain diameters on the sensor
  double blur_sigma_px = 1.0;                  ///< optics
  bool blur_in_linear_light = true;            ///< optics; false: an image editor's blur of the sRGB values
  bool shading = true;                         ///< false: flat colours, as an ID render
  int supersample = 4;                         ///< sub-pixels per pixel side (1: hard pixel edges, as a render)
  double noise = 1.5;                          ///< sensor noise, sRGB levels (σ)
  int bin_px = 60;                             ///< bins for the exact concentrations
  std::vector<imaging::Rgb> colours;           ///< per material
  imaging::Rgb background{28, 28, 32};
  /// Mean share of each material by number (normalised); modulated over the image.
  std::vector<double> share;
  unsigned seed = 1;
};

struct CameraPhoto {
  imaging::Image image;  ///< 8-bit sRGB, before any JPEG coding
  /// Per bin (row-major, bin_px squares from the top-left) and material: the exact area.
  std::vector<std::vector<double>> bin_area;
};

inline double srgb_encode(double linear) {
  const double c = std::clamp(linear, 0.0, 1.0);
  return 255 * (c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055);
}

inline CameraPhoto camera_photo(const CameraPhotoSpec& s) {
  const int kSuper = s.supersample;
  const int W = s.width * kSuper, H = s.height * kSuper;
  const int nmat = static_cast<int>(s.colours.size());
  std::mt19937 rng(s.seed);
  std::uniform_real_distribution<double> u01(0, 1);

  struct Grain {
    double x, y, r, shade;
    int material;
  };
  // A jittered hexagonal packing, slightly overlapping in projection (front grains hide the
  // ones behind), with dark gaps where the lattice opens.
  std::vector<Grain> grains;
  const double mean_d = 0.5 * (s.grain_min_px + s.grain_max_px);
  const double pitch = 0.92 * mean_d;
  for (int row = -1; row * pitch * 0.866 < s.height + pitch; ++row)
    for (int col = -1; col * pitch < s.width + pitch; ++col) {
      Grain g;
      g.x = (col + 0.5 * (row & 1)) * pitch + (u01(rng) - 0.5) * 0.3 * pitch;
      g.y = row * pitch * 0.866 + (u01(rng) - 0.5) * 0.3 * pitch;
      g.r = 0.5 * (s.grain_min_px + (s.grain_max_px - s.grain_min_px) * u01(rng));
      g.shade = 0.9 + 0.1 * u01(rng);
      // Segregation pattern: material k's share rises and falls across the image.
      std::vector<double> w(nmat);
      double sum = 0;
      for (int k = 0; k < nmat; ++k) {
        const double phase = 2.1 * k;
        const double m = 1 + 0.6 * std::sin(2 * M_PI * g.x / (0.7 * s.width) + phase) *
                                 std::cos(2 * M_PI * g.y / (0.9 * s.height) + 0.5 * phase);
        w[k] = s.share[k] * m;
        sum += w[k];
      }
      double pick = u01(rng) * sum;
      g.material = nmat - 1;
      for (int k = 0; k < nmat; ++k)
        if ((pick -= w[k]) < 0) {
          g.material = k;
          break;
        }
      grains.push_back(g);
    }
  std::shuffle(grains.begin(), grains.end(), rng);  // drawing order = depth order

  // Sub-pixels: the top grain covering each, and its linear colour (a sphere's shading).
  std::vector<int> top(static_cast<std::size_t>(W) * H, -1);
  for (int gi = 0; gi < static_cast<int>(grains.size()); ++gi) {
    const auto& g = grains[gi];
    const double R = g.r * kSuper, cx = g.x * kSuper, cy = g.y * kSuper;
    for (int y = std::max(0, int(cy - R)); y <= std::min(H - 1, int(cy + R)); ++y)
      for (int x = std::max(0, int(cx - R)); x <= std::min(W - 1, int(cx + R)); ++x)
        if ((x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy) <= R * R)
          top[static_cast<std::size_t>(y) * W + x] = gi;
  }
  std::vector<std::array<double, 3>> lin(nmat);
  for (int k = 0; k < nmat; ++k) lin[k] = imaging::linear_rgb(s.colours[k]);
  const auto bg = imaging::linear_rgb(s.background);

  CameraPhoto out;
  const int bins_x = s.width / s.bin_px, bins_y = s.height / s.bin_px;
  out.bin_area.assign(static_cast<std::size_t>(bins_x) * bins_y, std::vector<double>(nmat, 0.0));
  std::vector<std::array<double, 3>> sensor(static_cast<std::size_t>(s.width) * s.height, {0, 0, 0});
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int gi = top[static_cast<std::size_t>(y) * W + x];
      auto& px = sensor[static_cast<std::size_t>(y / kSuper) * s.width + x / kSuper];
      std::array<double, 3> c = bg;
      if (gi >= 0) {
        const auto& g = grains[gi];
        const double dx = (x + 0.5) / kSuper - g.x, dy = (y + 0.5) / kSuper - g.y;
        const double rim = std::sqrt(std::max(0.0, 1 - (dx * dx + dy * dy) / (g.r * g.r)));
        const double shade = s.shading ? g.shade * (0.8 + 0.2 * rim) : 1.0;
        for (int k = 0; k < 3; ++k) c[k] = shade * lin[g.material][k] + (1 - shade) * bg[k];
        const int bx = x / kSuper / s.bin_px, by = y / kSuper / s.bin_px;
        if (bx < bins_x && by < bins_y)
          out.bin_area[static_cast<std::size_t>(by) * bins_x + bx][g.material] += 1.0 / (kSuper * kSuper);
      }
      for (int k = 0; k < 3; ++k) px[k] += c[k] / (kSuper * kSuper);
    }

  // The optics: a separable Gaussian in linear light.
  const int rad = static_cast<int>(std::ceil(3 * s.blur_sigma_px));
  std::vector<double> kernel(2 * rad + 1);
  double ksum = 0;
  for (int i = -rad; i <= rad; ++i) ksum += kernel[i + rad] = std::exp(-0.5 * i * i / (s.blur_sigma_px * s.blur_sigma_px));
  for (double& k : kernel) k /= ksum;
  auto blur = [&](bool horizontal) {
    std::vector<std::array<double, 3>> next(sensor.size(), {0, 0, 0});
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x)
        for (int i = -rad; i <= rad; ++i) {
          const int xx = std::clamp(horizontal ? x + i : x, 0, s.width - 1);
          const int yy = std::clamp(horizontal ? y : y + i, 0, s.height - 1);
          const auto& v = sensor[static_cast<std::size_t>(yy) * s.width + xx];
          auto& o = next[static_cast<std::size_t>(y) * s.width + x];
          for (int k = 0; k < 3; ++k) o[k] += kernel[i + rad] * v[k];
        }
    sensor.swap(next);
  };
  if (!s.blur_in_linear_light)
    for (auto& v : sensor)
      for (double& c : v) c = srgb_encode(c) / 255;
  if (s.blur_sigma_px > 0) blur(true), blur(false);
  if (!s.blur_in_linear_light)
    for (auto& v : sensor)
      for (double& c : v) c = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);

  std::normal_distribution<double> noise(0, s.noise);
  out.image = imaging::Image(s.width, s.height);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const auto& v = sensor[static_cast<std::size_t>(y) * s.width + x];
      auto level = [&](double lin_value) {
        return static_cast<std::uint8_t>(std::clamp(std::lround(srgb_encode(lin_value) + noise(rng)), 0L, 255L));
      };
      out.image.set(x, y, {level(v[0]), level(v[1]), level(v[2])});
    }
  return out;
}

}  // namespace pb::test
