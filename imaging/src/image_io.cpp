// PNG/JPEG input and output through Debian's libstb (stb_image, stb_image_write).
#include <fmt/format.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <fstream>

#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/imaging/image.hpp"

namespace pb::imaging {
namespace {

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::string*>(context);
  out->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

void check_size(const Image& image, const std::filesystem::path& path) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != std::size_t(image.width) * image.height * 3)
    throw Error(fmt::format("{}: cannot write an empty or inconsistent image", path.string()));
}

}  // namespace

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3) {
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

/// PNG or JPEG by the file's first bytes (stb would decode BMP, PSD, TGA, PPM, … too, and
/// allocate whatever their headers claim).
bool png_or_jpeg(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[8] = {};
  in.read(reinterpret_cast<char*>(head), 8);
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const bool png = in.gcount() == 8 && std::equal(head, head + 8, kPng);
  const bool jpeg = in.gcount() >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF;
  return png || jpeg;
}

Image read_image(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("{}: no such image file", path.string()));
  if (!png_or_jpeg(path)) throw Error(fmt::format("{}: not a PNG or JPEG file (only those are read)", path.string()));
  int w = 0, h = 0, channels = 0;
  if (!stbi_info(path.c_str(), &w, &h, &channels))
    throw Error(fmt::format("{}: cannot read the image header ({})", path.string(),
                            stbi_failure_reason() ? stbi_failure_reason() : "unknown reason"));
  if (w <= 0 || h <= 0 || static_cast<double>(w) * h > kMaxImagePixels)
    throw Error(fmt::format("{}: {} × {} pixels is more than the {:.0f} megapixels read (a damaged header?)", path.string(), w,
                            h, kMaxImagePixels / 1e6));
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (!data)
    throw Error(fmt::format("{}: cannot read the image ({}); PNG and JPEG are supported", path.string(),
                            stbi_failure_reason() ? stbi_failure_reason() : "unknown reason"));
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.assign(data, data + static_cast<std::size_t>(w) * h * 3);
  stbi_image_free(data);
  return img;
}

void write_png(const std::filesystem::path& path, const Image& image) {
  check_size(image, path);
  std::string bytes;
  if (!stbi_write_png_to_func(append_bytes, &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3))
    throw Error(fmt::format("{}: PNG encoding failed", path.string()));
  write_file_atomic(path, bytes);
}

void write_jpeg(const std::filesystem::path& path, const Image& image, int quality) {
  check_size(image, path);
  require(quality >= 1 && quality <= 100, fmt::format("{}: JPEG quality {} is not in 1–100", path.string(), quality));
  std::string bytes;
  if (!stbi_write_jpg_to_func(append_bytes, &bytes, image.width, image.height, 3, image.rgb.data(), quality))
    throw Error(fmt::format("{}: JPEG encoding failed", path.string()));
  write_file_atomic(path, bytes);
}

}  // namespace pb::imaging
