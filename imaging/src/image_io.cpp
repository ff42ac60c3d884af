// PNG/JPEG input and output through Debian's libstb (stb_image, stb_image_write).
#include <fmt/format.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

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

Image read_image(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("{}: no such image file", path.string()));
  int w = 0, h = 0, channels = 0;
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
