#include "pb/imaging/pixel_bins.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "pb/core/error.hpp"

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
  if (o.mask)
    require(o.mask->width == image.width && o.mask->height == image.height,
            fmt::format("--mask: the mask is {}×{} px but the image is {}×{} px", o.mask->width, o.mask->height,
                        image.width, image.height));
  std::vector<std::array<double, 3>> refs;
  for (const auto& m : o.materials) refs.push_back(srgb_to_lab(m.colour));
  const auto bg = srgb_to_lab(o.background);

  // Each distinct colour is classified once: a lazily filled table over all 2^24 colours.
  std::vector<std::int8_t> lut(1u << 24, std::numeric_limits<std::int8_t>::min());
  auto classify = [&](Rgb c) -> std::int16_t {
    std::int8_t& slot = lut[(std::uint32_t(c.r) << 16) | (std::uint32_t(c.g) << 8) | c.b];
    if (slot == std::numeric_limits<std::int8_t>::min()) {
      const auto lab = srgb_to_lab(c);
      int best = kBackground;
      double best_d = delta_e(lab, bg);
      for (std::size_t k = 0; k < refs.size(); ++k) {
        const double d = delta_e(lab, refs[k]);
        if (d < best_d) best_d = d, best = static_cast<int>(k);
      }
      slot = static_cast<std::int8_t>(best_d <= o.tolerance ? best : kUnclassified);
    }
    return slot;
  };

  ClassMap map;
  map.width = image.width;
  map.height = image.height;
  map.label.resize(static_cast<std::size_t>(image.width) * image.height);
  map.material_pixels.assign(o.materials.size(), 0);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      std::int16_t l;
      if (!o.roi.empty() && !inside_polygon(o.roi, x + 0.5, y + 0.5))
        l = kOutside;
      else if (o.mask && o.mask->at(x, y) == Rgb{0, 0, 0})
        l = kBackground;
      else
        l = classify(image.at(x, y));
      map.label[static_cast<std::size_t>(y) * image.width + x] = l;
      if (l >= 0) ++map.material_pixels[l];
      else if (l == kBackground) ++map.background_pixels;
      else if (l == kUnclassified) ++map.unclassified_pixels;
      else ++map.outside_pixels;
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

std::array<int, 2> parse_grid(const std::string& text, const std::string& what) {
  int r = 0, c = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &r, &x, &c, &extra) != 3 || (x != 'x' && x != 'X') || r < 1 || c < 1)
    throw Error(fmt::format("{}: '{}' is not ROWSxCOLS with positive counts (e.g. 2x5)", what, text));
  return {r, c};
}

PixelBinGrid count_pixel_bins(const ClassMap& map, const BinOptions& o) {
  const long powder_total = std::accumulate(map.material_pixels.begin(), map.material_pixels.end(), 0L) +
                            map.unclassified_pixels;
  if (powder_total == 0)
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
  const std::size_t nmat = map.material_pixels.size();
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
      const auto l = map.label[static_cast<std::size_t>(y) * map.width + x];
      if (l == kOutside || l == kBackground) continue;
      const int c = std::min(g.cols - 1, static_cast<int>((x + 0.5 - box[0]) / bw));
      auto& b = g.bins[static_cast<std::size_t>(r) * g.cols + c];
      ++b.powder;
      if (l >= 0) ++b.counts[l], ++b.classified;
    }
  }
  for (auto& b : g.bins) {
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
