#pragma once
/// An 8-bit RGB raster, rows top to bottom, and its PNG/JPEG input/output (stb).
#include <cstdint>
#include <filesystem>
#include <vector>

#include "pb/imaging/colour.hpp"

namespace pb::imaging {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< width·height·3 bytes, row-major from the top-left pixel

  Image() = default;
  Image(int w, int h, Rgb fill = {});
  Rgb at(int x, int y) const {
    const std::uint8_t* p = &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
    return {p[0], p[1], p[2]};
  }
  void set(int x, int y, Rgb c) {
    std::uint8_t* p = &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
};

/// Reads a PNG or JPEG (by its first bytes; no other format) as RGB, up to kMaxImagePixels.
/// Throws pb::Error naming the file.
Image read_image(const std::filesystem::path& path);
/// The largest image read_image decodes (a 100-megapixel camera's photo; 300 MB as RGB).
inline constexpr double kMaxImagePixels = 1.0e8;

/// Writes a PNG atomically.
void write_png(const std::filesystem::path& path, const Image& image);

/// Writes a baseline JPEG of the given quality (1–100) atomically.
void write_jpeg(const std::filesystem::path& path, const Image& image, int quality);

}  // namespace pb::imaging
