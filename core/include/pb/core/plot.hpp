#pragma once
/// PNG plots of results (PLplot's C++ API, cairo PNG driver), written atomically: line and
/// point series with error bars and horizontal bands, and a shaded map with a colour bar.
#include <filesystem>
#include <string>
#include <vector>

namespace pb::plot {

struct Series {
  /// bars: one bar per x, of width `bar_width` (0: 0.8 × the smallest x spacing), from 0.
  enum class Style { line, points, dashed, bars } style = Style::points;
  std::vector<double> x, y;
  std::vector<double> y_low, y_high;  ///< error bars (empty: none)
  std::string label;
  int colour = 1;                      ///< 1 … 8: a fixed, colour-blind-safe palette
  double bar_width = 0;
};

/// A horizontal band, e.g. a target ± σ.
struct Band {
  double low = 0, high = 0;
  std::string label;
};

struct Figure {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::vector<Band> bands;
  std::vector<std::string> notes;  ///< text lines under the legend (e.g. fitted values)
  bool log_y = false;
  int width = 900, height = 600;
};

/// A scalar field on a regular grid z[i][j] at x_i, y_j, shaded, with points on top; NaN
/// cells are left grey (no data). z_min < z_max fixes the colour scale (else: the data's).
struct Map {
  std::string title, x_label, y_label, value_label;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  std::vector<std::vector<double>> z;
  std::vector<double> px, py;  ///< points to mark
  double z_min = 0, z_max = 0;
  int width = 800, height = 700;
};

void write_png(const std::filesystem::path& path, const Figure& f);
void write_png(const std::filesystem::path& path, const Map& m);

}  // namespace pb::plot
