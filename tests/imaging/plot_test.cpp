// The plots people look at: a map's cells land where their values belong, no-data cells
// stay grey, and a bar reaches its value.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pb/core/plot.hpp"
#include "pb/imaging/image.hpp"
#include "support/temp_dir.hpp"

namespace pb {
namespace {

int distance(imaging::Rgb a, int r, int g, int b) { return std::abs(a.r - r) + std::abs(a.g - g) + std::abs(a.b - b); }

TEST(Plot, MapCellsSitOnTheirRangeAndNoDataIsGrey) {
  // 3 × 2 cells over x ∈ [0, 3], y ∈ [0, 2]: the low end of the colour map, the high end,
  // and no data; the map box spans 10–80 % of the width and 12–90 % of the height.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  plot::Map m;
  m.x0 = 0, m.x1 = 3, m.y0 = 0, m.y1 = 2;
  m.z = {{0.0, 1.0}, {nan, 0.0}, {1.0, nan}};
  m.z_min = 0, m.z_max = 1;
  test::TempDir dir;
  plot::write_png(dir / "map.png", m);
  const imaging::Image img = imaging::read_image(dir / "map.png");
  auto at_cell = [&](int i, int j) {
    const double fx = 0.1 + 0.7 * (i + 0.5) / 3, fy = 0.12 + 0.78 * (j + 0.5) / 2;
    return img.at(static_cast<int>(fx * img.width), static_cast<int>((1 - fy) * img.height));
  };
  const int low[3] = {68, 1, 84}, high[3] = {253, 231, 37}, grey[3] = {120, 120, 120};
  auto expect = [&](int i, int j, const int* c) {
    EXPECT_LT(distance(at_cell(i, j), c[0], c[1], c[2]), 12) << "cell " << i << "," << j;
  };
  expect(0, 0, low), expect(0, 1, high);
  expect(1, 0, grey), expect(1, 1, low);
  expect(2, 0, high), expect(2, 1, grey);
}

TEST(Plot, ABarReachesItsValue) {
  // One bar of height 1 on an axis from 0: its top sits at the same height as a second
  // figure's point at y = 1, and the bar's colour fills the column below it.
  plot::Figure f;
  plot::Series bar;
  bar.style = plot::Series::Style::bars;
  bar.x = {0.0, 1.0};
  bar.y = {1.0, 0.5};
  bar.colour = 2;  // (0, 114, 178)
  f.series = {bar};
  test::TempDir dir;
  plot::write_png(dir / "bars.png", f);
  const imaging::Image img = imaging::read_image(dir / "bars.png");
  // Walk up the column through the middle of the first bar (x = 0 is 0.5 bar widths inside
  // the padded axis) and find where the bar colour ends; the second bar ends half as high.
  auto top_of_bar = [&](int x) {
    int top = -1;
    for (int y = img.height - 1; y >= 0; --y)
      if (distance(img.at(x, y), 0, 114, 178) < 30) top = y;
    return top;
  };
  int x_first = -1, x_second = -1;
  for (int x = 0; x < img.width; ++x)
    if (distance(img.at(x, img.height * 3 / 4), 0, 114, 178) < 30) (x_first < 0 ? x_first : x_second) = x;
  ASSERT_GT(x_first, 0);
  ASSERT_GT(x_second, x_first);
  const int bottom = [&] {
    for (int y = img.height - 1; y >= 0; --y)
      if (distance(img.at(x_first + 2, y), 0, 114, 178) < 30) return y;
    return -1;
  }();
  const int h1 = bottom - top_of_bar(x_first + 2), h2 = bottom - top_of_bar(x_second - 2);
  EXPECT_NEAR(double(h2) / h1, 0.5, 0.02);
}

}  // namespace
}  // namespace pb
