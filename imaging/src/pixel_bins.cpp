#include "pb/imaging/pixel_bins.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include "pb/core/error.hpp"
#include "pb/imaging/unmixing.hpp"

namespace pb::imaging {
namespace {

/// Even–odd point-in-polygon test.
bool inside_polygon(const std::vector<Eigen::Vector2d>& poly, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x()) in = !in;
  }
  return in;
}

}  // namespace

ClassMap classify_pixels(const Image& image, const ClassifyOptions& o) {
  require(!o.materials.empty(), "image analyse: no material colours given (--colours)");
  require(o.materials.size() < 127, "image analyse: too many materials");
  require(o.method == Classification::nearest || o.materials.size() <= 15,
          "image analyse: --classify unmix takes at most 15 materials (use --classify nearest)");
  if (o.mask)
    require(o.mask->width == image.width && o.mask->height == image.height,
            fmt::format("--mask: the mask is {}×{} px but the image is {}×{} px", o.mask->width, o.mask->height,
                        image.width, image.height));
  std::vector<std::array<double, 3>> refs;
  for (const auto& m : o.materials) refs.push_back(srgb_to_lab(m.colour));
  const auto bg = srgb_to_lab(o.background);

  ClassMap map;
  map.width = image.width;
  map.height = image.height;
  map.materials = static_cast<int>(o.materials.size());
  const std::size_t npx = static_cast<std::size_t>(image.width) * image.height;
  map.label.resize(npx);
  map.material_pixels.assign(o.materials.size(), 0);
  map.material_area.assign(o.materials.size(), 0.0);
  const bool unmix = o.method == Classification::unmix;
  if (unmix) map.mix_of.assign(npx, -1);

  // Each distinct colour is classified once: a lazily filled table over all 2^24 colours
  // (unmix: an index into the table of distinct colours' fractions).
  std::vector<std::int32_t> lut(1u << 24, -1);
  std::vector<std::int16_t> labels;
  std::optional<Unmixer> unmixer;
  if (unmix) {
    std::vector<Rgb> refs_rgb{o.background};
    for (const auto& m : o.materials) refs_rgb.push_back(m.colour);
    map.mix_gamma = o.mix_gamma;
    unmixer.emplace(refs_rgb, map.mix_gamma);
  }
  auto classify = [&](Rgb c) -> std::int32_t {
    std::int32_t& slot = lut[(std::uint32_t(c.r) << 16) | (std::uint32_t(c.g) << 8) | c.b];
    if (slot >= 0) return slot;
    slot = static_cast<std::int32_t>(labels.size());
    if (unmix) {
      const Unmixed u = unmixer->unmix(c);
      int best = 0;
      for (std::size_t j = 1; j < u.fraction.size(); ++j)
        if (u.fraction[j] > u.fraction[best]) best = static_cast<int>(j);
      const bool ok = u.delta_e <= o.tolerance;
      labels.push_back(static_cast<std::int16_t>(!ok ? kUnclassified : best == 0 ? kBackground : best - 1));
      for (std::size_t k = 1; k < u.fraction.size(); ++k)
        map.mixes.push_back(ok ? static_cast<float>(u.fraction[k]) : 0.0f);
    } else {
      const auto lab = srgb_to_lab(c);
      int best = kBackground;
      double best_d = delta_e(lab, bg);
      for (std::size_t k = 0; k < refs.size(); ++k) {
        const double d = delta_e(lab, refs[k]);
        if (d < best_d) best_d = d, best = static_cast<int>(k);
      }
      labels.push_back(static_cast<std::int16_t>(best_d <= o.tolerance ? best : kUnclassified));
    }
    return slot;
  };

  const std::size_t nmat = o.materials.size();
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * image.width + x;
      std::int16_t l;
      if (!o.roi.empty() && !inside_polygon(o.roi, x + 0.5, y + 0.5))
        l = kOutside;
      else if (o.mask && o.mask->at(x, y) == Rgb{0, 0, 0})
        l = kBackground;
      else {
        const std::int32_t k = classify(image.at(x, y));
        l = labels[k];
        if (unmix) map.mix_of[i] = k;
      }
      map.label[i] = l;
      if (l >= 0) ++map.material_pixels[l];
      else if (l == kBackground) ++map.background_pixels;
      else if (l == kUnclassified) ++map.unclassified_pixels;
      else ++map.outside_pixels;
      if (l != kOutside)
        for (std::size_t m = 0; m < nmat; ++m) map.material_area[m] += map.area(i, static_cast<int>(m));
    }
  return map;
}

Image indexed_image(const ClassMap& map, const ClassifyOptions& o) {
  Image img(map.width, map.height);
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const auto l = map.label[static_cast<std::size_t>(y) * map.width + x];
      img.set(x, y, l >= 0 ? o.materials[l].colour
                    : l == kBackground ? o.background
                    : l == kUnclassified ? Rgb{255, 0, 255}
                                         : Rgb{64, 64, 64});
    }
  return img;
}

Classification parse_classification(const std::string& text, const std::string& what) {
  if (text == "nearest") return Classification::nearest;
  if (text == "unmix") return Classification::unmix;
  throw Error(fmt::format("{}: '{}' is not nearest or unmix", what, text));
}

const char* to_string(Classification c) { return c == Classification::unmix ? "unmix" : "nearest"; }

std::array<int, 2> parse_grid(const std::string& text, const std::string& what) {
  int r = 0, c = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &r, &x, &c, &extra) != 3 || (x != 'x' && x != 'X') || r < 1 || c < 1)
    throw Error(fmt::format("{}: '{}' is not ROWSxCOLS with positive counts (e.g. 2x5)", what, text));
  return {r, c};
}

PixelBinGrid count_pixel_bins(const ClassMap& map, const BinOptions& o) {
  const double powder_total = std::accumulate(map.material_area.begin(), map.material_area.end(), 0.0) +
                              map.unclassified_pixels;
  if (powder_total <= 0)
    throw Error("image analyse: no powder pixels (every pixel is background or outside the ROI; check --colours, "
                "--background and --tolerance)");
  // Extent: the ROI's (non-outside pixels') bounding box, or the powder pixels' for a grid.
  auto bounding_box = [&](bool powder_only) {
    int x0 = map.width, y0 = map.height, x1 = -1, y1 = -1;
    for (int y = 0; y < map.height; ++y)
      for (int x = 0; x < map.width; ++x) {
        const auto l = map.label[static_cast<std::size_t>(y) * map.width + x];
        if (l == kOutside || (powder_only && l == kBackground)) continue;
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
      }
    return std::array<int, 4>{x0, y0, x1, y1};
  };
  PixelBinGrid g;
  std::array<int, 4> box;
  double bw = 0, bh = 0;
  if (o.grid) {
    box = bounding_box(true);
    g.rows = (*o.grid)[0];
    g.cols = (*o.grid)[1];
    bw = double(box[2] - box[0]) / g.cols;
    bh = double(box[3] - box[1]) / g.rows;
    require(bw >= 1 && bh >= 1, fmt::format("--grid {}x{}: bins would be smaller than one pixel", g.rows, g.cols));
    g.layout = fmt::format("grid {}x{}", g.rows, g.cols);
  } else {
    require(o.px_per_mm > 0 && std::isfinite(o.px_per_mm), "--px-per-mm: give a positive scale");
    require(o.bin_mm > 0 && std::isfinite(o.bin_mm), "--bin-mm: give a positive bin size");
    box = bounding_box(false);
    bw = bh = g.bin_px = o.bin_mm * o.px_per_mm;
    if (bw < 1)
      throw Error(fmt::format("--bin-mm {}: a bin would be {:.3g} px, smaller than one pixel at {} px/mm", o.bin_mm, bw,
                              o.px_per_mm));
    if (bw > box[2] - box[0] || bh > box[3] - box[1])
      throw Error(fmt::format("--bin-mm {}: a bin is {:.1f} px, larger than the image/ROI ({}×{} px at {} px/mm)",
                              o.bin_mm, bw, box[2] - box[0], box[3] - box[1], o.px_per_mm));
    g.cols = static_cast<int>(std::ceil((box[2] - box[0]) / bw - 1e-9));
    g.rows = static_cast<int>(std::ceil((box[3] - box[1]) / bh - 1e-9));
    g.layout = fmt::format("square {} mm", o.bin_mm);
  }
  require(o.min_fill >= 0 && o.min_fill <= 1, "--min-fill: must be between 0 and 1");
  const std::size_t nmat = map.material_area.size();
  g.bins.resize(static_cast<std::size_t>(g.rows) * g.cols);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      auto& b = g.bins[static_cast<std::size_t>(r) * g.cols + c];
      b.row = r, b.col = c;
      b.x0 = box[0] + c * bw, b.x1 = box[0] + (c + 1) * bw;
      b.y0 = box[1] + r * bh, b.y1 = box[1] + (r + 1) * bh;
      b.nominal_area = bw * bh;
      b.counts.assign(nmat, 0);
    }
  // A pixel belongs to the bin holding its centre.
  for (int y = box[1]; y < box[3]; ++y) {
    const int r = std::min(g.rows - 1, static_cast<int>((y + 0.5 - box[1]) / bh));
    for (int x = box[0]; x < box[2]; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * map.width + x;
      const auto l = map.label[i];
      if (l == kOutside || (l == kBackground && !map.unmixed())) continue;
      const int c = std::min(g.cols - 1, static_cast<int>((x + 0.5 - box[0]) / bw));
      auto& b = g.bins[static_cast<std::size_t>(r) * g.cols + c];
      if (l == kUnclassified) {
        b.powder += 1;
        continue;
      }
      for (std::size_t m = 0; m < nmat; ++m) {
        const double a = map.area(i, static_cast<int>(m));
        b.counts[m] += a;
        b.classified += a;
        b.powder += a;
      }
    }
  }
  for (auto& b : g.bins) {
    // Unmixed fractions may dip below 0 by compression error; a material absent from a bin
    // then sums to a hair below 0.
    for (double& n : b.counts) n = std::max(n, 0.0);
    b.classified = std::accumulate(b.counts.begin(), b.counts.end(), 0.0);
    b.powder = std::max(b.powder, 0.0);  // unmixed background pixels may sum to −1e-17
    b.fill = b.powder / b.nominal_area;
    if (b.fill < o.min_fill)
      b.dropped = fmt::format("powder fraction {:.3f} below --min-fill {}", b.fill, o.min_fill);
    else if (b.classified == 0)
      b.dropped = "no classified pixels";
    b.used = b.dropped.empty();
  }
  return g;
}

int bin_at(const PixelBinGrid& g, double x, double y) {
  if (g.bins.empty()) return -1;
  const auto& first = g.bins.front();
  const double bw = first.x1 - first.x0, bh = first.y1 - first.y0;
  const int c = static_cast<int>(std::floor((x - first.x0) / bw)), r = static_cast<int>(std::floor((y - first.y0) / bh));
  if (c < 0 || r < 0 || c >= g.cols || r >= g.rows) return -1;
  return r * g.cols + c;
}

}  // namespace pb::imaging
