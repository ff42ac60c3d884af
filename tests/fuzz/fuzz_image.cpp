// PNG or JPEG (or anything else) through the image reader of `image analyse`.
// PB_FUZZ_WRITE_SEED=DIR writes a small camera-like JPEG there (the seed corpus's JPEG).
#include <cstdlib>

#include "fuzz_input.hpp"
#include "pb/imaging/image.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("PB_FUZZ_WRITE_SEED")) {
    pb::imaging::Image img(12, 8, {200, 40, 40});
    for (int x = 0; x < 6; ++x)
      for (int y = 0; y < 8; ++y) img.set(x, y, {30, 60, 210});
    pb::imaging::write_jpeg(std::filesystem::path(dir) / "small.jpg", img, 80);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto p = pb::fuzz::input_file(data, size, ".png");
  return pb::fuzz::expect_clean([&] { pb::imaging::read_image(p); });
}
