#include "pb/lab/heap_profile.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "pb/lab/line_fit.hpp"

namespace pb::lab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

/// Walks from the peak outward (step ±1) and measures one side.
SlopeMeasurement measure_side(const HeapProfile& p, int peak, int step) {
  SlopeMeasurement m;
  const int n = static_cast<int>(p.height.size());
  const double top = p.height[peak];
  double low = top;
  int end = peak;
  for (int i = peak; i >= 0 && i < n; i += step)
    if (std::isfinite(p.height[i]) && p.height[i] < low) low = p.height[i], end = i;
  if (end == peak || top - low <= 0) return m;
  m.z_top = top;
  m.z_low = low;
  const double z90 = low + 0.9 * (top - low), z10 = low + 0.1 * (top - low);
  // First crossing of z90 and of z10 going outward, linearly interpolated between columns.
  auto crossing = [&](double level) {
    for (int i = peak; i != end; i += step) {
      const int j = i + step;
      if (!std::isfinite(p.height[i]) || !std::isfinite(p.height[j])) continue;
      if (p.height[i] >= level && p.height[j] < level) {
        const double f = (p.height[i] - level) / (p.height[i] - p.height[j]);
        return p.x_of(i) + f * (p.x_of(j) - p.x_of(i));
      }
    }
    return kNaN;
  };
  m.x90 = crossing(z90);
  m.x10 = crossing(z10);
  if (!std::isfinite(m.x90) || !std::isfinite(m.x10) || m.x10 == m.x90) return m;
  m.angle_deg = degrees(std::atan((z90 - z10) / std::abs(m.x10 - m.x90)));
  // Least-squares line z = a + b x over the columns inside the window.
  const double lo = std::min(m.x10, m.x90), hi = std::max(m.x10, m.x90);
  LineFit fit;
  for (int i = 0; i < n; ++i) {
    const double x = p.x_of(i), z = p.height[i];
    if (x < lo || x > hi || !std::isfinite(z)) continue;
    if ((step < 0 && i > peak) || (step > 0 && i < peak)) continue;
    fit.add(x, z);
  }
  m.points = fit.n;
  if (fit.n >= 3) {
    m.fit_angle_deg = degrees(std::atan(std::abs(fit.slope())));
    m.r2 = fit.r2();
    m.fit_b = fit.slope();
    m.fit_a = fit.intercept();
  } else {
    m.fit_angle_deg = m.angle_deg;
    m.r2 = kNaN;
    m.fit_a = m.fit_b = kNaN;
  }
  m.valid = true;
  return m;
}

}  // namespace

HeapProfile surface_profile(const std::vector<Sphere>& spheres, double x_min, double x_max, double column_width,
                            double floor_z) {
  HeapProfile p;
  p.x0 = x_min;
  p.x1 = x_max;
  p.column_width = column_width;
  const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil((x_max - x_min) / column_width - 1e-9)));
  p.height.assign(n, kNaN);
  for (const auto& s : spheres) {
    const long i = static_cast<long>(std::floor((s.centre.x() - x_min) / column_width));
    if (i < 0 || i >= static_cast<long>(n)) continue;
    const double top = s.centre.z() + s.radius - floor_z;
    if (!(p.height[i] >= top)) p.height[i] = top;
  }
  return p;
}

ReposeAngle angle_of_repose(const HeapProfile& p) {
  ReposeAngle a;
  const int n = static_cast<int>(p.height.size());
  int first = -1, last = -1;
  double top = -std::numeric_limits<double>::max();
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(p.height[i])) continue;
    a.area += p.height[i] * p.width_of(i);
    if (p.height[i] > top) top = p.height[i], first = last = i;
    else if (p.height[i] == top) last = i;
  }
  if (first < 0) return a;
  // A flat top: the columns within 2 % of the peak height around the highest one.
  while (first > 0 && std::isfinite(p.height[first - 1]) && p.height[first - 1] >= top * 0.98) --first;
  while (last + 1 < n && std::isfinite(p.height[last + 1]) && p.height[last + 1] >= top * 0.98) ++last;
  const int peak = (first + last) / 2;
  a.height = top;
  a.peak_x = p.x_of(peak);
  a.left = measure_side(p, first, -1);
  a.right = measure_side(p, last, +1);
  const int sides = (a.left.valid ? 1 : 0) + (a.right.valid ? 1 : 0);
  if (sides > 0) {
    a.angle_deg = ((a.left.valid ? a.left.angle_deg : 0) + (a.right.valid ? a.right.angle_deg : 0)) / sides;
    a.fit_angle_deg = ((a.left.valid ? a.left.fit_angle_deg : 0) + (a.right.valid ? a.right.fit_angle_deg : 0)) / sides;
  }
  return a;
}

}  // namespace pb::lab
