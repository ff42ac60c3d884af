#include "pb/lab/line_fit.hpp"

#include <limits>

namespace pb::lab {

double LineFit::slope() const {
  const double cxx = sxx - sx * sx / n, cxz = sxz - sx * sz / n;
  return n >= 2 && cxx > 0 ? cxz / cxx : std::numeric_limits<double>::quiet_NaN();
}

double LineFit::intercept() const { return (sz - slope() * sx) / n; }

double LineFit::r2() const {
  const double cxx = sxx - sx * sx / n, cxz = sxz - sx * sz / n, czz = szz - sz * sz / n;
  return czz > 0 ? cxz * cxz / (cxx * czz) : 1.0;
}

}  // namespace pb::lab
