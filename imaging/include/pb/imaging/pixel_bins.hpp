#pragma once
/// Pixel classification (nearest reference colour in CIE Lab, or sub-pixel unmixing of the
/// reference colours) and the square-bin / rows×columns layouts with per-material pixel
/// areas (thesis §3.4.1).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pb/imaging/colour.hpp"
#include "pb/imaging/image.hpp"

namespace pb::imaging {

constexpr std::int16_t kBackground = -1;    ///< matched the background colour or masked out
constexpr std::int16_t kUnclassified = -2;  ///< powder, but no reference colour within the tolerance
constexpr std::int16_t kOutside = -3;       ///< outside the region of interest

/// nearest: each pixel is the material (or background) of the nearest reference colour.
/// unmix: each pixel is split into the fractions of the reference colours whose mix it is
/// (unmixing.hpp): boundary pixels of small grains in blurred, chroma-subsampled photos.
enum class Classification { nearest, unmix };

/// "nearest" | "unmix"; throws naming `what`.
Classification parse_classification(const std::string& text, const std::string& what);
const char* to_string(Classification c);

struct ClassifyOptions {
  std::vector<PaletteEntry> materials;
  Rgb background{0, 0, 0};
  Classification method = Classification::unmix;
  /// unmix: colours mix as (sRGB/255)^mix_gamma (unmixing.hpp): 1 for images blurred, scaled
  /// or coded in their stored values; 2 for a camera's photos (lens blur in linear light)
  double mix_gamma = 1.0;
  double tolerance = 25;                  ///< largest ΔE*ab to the nearest reference colour (unmix: to the mix)
  std::optional<Image> mask;              ///< black pixels are not powder
  std::vector<Eigen::Vector2d> roi;       ///< polygon in pixel coordinates; empty = the whole image
};

/// One label per pixel: a material index or one of the constants above (unmix: the largest
/// fraction's), and with unmix each pixel's material fractions.
struct ClassMap {
  int width = 0, height = 0;
  int materials = 0;
  std::vector<std::int16_t> label;
  /// unmix only: per pixel, its colour's row in `mixes` (−1: none, e.g. masked or outside);
  /// `mixes` holds `materials` area fractions per distinct colour (the rest is background).
  std::vector<std::int32_t> mix_of;
  std::vector<float> mixes;
  std::vector<long> material_pixels;  ///< per material, pixels labelled with it
  std::vector<double> material_area;  ///< per material, pixel area [px²] (unmix: Σ fractions)
  long background_pixels = 0, unclassified_pixels = 0, outside_pixels = 0;
  double mix_gamma = 0;  ///< unmix: the gamma used
  /// Area [px²] of material m in pixel i (1 or 0 with nearest).
  double area(std::size_t i, int m) const {
    if (mix_of.empty()) return label[i] == m ? 1.0 : 0.0;
    return mix_of[i] < 0 ? 0.0 : mixes[static_cast<std::size_t>(mix_of[i]) * materials + m];
  }
  bool unmixed() const { return !mix_of.empty(); }
};

ClassMap classify_pixels(const Image& image, const ClassifyOptions& options);

/// The indexed image for checking by eye: material reference colours, background,
/// unclassified in magenta and outside-ROI in dark grey.
Image indexed_image(const ClassMap& map, const ClassifyOptions& options);

struct BinOptions {
  double px_per_mm = 0;
  double bin_mm = 10;                         ///< square bins, tiled from the ROI's top-left pixel
  std::optional<std::array<int, 2>> grid;     ///< rows × columns over the powder region instead
  double min_fill = 0.5;                      ///< least powder-pixel fraction of a used bin
};

struct PixelBin {
  int row = 0, col = 0;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< pixel-edge coordinates [x0, x1) × [y0, y1)
  double nominal_area = 0;                ///< the bin's full area [px²]
  double powder = 0;                      ///< powder area [px²] (classified + unclassified)
  std::vector<double> counts;             ///< per material, area [px²] (pixels with nearest)
  double classified = 0;                  ///< Σ counts
  double fill = 0;                        ///< powder / nominal_area
  bool used = false;
  std::string dropped;                    ///< why not used
};

struct PixelBinGrid {
  int rows = 0, cols = 0;
  double bin_px = 0;            ///< square side [px] (0 for a grid layout)
  std::string layout;           ///< "square 10 mm" or "grid 2x5"
  std::vector<PixelBin> bins;   ///< row-major
};

/// Adds up each material's pixel area per bin. Throws if a square bin is larger than the image (or ROI), or if
/// there are no powder pixels.
PixelBinGrid count_pixel_bins(const ClassMap& map, const BinOptions& options);

/// Bin index (row-major in grid.bins) containing continuous pixel point (x, y), or -1.
int bin_at(const PixelBinGrid& grid, double x, double y);

/// "2x5" → {2, 5}; throws naming the option.
std::array<int, 2> parse_grid(const std::string& text, const std::string& what);

}  // namespace pb::imaging
