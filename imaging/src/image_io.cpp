// PNG/JPEG input and output with Debian's stb headers (libstb-dev), compiled here as static
// functions: a shared stbi_load would bind to whichever library exports it first, and assimp's
// libdraco exports an older stb_image (fuzz_image: 1.2 GB allocated for a 232-byte PNG).
#include <fmt/format.h>

#include <cstdlib>
#include <limits>

namespace {
// stb's zlib grows its output buffer as long as the stream goes on, whatever the header says:
// each of its allocations is held to what the image's own size can need.
thread_local std::size_t stb_allocation_limit = std::numeric_limits<std::size_t>::max();
void* stb_malloc(std::size_t n) { return n > stb_allocation_limit ? nullptr : std::malloc(n); }
void* stb_realloc(void* p, std::size_t n) { return n > stb_allocation_limit ? nullptr : std::realloc(p, n); }
}  // namespace
#define STBI_MALLOC(n) stb_malloc(n)
#define STBI_REALLOC(p, n) stb_realloc(p, n)
#define STBI_FREE(p) std::free(p)

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wpedantic"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_MAX_DIMENSIONS 100000
#include <stb/stb_image.h>
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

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
  // The largest buffer a valid file needs: 16-bit RGBA rows with their filter bytes, and slack.
  stb_allocation_limit = static_cast<std::size_t>(w) * h * 8 + static_cast<std::size_t>(h) + (16u << 20);
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  stb_allocation_limit = std::numeric_limits<std::size_t>::max();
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
