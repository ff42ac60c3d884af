#pragma once
/// Least-squares line z = a + b x through points added one by one.
namespace pb::lab {

struct LineFit {
  double sx = 0, sz = 0, sxx = 0, sxz = 0, szz = 0;
  int n = 0;
  void add(double x, double z) { sx += x, sz += z, sxx += x * x, sxz += x * z, szz += z * z, ++n; }
  /// Slope b (NaN below two distinct x).
  double slope() const;
  /// Intercept a (NaN where the slope is).
  double intercept() const;
  /// Coefficient of determination R² (1 for a horizontal line through every point).
  double r2() const;
};

}  // namespace pb::lab
