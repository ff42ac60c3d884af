#pragma once
/// Heap surface profile and angle of repose, by the study's method (thesis §5.2, Fig. 5.5):
/// the surface is the top of the top-most sphere in each column across the width; each
/// side's angle comes from the horizontal distance between the points at 10 % and 90 % of
/// that side's slope height, and also from a least-squares line over the same window.
#include <algorithm>
#include <vector>

#include "pb/core/sphere.hpp"

namespace pb::lab {

/// Columns of equal width from x0; the last one is clipped at x1 (the side wall) when the
/// width is not a multiple of the column width.
struct HeapProfile {
  double x0 = 0, x1 = 0, column_width = 0;
  std::vector<double> height;  ///< top surface above the floor per column (NaN: empty column)
  double left_of(std::size_t i) const { return x0 + i * column_width; }
  double width_of(std::size_t i) const { return std::min(x1, left_of(i + 1)) - left_of(i); }
  double x_of(std::size_t i) const { return left_of(i) + 0.5 * width_of(i); }
};

/// Columns of `column_width` over [x_min, x_max] (the last clipped at x_max); heights are
/// max(z + r) − floor_z.
HeapProfile surface_profile(const std::vector<Sphere>& spheres, double x_min, double x_max, double column_width,
                            double floor_z);

struct SlopeMeasurement {
  bool valid = false;
  double angle_deg = 0;      ///< study method: atan(0.8 Δz / |x90 − x10|)
  double fit_angle_deg = 0;  ///< least-squares line over the 10–90 % window
  double r2 = 0;             ///< of the line fit
  double fit_a = 0, fit_b = 0;  ///< the fitted line z = a + b x [m] (NaN below 3 points)
  double x10 = 0, x90 = 0;   ///< window ends [m]
  double z_low = 0, z_top = 0;
  int points = 0;
};

struct ReposeAngle {
  SlopeMeasurement left, right;
  double angle_deg = 0;      ///< mean of both sides (study method)
  double fit_angle_deg = 0;  ///< mean of both line fits
  double height = 0;         ///< peak height above the floor [m]
  double peak_x = 0;
  double area = 0;           ///< area under the profile [m²], columns clipped at the walls
};

/// Splits at the peak (the highest column; the middle of a flat top) and measures each side.
/// A side's slope runs from the peak down to that side's lowest surface point (the floor,
/// or where the heap meets the box wall); its 10 % and 90 % heights are taken along it.
ReposeAngle angle_of_repose(const HeapProfile& profile);

}  // namespace pb::lab
