#pragma once
/// Mean and population standard deviation of replicate values (the spread replicates and
/// calibrations report).
#include <cmath>
#include <vector>

namespace pb {

struct MeanSd {
  double mean = 0, sd = 0;
};

/// v must not be empty.
inline MeanSd mean_sd(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return {m, std::sqrt(s / v.size())};
}

}  // namespace pb
