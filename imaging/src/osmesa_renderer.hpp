#pragma once
// The one OpenGL translation unit's interface: draws sphere impostors off-screen.
#include <cstdint>
#include <vector>

#include "pb/imaging/image.hpp"

namespace pb::imaging::detail {

struct ImpostorBatch {
  int width = 0, height = 0;
  std::vector<float> spheres;        ///< per sphere: x, y (pixels, GL origin bottom-left), depth (pixels), r (pixels)
  std::vector<std::uint8_t> colours;  ///< per sphere: r, g, b, a
  float depth_range = 1;             ///< depth pixels mapped to [0, 1]
  bool shaded = false;
  Rgb background;
};

/// Renders the batch with OSMesa (GL 3.3 core) and returns the image, rows from the top.
Image draw_impostors(const ImpostorBatch& batch);

}  // namespace pb::imaging::detail
